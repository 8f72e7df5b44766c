/* sok3 paper, Fig. WP and the drift table: speed against error of the kit (the runs of Figs. 1-2)
 * beside GSL's odeiv2 rk4, rk4imp and rk8pd (gsl_peers.c, when built with GSL), and the drift of
 * H and K over T = 10^5 (--quick 10^3) at dt = 1/8. fig_wp.csv, table_drift.csv. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "harness.h"
#include "paper_impl.h"

const char *const paper_peer_names[NPEER] = {"gsl_rk4", "gsl_rk4imp", "gsl_rk8pd"};
const double paper_drift_tol = 1e-10;

/* The kit's long runs at dt = 1/8 for the drift table. */
static int kit_drift(paper_ctx *c)
{
    const sok3_scene *sc = c->scene;
    const sok3_system *sys = sc->system;
    const double h0 = sys->model->energy(sys->par, sc->pi0), c0 = sys->model->casimir(sys->par, sc->pi0);
    for (int k = 0; k < 2; ++k) {
        drift_result *r = &c->wp.drift[c->wp.ndrift++];
        r->name = paper_steppers[k]->name;
        r->dt = 0.125;
        r->tol = NAN;
        r->steps = (unsigned long)(c->wp.drift_t * 8);
        r->dh = r->dk = 0;
        sok3_workspace w;
        sok3_workspace_init(&w);
        double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        const double t0 = sok3_bench_cpu_now();
        for (unsigned long s = 1; s <= r->steps; ++s) {
            if (paper_steppers[k]->step(sys, &w, r->dt, pi, NULL)) {
                fprintf(stderr, "sok3 paper: drift: %s failed at step %lu\n", r->name, s);
                return 0;
            }
            paper_hk_track(sys, pi, h0, c0, &r->dh, &r->dk);
        }
        r->cpu = sok3_bench_cpu_now() - t0;
    }
    return 1;
}

#ifdef SOK3_HAVE_GSL
typedef struct timed_run {
    const paper_ctx *c;
    int kind;
    wp_result *r;
} timed_run;

static int run_once(void *ctx)
{
    const timed_run *t = ctx;
    return paper_peer_run(t->c, t->kind, t->r->e, t->r->tol, 30, 0, NULL, NULL, NULL, &t->r->steps);
}

/* The peers at the dts of Figs. 1-2 (rk8pd at tol = 1e-3.., a decade apart, --quick two), then
 * their long runs. */
static int peers(paper_ctx *c, int emax)
{
    paper_gsl_errors_off();
    c->wp.have_peers = 1;
    for (int kind = 0; kind < NPEER; ++kind) {
        c->wp.npeer[kind] = kind < 2 ? emax - 2 : c->quick ? 5 : 11;
        for (int j = 0; j < c->wp.npeer[kind]; ++j) {
            wp_result *r = &c->wp.peer[kind][j];
            r->e = kind < 2 ? 3 + j : 0;
            r->tol = kind < 2 ? NAN : pow(10.0, -(3 + (c->quick ? 2 : 1) * j));
            timed_run t = {c, kind, r};
            if (!sok3_bench_measure(run_once, &t, c->repeats, &r->cpu)) return 0;
            if (!paper_peer_run(c, kind, r->e, r->tol, 30, 1, &r->err, NULL, NULL, &r->steps)) return 0;
            if (kind < 2)
                paper_progress("fig_wp: %-10s dt = 2^-%-2d %8.1f ns/step  error %.3e", paper_peer_names[kind], r->e,
                               r->cpu / (double)r->steps * 1e9, r->err);
            else
                paper_progress("fig_wp: %-10s tol = %.0e %6lu steps  cpu %.3e s  error %.3e", paper_peer_names[kind],
                               r->tol, r->steps, r->cpu, r->err);
        }
    }
    for (int kind = 0; kind < NPEER; ++kind) {
        drift_result *r = &c->wp.drift[c->wp.ndrift++];
        r->name = paper_peer_names[kind];
        r->dt = kind < 2 ? 0.125 : NAN;
        r->tol = kind < 2 ? NAN : paper_drift_tol;
        const double t0 = sok3_bench_cpu_now();
        if (!paper_peer_run(c, kind, 3, paper_drift_tol, c->wp.drift_t, 2, NULL, &r->dh, &r->dk, &r->steps)) return 0;
        r->cpu = sok3_bench_cpu_now() - t0;
    }
    return 1;
}
#endif

static int write_csv(paper_ctx *c)
{
    FILE *f = paper_open_out(c, "fig_wp.csv");
    if (!f) return 0;
    fprintf(f, "method,dt_exp,tol,steps,cpu_s,err_exact\n");
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < c->f12.ndyn; ++j) {
            const dyn_result *d = &c->f12.dyn[k][j];
            fprintf(f, "%s,%d,,%ld,%.6e,%.6e\n", paper_steppers[k]->name, d->e, d->steps, d->cpu, d->err_exact);
        }
    for (int kind = 0; c->wp.have_peers && kind < NPEER; ++kind)
        for (int j = 0; j < c->wp.npeer[kind]; ++j) {
            const wp_result *r = &c->wp.peer[kind][j];
            if (kind < 2)
                fprintf(f, "%s,%d,,%lu,%.6e,%.6e\n", paper_peer_names[kind], r->e, r->steps, r->cpu, r->err);
            else
                fprintf(f, "%s,,%.0e,%lu,%.6e,%.6e\n", paper_peer_names[kind], r->tol, r->steps, r->cpu, r->err);
        }
    if (!paper_close_out(c, f, "fig_wp.csv")) return 0;
    f = paper_open_out(c, "table_drift.csv");
    if (!f) return 0;
    fprintf(f, "method,dt,tol,t_end,steps,cpu_s,max_dH_rel,max_dK_rel\n");
    for (int i = 0; i < c->wp.ndrift; ++i) {
        const drift_result *r = &c->wp.drift[i];
        fprintf(f, "%s,", r->name);
        if (!isnan(r->dt)) fprintf(f, "%.17g", r->dt);
        fputc(',', f);
        if (!isnan(r->tol)) fprintf(f, "%.0e", r->tol);
        fprintf(f, ",%.0f,%lu,%.6e,%.6e,%.6e\n", c->wp.drift_t, r->steps, r->cpu, r->dh, r->dk);
    }
    return paper_close_out(c, f, "table_drift.csv");
}

int paper_figwp(paper_ctx *c, int emax)
{
    c->wp.drift_t = c->quick ? 1e3 : 1e5;
    c->wp.ndrift = 0;
    c->wp.have_peers = 0;
    if (!kit_drift(c)) return 0;
#ifdef SOK3_HAVE_GSL
    if (!peers(c, emax)) return 0;
#else
    (void)emax;
#endif
    for (int i = 0; i < c->wp.ndrift; ++i) {
        const drift_result *r = &c->wp.drift[i];
        paper_progress("drift: %-11s T = %.0e: max |H/H0 - 1| = %.3e, max |K/K0 - 1| = %.3e (%lu steps, %.2f s)",
                       r->name, c->wp.drift_t, r->dh, r->dk, r->steps, r->cpu);
    }
    return write_csv(c);
}
