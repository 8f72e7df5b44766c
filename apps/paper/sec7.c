/* sok3 paper, Fig. 6 and section 7.
 *   Fig. 6: the MRP curve over one period of Pi (paper_s4, from the identity), point B. fig6.csv.
 *   Section 7 (stabilized_s7, the same body with eps = (0, 0, 5)): alpha_s and the separatrix in
 *   closed form against Lewis-Simo orbits, the stability of Pi2 (MATH.md 1d).
 *   Fig. 7: 4 meridians x 10 orbits by Lewis-Simo, L = K - eb3 I1 H along them. fig7.csv. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>

#include "paper_impl.h"
#include "scenes.h"
#include "table1.h"

const double paper_b[3] = {0, -0.085, -0.337}, paper_phi = 4.944;
/* the exact constants of the scene (scenes/stabilized_s7.toml) */
const long double paper_I7[3] = {1, 7.0L / 10, 2.0L / 5}, paper_G7[3] = {0, 0, 5};

/* ---- Fig. 6 ---- */

static double mrp_angle(const double s[3])
{
    const double n = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    return 4 * atan2(1.0, n); /* 4 arccot |s| */
}

int paper_fig6(paper_ctx *c)
{
    const sok3_scene *sc = c->scene;
    const sok3_system *sys = sc->system;
    const double dt = (double)(c->period / N6);
    /* the paper's standard and the kit's Heun (methods.def's paper and table1 columns) */
    const sok3_attitude_method *am[2] = {paper_method(SOK3_TABLE1_NONE, SOK3_PAPER_STANDARD),
                                         paper_method(SOK3_TABLE1_HEUN, SOK3_PAPER_KIT)};
    if (!am[0] || !am[1]) {
        fprintf(stderr, "sok3 paper: fig6: sok3/methods.def has no standard or no Heun\n");
        return 0;
    }
    FILE *f = paper_open_out(c, "fig6.csv");
    if (!f) return 0;
    fprintf(f, "t,s1,s2,s3,phi\n");
    for (int k = 0; k < 2; ++k) {
        sok3_workspace ws;
        sok3_workspace_init(&ws);
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        sok3_attitude_init(&st, sc->attitude0);
        double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        unsigned long sw = 0;
        if (!k) fprintf(f, "0,%.10f,%.10f,%.10f,%.10f\n", st.s[0], st.s[1], st.s[2], mrp_angle(st.s));
        for (long s = 1; s <= N6; ++s) {
            double next[3] = {pi[0], pi[1], pi[2]};
            if (sok3_lewis_simo.step(sys, &ws, dt, next, NULL) || am[k]->step(sys, &w, dt, pi, next, &st)) {
                fclose(f);
                fprintf(stderr, "sok3 paper: fig6: %s failed at step %ld\n", am[k]->name, s);
                return 0;
            }
            memcpy(pi, next, sizeof pi);
            if (!k && s % EVERY6 == 0) {
                if (w.switches != sw) fputc('\n', f), sw = w.switches; /* the jump A -> A' (shadow set) */
                fprintf(f, "%.10f,%.10f,%.10f,%.10f,%.10f\n", s * dt, st.s[0], st.s[1], st.s[2], mrp_angle(st.s));
            }
        }
        memcpy(c->f6.b_s[k], st.s, sizeof st.s);
        c->f6.b_phi[k] = mrp_angle(st.s);
        if (!k) c->f6.b_switches = w.switches;
    }
    double (*b_s)[3] = c->f6.b_s;
    paper_progress("fig6: point B is %.4f from the paper's, phi %.4f from 4.944", paper_dist_d(b_s[0], paper_b),
                   fabs(c->f6.b_phi[0] - paper_phi));
    paper_progress("fig6: period %.6Lf; point B s = (%.4f, %.4f, %.4f), phi = %.4f (%s); (%.4f, %.4f, %.4f), %.4f "
                   "(%s)",
                   c->period, b_s[0][0], b_s[0][1], b_s[0][2], c->f6.b_phi[0], am[0]->name, b_s[1][0], b_s[1][1],
                   b_s[1][2], c->f6.b_phi[1], am[1]->name);
    return paper_close_out(c, f, "fig6.csv");
}

/* ---- section 7 ---- */

long double paper_l_of(const paper_ctx *c, const long double p[3])
{
    const long double *a = c->s7.a, *eb = c->s7.eb;
    return paper_I7[0] / 2 * (a[1] * p[2] * p[2] - eb[2] * a[2] * p[1] * p[1]);
}

/* The LS orbit (dt = 0.01, t <= 60) from (0, 2 cos al, 2 sin al): +1 if Pi3 changes sign first
 * (orbit about Pi2), -1 if Pi2 does (about Pi3), 0 neither. */
static int orbit_side(const sok3_system *model7, double al)
{
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {0, 2 * cos(al), 2 * sin(al)};
    for (int s = 0; s < 6000; ++s) {
        if (sok3_lewis_simo.step(model7, &w, 0.01, pi, NULL)) return 0;
        if (pi[2] < 0) return 1;
        if (pi[1] < 0) return -1;
    }
    return 0;
}

int paper_sec7(paper_ctx *c)
{
    const long double *I7 = paper_I7, *G7 = paper_G7;
    const sok3_scene *scene7 = c->s7.scene7 = sok3_scene_find("stabilized_s7");
    const sok3_scene *scene0 = c->s7.free_body = sok3_scene_find("free_body");
    if (!scene7 || !scene0) {
        fprintf(stderr, "sok3 paper: the scenes stabilized_s7 and free_body must be compiled in\n");
        return 0;
    }
    const sok3_system *model7 = scene7->system, *free_body = scene0->system;
    for (int i = 0; i < 3; ++i)
        if ((double)I7[i] != model7->inertia[i] || (double)G7[i] != model7->gains[i] ||
            (double)I7[i] != free_body->inertia[i] || free_body->gains[i] != 0) {
            fprintf(stderr, "sok3 paper: stabilized_s7 / free_body are not the paper's section 7 body\n");
            return 0;
        }
    long double *a7 = c->s7.a, *eb7 = c->s7.eb;
    a7[0] = 1 / I7[2] - 1 / I7[1];
    a7[1] = 1 / I7[0] - 1 / I7[2];
    a7[2] = 1 / I7[1] - 1 / I7[0];
    for (int i = 0; i < 3; ++i) eb7[i] = 1 - G7[i];
    c->s7.tan_s = sqrtl(eb7[2] * a7[2] / a7[1]);
    c->s7.alpha_s = atanl(c->s7.tan_s);
    /* alpha_s from the numerical orbits: bisection on the side of the LS orbit */
    double lo = 0.5, hi = 1.1;
    if (orbit_side(model7, lo) != 1 || orbit_side(model7, hi) != -1) {
        fprintf(stderr, "sok3 paper: sec7: the bisection bracket for alpha_s is wrong\n");
        return 0;
    }
    while (hi - lo > 1e-13) {
        const double mid = (lo + hi) / 2;
        const int side = orbit_side(model7, mid);
        if (side == 0) break;
        if (side > 0) lo = mid; else hi = mid;
    }
    c->s7.alpha_bisect = (lo + hi) / 2;
    /* the separatrix in closed form against LS at dt = 2^-10 on [0, 8] */
    const double ca = (double)cosl(c->s7.alpha_s), sa = (double)sinl(c->s7.alpha_s);
    const double M_sep = c->s7.M_sep = 2 * ca * sqrt((double)(-a7[0] / a7[1]));
    const double lam_sep = c->s7.lam_sep = (double)(-a7[1] * c->s7.tan_s) * M_sep;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {0, 2 * ca, 2 * sa};
    c->s7.sep_dev = c->s7.sep_plane_dev = 0;
    for (int s = 1; s <= 8 << 10; ++s) {
        if (sok3_lewis_simo.step(model7, &w, ldexp(1.0, -10), pi, NULL)) return 0;
        const double t = ldexp(s, -10), ch = 1 / cosh(lam_sep * t);
        const double q[3] = {M_sep * tanh(lam_sep * t), 2 * ca * ch, 2 * sa * ch};
        const double d = paper_dist_d(pi, q);
        if (d > c->s7.sep_dev) c->s7.sep_dev = d;
        const double dp = fabs(pi[2] - (double)c->s7.tan_s * pi[1]);
        if (dp > c->s7.sep_plane_dev) c->s7.sep_plane_dev = dp;
    }
    /* stability of Pi2: lambda^2 of the Pi1-Pi3 block at (0, 2, 0) by central differences, and
     * the largest distance from the Pi2 axis of the LS orbit from (0.01, 2, 0.01) on [0, 50] */
    const sok3_system *ms[2] = {model7, free_body};
    for (int k = 0; k < 2; ++k) {
        double jac[3][3];
        const double h = 1e-6;
        for (int j = 0; j < 3; ++j) {
            double p[3] = {0, 2, 0}, m[3] = {0, 2, 0}, fp[3], fm[3];
            p[j] += h;
            m[j] -= h;
            ms[k]->model->rhs(ms[k]->par, p, fp);
            ms[k]->model->rhs(ms[k]->par, m, fm);
            for (int i = 0; i < 3; ++i) jac[i][j] = (fp[i] - fm[i]) / (2 * h);
        }
        c->s7.lam2[k] = jac[0][2] * jac[2][0];
        sok3_workspace_init(&w);
        double p[3] = {0.01, 2, 0.01};
        c->s7.stay[k] = 0;
        for (int s = 0; s < 500; ++s) {
            if (sok3_lewis_simo.step(ms[k], &w, 0.1, p, NULL)) return 0;
            const double d = hypot(p[0], p[2]);
            if (d > c->s7.stay[k]) c->s7.stay[k] = d;
        }
    }
    paper_progress("sec7: alpha_s = %.17Lf (closed form), %.17f (bisection on LS orbits); separatrix: %.2e from LS at "
                   "2^-10 on [0, 8], %.2e off its plane; lambda^2 at Pi2 = %.4f (stabilized), %.4f (free)",
                   c->s7.alpha_s, c->s7.alpha_bisect, c->s7.sep_dev, c->s7.sep_plane_dev, c->s7.lam2[0],
                   c->s7.lam2[1]);
    return 1;
}

/* ---- Fig. 7: 4 meridians x n = 1..10, LS at dt = 0.1 on [0, 50] ---- */

int paper_fig7(paper_ctx *c)
{
    const sok3_system *model7 = c->s7.scene7->system;
    const long double *a7 = c->s7.a, *eb7 = c->s7.eb;
    double *beta7 = c->s7.beta7;
    beta7[0] = 0;
    beta7[1] = PI_D / 20;
    beta7[2] = acos(sqrt((double)(a7[0] / (a7[0] + a7[2]))));
    beta7[3] = PI_D / 2;
    FILE *f = paper_open_out(c, "fig7.csv");
    if (!f) return 0;
    fprintf(f, "meridian,n,t,pi1,pi2,pi3\n");
    c->s7.l7_drift = c->s7.h7_drift = c->s7.k7_drift = c->s7.norm7_dev = 0;
    const long double lscale = paper_I7[0] / 2 * (fabsl(a7[1]) + fabsl(eb7[2] * a7[2])) * 4;
    for (int m = 0; m < 4; ++m)
        for (int n = 1; n <= 10; ++n) {
            const double al = asin(n / 10.0), b = beta7[m]; /* sin alpha = n/10: see the report */
            double pi[3] = {2 * sin(al) * cos(b), 2 * cos(al), 2 * sin(al) * sin(b)};
            const long double p0[3] = {pi[0], pi[1], pi[2]};
            const long double l0 = paper_l_of(c, p0);
            const double h0 = model7->model->energy(model7->par, pi), c0 = model7->model->casimir(model7->par, pi);
            sok3_workspace w;
            sok3_workspace_init(&w);
            fprintf(f, "%d,%d,0,%.10f,%.10f,%.10f\n", m, n, pi[0], pi[1], pi[2]);
            for (int s = 1; s <= N7; ++s) {
                if (sok3_lewis_simo.step(model7, &w, 0.1, pi, NULL)) {
                    fclose(f);
                    fprintf(stderr, "sok3 paper: fig7: LS failed (meridian %d, n = %d)\n", m, n);
                    return 0;
                }
                fprintf(f, "%d,%d,%.1f,%.10f,%.10f,%.10f\n", m, n, s * 0.1, pi[0], pi[1], pi[2]);
                const long double p[3] = {pi[0], pi[1], pi[2]};
                const double dl = (double)(fabsl(paper_l_of(c, p) - l0) / lscale);
                if (dl > c->s7.l7_drift) c->s7.l7_drift = dl;
                const double dh = fabs(model7->model->energy(model7->par, pi) - h0) / fmax(fabs(h0), 1e-300);
                const double dk = fabs(model7->model->casimir(model7->par, pi) - c0) / fmax(fabs(c0), 1e-300);
                if (dh > c->s7.h7_drift) c->s7.h7_drift = dh;
                if (dk > c->s7.k7_drift) c->s7.k7_drift = dk;
                const double dn = fabs(sqrt(pi[0] * pi[0] + pi[1] * pi[1] + pi[2] * pi[2]) - 2);
                if (dn > c->s7.norm7_dev) c->s7.norm7_dev = dn;
            }
            fputc('\n', f);
        }
    /* the separatrix (closed form, MATH.md 1d), meridian -1: its four branches */
    const double ca = (double)cosl(c->s7.alpha_s), sa = (double)sinl(c->s7.alpha_s);
    for (int br = 0; br < 4; ++br) {
        const double s2 = br & 1 ? -1 : 1, s3 = br & 2 ? -1 : 1;
        for (int k = -300; k <= 300; ++k) {
            const double t = k * 0.05, ch = 1 / cosh(c->s7.lam_sep * t);
            fprintf(f, "-1,%d,%.2f,%.10f,%.10f,%.10f\n", br, t, c->s7.M_sep * tanh(c->s7.lam_sep * t),
                    s2 * 2 * ca * ch, s3 * 2 * sa * ch);
        }
        fputc('\n', f);
    }
    paper_progress("fig7: 40 orbits, LS dt = 0.1, t in [0, 50]: max L drift %.2e (relative to I1/2 (|a2| + |eb3 a3|) "
                   "|Pi|^2), max |dH/H| %.2e, max |dK/K| %.2e",
                   c->s7.l7_drift, c->s7.h7_drift, c->s7.k7_drift);
    return paper_close_out(c, f, "fig7.csv");
}
