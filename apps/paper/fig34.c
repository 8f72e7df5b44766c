/* sok3 paper, Figs. 3-4: the relative errors of H and K along the trajectory at dt = 1/8 over
 * [0, 30], Lewis-Simo and Munthe-Kaas beside the classical RK4. fig3.csv, fig4.csv. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "paper_impl.h"

static void rk4_step(const sok3_system *sys, double dt, double pi[3])
{
    double k1[3], k2[3], k3[3], k4[3], y[3];
    sys->model->rhs(sys->par, pi, k1);
    for (int i = 0; i < 3; ++i) y[i] = pi[i] + dt / 2 * k1[i];
    sys->model->rhs(sys->par, y, k2);
    for (int i = 0; i < 3; ++i) y[i] = pi[i] + dt / 2 * k2[i];
    sys->model->rhs(sys->par, y, k3);
    for (int i = 0; i < 3; ++i) y[i] = pi[i] + dt * k3[i];
    sys->model->rhs(sys->par, y, k4);
    for (int i = 0; i < 3; ++i) pi[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

int paper_fig34(paper_ctx *c)
{
    const sok3_scene *sc = c->scene;
    const sok3_system *sys = sc->system;
    double (*hk)[N34 + 1][2] = c->f34.hk, (*hk_max)[2] = c->f34.hk_max;
    const double dt = 0.125, h0 = sys->model->energy(sys->par, sc->pi0), c0 = sys->model->casimir(sys->par, sc->pi0);
    for (int k = 0; k < 3; ++k) {
        sok3_workspace w;
        sok3_workspace_init(&w);
        double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        hk_max[k][0] = hk_max[k][1] = 0;
        hk[k][0][0] = hk[k][0][1] = 0;
        for (int s = 1; s <= N34; ++s) {
            if (k < 2) {
                if (paper_steppers[k]->step(sys, &w, dt, pi, NULL)) {
                    fprintf(stderr, "sok3 paper: fig3-4: %s failed at step %d\n", paper_steppers[k]->name, s);
                    return 0;
                }
            } else {
                rk4_step(sys, dt, pi);
            }
            hk[k][s][0] = (sys->model->energy(sys->par, pi) - h0) / fabs(h0);
            hk[k][s][1] = (sys->model->casimir(sys->par, pi) - c0) / fabs(c0);
            for (int q = 0; q < 2; ++q)
                if (fabs(hk[k][s][q]) > hk_max[k][q]) hk_max[k][q] = fabs(hk[k][s][q]);
        }
    }
    static const char *const names[3] = {"lewis_simo", "munthe_kaas", "rk4"};
    for (int k = 0; k < 3; ++k)
        paper_progress("fig3-4: %-11s dt = 1/8: max |dH/H| = %.3e, max |dK/K| = %.3e", names[k], hk_max[k][0],
                       hk_max[k][1]);
    for (int fig = 0; fig < 2; ++fig) {
        const char *name = fig ? "fig4.csv" : "fig3.csv";
        FILE *f = paper_open_out(c, name);
        if (!f) return 0;
        fprintf(f, "t,H_rel_%s,K_rel_%s,H_rel_rk4,K_rel_rk4\n", names[fig], names[fig]);
        for (int s = 0; s <= N34; ++s)
            fprintf(f, "%.17g,%.6e,%.6e,%.6e,%.6e\n", s * dt, hk[fig][s][0], hk[fig][s][1], hk[2][s][0], hk[2][s][1]);
        if (!paper_close_out(c, f, name)) return 0;
    }
    return 1;
}
