/* sok3 paper, Table 1 and Fig. 5: the attitude methods on paper_s4 over [0, 30] at dt = 2^-3, 2^-6,
 * 2^-9 (and 2^-12 without --quick), Pi from Lewis-Simo at 2^-12 as in the paper; CPU time of the
 * attitude steps and the error (69) against three standards. table1.csv, fig5.csv. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>

#include "paper_impl.h"
#include "table1.h"

const int paper_tab_exps[NTAB] = {3, 6, 9, 12};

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
    const sok3_scene *sc = c->scene;
    c->t1.ntab = c->quick ? 3 : 4;
    if (sok3_nattitude_methods > NATT) {
        fprintf(stderr, "sok3 paper: table1: more than %d attitude methods\n", NATT);
        return 0;
    }
    double err[2];
    double (*const none[2])[4] = {NULL, NULL}, (*const std[2])[4] = {c->t1.std_q, c->t1.ex_q};
    const sok3_attitude_method *standard = paper_method(SOK3_TABLE1_NONE, SOK3_PAPER_STANDARD);
    if (!standard || !sok3_table1_run(sc, standard, EFINE, c->pi_fine, none, c->t1.std_q, err, NULL) ||
        !sok3_table1_run(sc, standard, EFINE, c->pi_exact, none, c->t1.ex_q, err, NULL)) {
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
            att_result *r = &c->t1.att[k][j];
            r->ok = sok3_table1_time(sc, am, e, c->pi_fine, c->repeats, &r->cpu) &&
                    sok3_table1_run(sc, am, e, c->pi_fine, std, NULL, err, &r->iter_per_step);
            r->err_std = err[0];
            r->err_exact = err[1];
            if (r->ok) r->ok = sok3_table1_run(sc, am, e, NULL, std, NULL, err, NULL);
            r->err_e2e = err[1];
            if (!r->ok) {
                fprintf(stderr, "sok3 paper: table1: %s at dt = 2^-%d failed\n", am->name, e);
                return 0;
            }
            r->ns_per_step = r->cpu / (double)(30L << e) * 1e9;
            paper_progress("table1: %-12s dt = 2^-%-2d %8.1f ns/step  error %.3e (paper's std), %.3e (exact Pi), "
                           "%.3e (end to end)",
                           am->name, e, r->ns_per_step, r->err_std, r->err_exact, r->err_e2e);
        }
    }
    return write_csv(c);
}
