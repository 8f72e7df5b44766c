/* sok3 paper, Figs. 1-2: Lewis-Simo and Munthe-Kaas on paper_s4 over [0, 30] at dt = 2^-3..2^-emax,
 * CPU time (median of repeats), Newton iterations per step and the error (53) against the elliptic
 * solution and against the paper's standard, Lewis-Simo at 2^-13. fig1.csv, fig2.csv. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "harness.h"
#include "paper_impl.h"

const sok3_stepper *const paper_steppers[2] = {&sok3_lewis_simo, &sok3_munthe_kaas};

/* One run at dt = 2^-e; with check, the errors and the iterations into r. */
static int dyn_run(const paper_ctx *c, const sok3_stepper *st, int e, int check, dyn_result *r)
{
    const sok3_scene *sc = c->scene;
    const sok3_system *sys = sc->system;
    const double dt = ldexp(1.0, -e);
    const long n = 30L << e;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    double err = 0, err13 = 0;
    const long stride = e <= EFINE ? 1L << (EFINE - e) : 0;
    for (long s = 1; s <= n; ++s) {
        if (st->step(sys, &w, dt, pi, NULL)) return 0;
        if (check) {
            const double a = paper_dist_l(pi, c->exact[s * stride]), b = paper_dist_d(pi, c->ls13[s * stride]);
            if (a > err) err = a;
            if (b > err13) err13 = b;
        }
    }
    if (check) {
        r->err_exact = err;
        r->err_ls13 = err13;
        r->iter_per_step = (double)w.iterations / (double)n;
    }
    return 1;
}

typedef struct timed_run {
    const paper_ctx *c;
    const sok3_stepper *st;
    int e;
} timed_run;

static int run_once(void *ctx)
{
    const timed_run *t = ctx;
    return dyn_run(t->c, t->st, t->e, 0, NULL);
}

static int write_csv(paper_ctx *c)
{
    const int ndyn = c->f12.ndyn;
    FILE *f = paper_open_out(c, "fig1.csv");
    if (!f) return 0;
    fprintf(f, "method,dt_exp,dt,steps,cpu_s,ns_per_step,newton_per_step\n");
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j) {
            const dyn_result *r = &c->f12.dyn[k][j];
            fprintf(f, "%s,%d,%.17g,%ld,%.6e,%.2f,%.3f\n", paper_steppers[k]->name, r->e, ldexp(1.0, -r->e), r->steps,
                    r->cpu, r->ns_per_step, r->iter_per_step);
        }
    if (!paper_close_out(c, f, "fig1.csv")) return 0;
    f = paper_open_out(c, "fig2.csv");
    if (!f) return 0;
    fprintf(f, "method,dt_exp,dt,cpu_s,err_exact,order_exact,err_ls13,order_ls13\n");
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j) {
            const dyn_result *d = c->f12.dyn[k], *r = &d[j];
            double o1 = j ? paper_order(d[j - 1].err_exact, r->err_exact, 1) : NAN;
            double o2 = j ? paper_order(d[j - 1].err_ls13, r->err_ls13, 1) : NAN;
            fprintf(f, "%s,%d,%.17g,%.6e,%.6e,%.4f,%.6e,%.4f\n", paper_steppers[k]->name, r->e, ldexp(1.0, -r->e),
                    r->cpu, r->err_exact, o1, r->err_ls13, o2);
        }
    return paper_close_out(c, f, "fig2.csv");
}

int paper_fig12(paper_ctx *c, int emax)
{
    c->f12.ndyn = emax - 2;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < c->f12.ndyn; ++j) {
            const int e = 3 + j;
            dyn_result *r = &c->f12.dyn[k][j];
            r->e = e;
            r->steps = 30L << e;
            timed_run t = {c, paper_steppers[k], e};
            if (!sok3_bench_measure(run_once, &t, c->repeats, &r->cpu)) goto failed;
            r->ns_per_step = r->cpu / (double)r->steps * 1e9;
            if (!dyn_run(c, paper_steppers[k], e, 1, r)) goto failed;
            paper_progress("fig1-2: %-11s dt = 2^-%-2d %8.1f ns/step  %5.2f Newton it/step  error %.3e (exact), "
                           "%.3e (LS 2^-13)",
                           paper_steppers[k]->name, e, r->ns_per_step, r->iter_per_step, r->err_exact, r->err_ls13);
            continue;
        failed:
            fprintf(stderr, "sok3 paper: %s at dt = 2^-%d failed\n", paper_steppers[k]->name, e);
            return 0;
        }
    return write_csv(c);
}
