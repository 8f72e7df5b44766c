/* sok3 paper, Figs. 8-9: orbits of stabilized_s7 near the separatrix, alpha = alpha_s + delta,
 * beta = pi/2, Lewis-Simo at dt = 0.1 in double (as the paper), long double and binary128, and the
 * sign of L = K - eb3 I1 H along them. fig8.csv, fig9.csv, table89.csv. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "paper_impl.h"
#include "sok3_paper_s4.h" /* the model of stabilized_s7 */

const char *const paper_prec_names[3] = {"double", "long_double", "float128"};
const int paper_delta_eps[3] = {0, -10, -100};

static int sgn_l(long double x) { return (x > 0) - (x < 0); }

static void track(run89 *r, long double l, const double pi[3], int *ls, int *s2, int *s3)
{
    const double ld = (double)l;
    if (ld < r->lmin) r->lmin = ld;
    if (ld > r->lmax) r->lmax = ld;
    r->lend = ld;
    const int a = sgn_l(l), b = (pi[1] > 0) - (pi[1] < 0), c = (pi[2] > 0) - (pi[2] < 0);
    if (a && *ls && a != *ls) ++r->l_changes;
    if (b && *s2 && b != *s2) ++r->pi2_changes;
    if (c && *s3 && c != *s3) ++r->pi3_changes;
    if (a) *ls = a;
    if (b) *s2 = b;
    if (c) *s3 = c;
}

#ifdef SOK3_HAVE_FLOAT128
static sok3_float128 sqrt_q(sok3_float128 x)
{
    sok3_float128 r = sqrtl((long double)x);
    for (int i = 0; i < 2; ++i) r = (r + x / r) / 2;
    return r;
}
#endif

int paper_fig89(paper_ctx *c)
{
    const long n89 = c->f89.n = c->quick ? 1000 : 10000;
    double (*traj89)[3][3][3] = c->f89.traj = malloc(sizeof *c->f89.traj * (size_t)(n89 + 1));
    const long double *a7 = c->s7.a, *eb7 = c->s7.eb;
    run89 (*r89)[3] = c->f89.r;
    if (!traj89) {
        fprintf(stderr, "sok3 paper: out of memory\n");
        return 0;
    }
    const double eps = ldexp(1.0, -52);
    const double alpha_s_d = atan(sqrt((double)(eb7[2] * a7[2] / a7[1])));
    for (int d = 0; d < 3; ++d) {
        /* double, as the paper: alpha in double, Pi(0) by cos and sin in double, Pi1 = 0 exactly */
        {
            run89 *r = &r89[0][d];
            const double al = alpha_s_d + paper_delta_eps[d] * eps;
            double pi[3] = {0, 2 * cos(al), 2 * sin(al)};
            const long double p[3] = {pi[0], pi[1], pi[2]};
            r->l0 = r->lmin = r->lmax = r->lend = (double)paper_l_of(c, p);
            r->l_changes = r->pi2_changes = r->pi3_changes = 0;
            int ls = sgn_l(paper_l_of(c, p)), s2 = 1, s3 = 1;
            sok3_workspace w;
            sok3_workspace_init(&w);
            memcpy(traj89[0][0][d], pi, sizeof pi);
            for (long s = 1; s <= n89; ++s) {
                if (sok3_lewis_simo.step(sok3_scene_stabilized_s7.system, &w, 0.1, pi, NULL)) goto failed;
                const long double q[3] = {pi[0], pi[1], pi[2]};
                track(r, paper_l_of(c, q), pi, &ls, &s2, &s3);
                memcpy(traj89[s][0][d], pi, sizeof pi);
            }
        }
        /* long double: cosl, sinl, atanl, sqrtl */
        {
            run89 *r = &r89[1][d];
            const long double al = c->s7.alpha_s + paper_delta_eps[d] * (long double)eps;
            long double pi[3] = {0, 2 * cosl(al), 2 * sinl(al)};
            r->l0 = r->lmin = r->lmax = r->lend = (double)paper_l_of(c, pi);
            r->l_changes = r->pi2_changes = r->pi3_changes = 0;
            int ls = sgn_l(paper_l_of(c, pi)), s2 = 1, s3 = 1;
            sok3_workspace_l w;
            sok3_workspace_init_l(&w);
            w.tol = 1e-18L;
            for (int i = 0; i < 3; ++i) traj89[0][1][d][i] = (double)pi[i];
            for (long s = 1; s <= n89; ++s) {
                if (sok3_lewis_simo_l.step(sok3_scene_stabilized_s7_l.system, &w, 0.1L, pi, NULL)) goto failed;
                const double pd[3] = {(double)pi[0], (double)pi[1], (double)pi[2]};
                track(r, paper_l_of(c, pi), pd, &ls, &s2, &s3);
                memcpy(traj89[s][1][d], pd, sizeof pd);
            }
        }
#ifdef SOK3_HAVE_FLOAT128
        /* binary128: sin and cos of alpha_s are algebraic, t / sqrt(1 + t^2) and 1 / sqrt(1 + t^2) with
         * t^2 = eb3 a3 / a2, computed in binary128 (square roots by Newton from long double); the
         * shift by delta by the addition theorem (Taylor series of sin and cos of delta) */
        {
            run89 *r = &r89[2][d];
            const sok3_float128 i1 = 1, i2 = (sok3_float128)7 / 10, i3 = (sok3_float128)2 / 5;
            const sok3_float128 a1 = 1 / i3 - 1 / i2, a2 = 1 / i1 - 1 / i3, a3 = 1 / i2 - 1 / i1, eb3 = 1 - 5;
            const sok3_float128 t2 = eb3 * a3 / a2, t = sqrt_q(t2), c0 = 1 / sqrt_q(1 + t2), s0 = t * c0;
            const sok3_float128 de = (sok3_float128)paper_delta_eps[d] * (sok3_float128)eps;
            const sok3_float128 cd = 1 - de * de / 2 + de * de * de * de / 24, sd = de - de * de * de / 6;
            sok3_float128 pi[3] = {0, 2 * (c0 * cd - s0 * sd), 2 * (s0 * cd + c0 * sd)};
            (void)a1;
#define L_Q(p) (i1 / 2 * (a2 * (p)[2] * (p)[2] - eb3 * a3 * (p)[1] * (p)[1]))
            const sok3_float128 lq0 = L_Q(pi);
            r->l0 = r->lmin = r->lmax = r->lend = (double)lq0;
            r->l_changes = r->pi2_changes = r->pi3_changes = 0;
            int ls = (lq0 > 0) - (lq0 < 0), s2 = 1, s3 = 1;
            sok3_workspace_q w;
            sok3_workspace_init_q(&w);
            w.tol = (sok3_float128)1e-30L;
            for (int i = 0; i < 3; ++i) traj89[0][2][d][i] = (double)pi[i];
            for (long s = 1; s <= n89; ++s) {
                if (sok3_lewis_simo_q.step(sok3_scene_stabilized_s7_q.system, &w, (sok3_float128)1 / 10, pi, NULL)) goto failed;
                const double pd[3] = {(double)pi[0], (double)pi[1], (double)pi[2]};
                const sok3_float128 lq = L_Q(pi);
                /* track in long double from the binary128 value (its sign is exact) */
                track(r, (long double)lq, pd, &ls, &s2, &s3);
                memcpy(traj89[s][2][d], pd, sizeof pd);
            }
#undef L_Q
        }
#endif
        for (int p = 0; p < NPREC; ++p)
            paper_progress("fig8-9: %-11s delta = %4d eps: L(0) = %+.3e, L in [%+.3e, %+.3e], %ld sign changes of "
                           "L, %ld of Pi3, %ld of Pi2",
                           paper_prec_names[p], paper_delta_eps[d], r89[p][d].l0, r89[p][d].lmin, r89[p][d].lmax,
                           r89[p][d].l_changes, r89[p][d].pi3_changes, r89[p][d].pi2_changes);
        continue;
    failed:
        fprintf(stderr, "sok3 paper: fig8-9: Lewis-Simo failed (delta = %d eps)\n", paper_delta_eps[d]);
        return 0;
    }
    /* fig8.csv: the orbits (every other step); fig9.csv: Pi3(t) (every step); table89.csv: L */
    FILE *f = paper_open_out(c, "fig8.csv");
    if (!f) return 0;
    fputs("t", f);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d)
            fprintf(f, ",pi1_%s_%d,pi2_%s_%d,pi3_%s_%d", paper_prec_names[p], -paper_delta_eps[d], paper_prec_names[p], -paper_delta_eps[d],
                    paper_prec_names[p], -paper_delta_eps[d]);
    fputc('\n', f);
    for (long s = 0; s <= n89; s += 2) {
        fprintf(f, "%.1f", s * 0.1);
        for (int p = 0; p < NPREC; ++p)
            for (int d = 0; d < 3; ++d)
                fprintf(f, ",%.6e,%.6e,%.6e", traj89[s][p][d][0], traj89[s][p][d][1], traj89[s][p][d][2]);
        fputc('\n', f);
    }
    if (!paper_close_out(c, f, "fig8.csv")) return 0;
    f = paper_open_out(c, "fig9.csv");
    if (!f) return 0;
    fputs("t", f);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d) fprintf(f, ",pi3_%s_%d", paper_prec_names[p], -paper_delta_eps[d]);
    fputc('\n', f);
    for (long s = 0; s <= n89; ++s) {
        fprintf(f, "%.1f", s * 0.1);
        for (int p = 0; p < NPREC; ++p)
            for (int d = 0; d < 3; ++d) fprintf(f, ",%.6e", traj89[s][p][d][2]);
        fputc('\n', f);
    }
    if (!paper_close_out(c, f, "fig9.csv")) return 0;
    f = paper_open_out(c, "table89.csv");
    if (!f) return 0;
    fputs("precision,delta_eps,L0,L_min,L_max,L_end,L_sign_changes,pi3_sign_changes,pi2_sign_changes,keeps_sign\n", f);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d) {
            const run89 *r = &r89[p][d];
            const int keeps = r->l_changes == 0 && (r->l0 > 0 ? r->lmin > 0 : r->l0 < 0 ? r->lmax < 0 : 0);
            fprintf(f, "%s,%d,%.6e,%.6e,%.6e,%.6e,%ld,%ld,%ld,%d\n", paper_prec_names[p], paper_delta_eps[d], r->l0, r->lmin,
                    r->lmax, r->lend, r->l_changes, r->pi3_changes, r->pi2_changes, keeps);
        }
    return paper_close_out(c, f, "table89.csv");
}

