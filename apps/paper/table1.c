/* sok3 paper, Table 1 and Fig. 5: the attitude methods on paper_s4 over [0, 30] at dt = 2^-3, 2^-6,
 * 2^-9 (and 2^-12 without --quick), Pi from Lewis-Simo at 2^-12 as in the paper; CPU time of the
 * attitude steps and the error (69) against three standards. table1.csv, fig5.csv. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>

#include "paper_impl.h"
#include "table1.h"

const int paper_tab_exps[NTAB] = {3, 6, 9, 12};

/* am at dt = 2^-e over [0, 30]: Pi from src (sampled) or, if src is NULL, from Lewis-Simo at dt.
 * Errors (69) at t = k/8 against std_q and ex_q; the attitudes at t = k/8 into out if not NULL. */
static int att_run(paper_ctx *c, const sok3_attitude_method *am, int e, double (*src)[3], double (*out)[4],
                   double *e_std, double *e_ex)
{
    const sok3_model *model = c->model;
    const double dt = ldexp(1.0, -e);
    const long n = 30L << e, stride = 1L << (EFINE - e), every = 1L << (e - 3);
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_workspace ws;
    sok3_workspace_init(&ws);
    sok3_attitude_state st;
    sok3_attitude_init(&st, model->attitude0);
    double pi[3] = {model->pi0[0], model->pi0[1], model->pi0[2]};
    *e_std = *e_ex = 0;
    if (out) memcpy(out[0], st.q, sizeof out[0]);
    for (long s = 1; s <= n; ++s) {
        double next[3];
        if (src) {
            memcpy(pi, src[(s - 1) * stride], sizeof pi);
            memcpy(next, src[s * stride], sizeof next);
        } else {
            memcpy(next, pi, sizeof next);
            if (sok3_ls_step(model, &ws, dt, next, NULL)) return 0;
        }
        if (am->step(model, &w, dt, pi, next, &st)) return 0;
        memcpy(pi, next, sizeof pi);
        if (s % every == 0) {
            const double a = sok3_quat_distance(st.q, c->t1.std_q[s / every]),
                         b = sok3_quat_distance(st.q, c->t1.ex_q[s / every]);
            if (a > *e_std) *e_std = a;
            if (b > *e_ex) *e_ex = b;
            if (out) memcpy(out[s / every], st.q, sizeof out[0]);
        }
    }
    return 1;
}

static int write_csv(paper_ctx *c)
{
    const char *names[2] = {"table1.csv", "fig5.csv"};
    for (int which = 0; which < 2; ++which) {
        FILE *f = paper_open_out(c, names[which]);
        if (!f) return 0;
        fprintf(f, "method,dt_exp,dt,cpu_s,ns_per_step,err_std,order_std,err_exact,order_exact,err_e2e,order_e2e%s\n",
                which ? "" : ",paper_row,paper_cpu_s,paper_err,paper_order");
        for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
            const int row = paper_row(sok3_attitude_methods[k]->name);
            const att_result *a = c->t1.att[k];
            for (int j = 0; j < c->t1.ntab; ++j) {
                const att_result *r = &a[j];
                const double o[3] = {j ? paper_order(a[j - 1].err_std, r->err_std, 3) : NAN,
                                     j ? paper_order(a[j - 1].err_exact, r->err_exact, 3) : NAN,
                                     j ? paper_order(a[j - 1].err_e2e, r->err_e2e, 3) : NAN};
                fprintf(f, "%s,%d,%.17g,%.6e,%.2f,%.6e,%.4f,%.6e,%.4f,%.6e,%.4f", sok3_attitude_methods[k]->name,
                        paper_tab_exps[j], ldexp(1.0, -paper_tab_exps[j]), r->cpu, r->ns_per_step, r->err_std, o[0],
                        r->err_exact, o[1], r->err_e2e, o[2]);
                if (!which) {
                    if (row >= 0)
                        fprintf(f, ",%s,%g,%g,%.4f", paper_rows[row], paper_cpu[row][j], paper_err[row][j],
                                j ? paper_order(paper_err[row][j - 1], paper_err[row][j], 3) : NAN);
                    else
                        fprintf(f, ",,,,");
                }
                fputc('\n', f);
            }
        }
        if (!paper_close_out(c, f, names[which])) return 0;
    }
    return 1;
}

int paper_table1(paper_ctx *c)
{
    const sok3_model *model = c->model;
    c->t1.ntab = c->quick ? 3 : 4;
    if (sok3_nattitude_methods > NATT) {
        fprintf(stderr, "sok3 paper: table1: more than %d attitude methods\n", NATT);
        return 0;
    }
    double dummy;
    if (!att_run(c, &sok3_attitude_rk4, EFINE, c->pi_fine, c->t1.std_q, &dummy, &dummy) ||
        !att_run(c, &sok3_attitude_rk4, EFINE, c->pi_exact, c->t1.ex_q, &dummy, &dummy)) {
        fprintf(stderr, "sok3 paper: table1: the RK4 standards failed\n");
        return 0;
    }
    c->t1.std_vs_exact = 0;
    for (int k = 0; k < NREF; ++k) {
        const double d = sok3_quat_distance(c->t1.std_q[k], c->t1.ex_q[k]);
        if (d > c->t1.std_vs_exact) c->t1.std_vs_exact = d;
    }
    paper_progress("table1: the paper's standard (RK4 at 2^-12 on LS at 2^-12) is %.3e from RK4 at 2^-12 on the "
                   "exact Pi",
                   c->t1.std_vs_exact);
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        for (int j = 0; j < c->t1.ntab; ++j) {
            const int e = paper_tab_exps[j];
            const double dt = ldexp(1.0, -e);
            const long n = 30L << e, stride = 1L << (EFINE - e);
            att_result *r = &c->t1.att[k][j];
            r->ok = 1;
            double t[MAXREP];
            for (int rep = 0; rep < c->repeats && r->ok; ++rep) {
                sok3_attitude_workspace w;
                sok3_attitude_workspace_init(&w);
                sok3_attitude_state st;
                sok3_attitude_init(&st, model->attitude0);
                const double t0 = paper_cpu_now();
                for (long s = 0; s < n; ++s)
                    if (am->step(model, &w, dt, c->pi_fine[s * stride], c->pi_fine[(s + 1) * stride], &st)) {
                        r->ok = 0;
                        break;
                    }
                t[rep] = paper_cpu_now() - t0;
            }
            double x;
            if (r->ok) r->ok = att_run(c, am, e, c->pi_fine, NULL, &r->err_std, &r->err_exact);
            if (r->ok) r->ok = att_run(c, am, e, NULL, NULL, &x, &r->err_e2e);
            if (!r->ok) {
                fprintf(stderr, "sok3 paper: table1: %s at dt = 2^-%d failed\n", am->name, e);
                return 0;
            }
            r->cpu = paper_median(t, c->repeats);
            r->ns_per_step = r->cpu / (double)n * 1e9;
            paper_progress("table1: %-12s dt = 2^-%-2d %8.1f ns/step  error %.3e (paper's std), %.3e (exact Pi), "
                           "%.3e (end to end)",
                           am->name, e, r->ns_per_step, r->err_std, r->err_exact, r->err_e2e);
        }
    }
    return write_csv(c);
}
