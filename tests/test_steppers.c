/* The Lewis-Simo and Munthe-Kaas steppers (runtime/steppers_impl.h): conservation, the
 * equivalences of MATH.md 1a-1b, symmetry, and the hard cases, each with the state restored on
 * failure. Orders against the high-precision reference are in test_order.cpp. */
#include <criterion/criterion.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include "sok3/sok3.h"
#include "scenes.h"
#include "sok3/stepper.h"
#include "sok3/trajectory.h"
#include "sok3_parametric.h"
#include "sok3_paper_s4.h"

static const sok3_scene *scene(const char *name)
{
    const sok3_scene *sc = sok3_scene_find(name);
    cr_assert_not_null(sc, "scene %s not compiled in", name);
    cr_assert_not_null(sc->system, "scene %s has no system", name);
    return sc;
}

static double max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) {
        double d = fabs(a[i] - b[i]);
        if (!(d <= m)) m = d;
    }
    return m;
}

static double norm_inf(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i)
        if (!(fabs(a[i]) <= m)) m = fabs(a[i]);
    return m;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

TestSuite(lewis_simo, .timeout = 120);
TestSuite(munthe_kaas, .timeout = 120);
TestSuite(hard_cases, .timeout = 60);
TestSuite(trajectory, .timeout = 60);

/* 10^6 steps of the paper's scene at dt = 1/8: H and K are conserved up to the random walk of
 * round-off (about sqrt(10^6) * 1e-16 = 1e-13), far below the 1e-12 required. */
Test(lewis_simo, conserves_energy_and_casimir_over_a_million_steps)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    const sok3_model *m = sys->model;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    const double h0 = m->energy(sys->par, pi), k0 = m->casimir(sys->par, pi);
    double dh = 0, dk = 0;
    for (long n = 0; n < 1000000; ++n) {
        cr_assert_eq(sok3_lewis_simo.step(sys, &w, 0.125, pi, NULL), SOK3_OK, "step %ld failed", n);
        if (n % 1000 == 999) {
            dh = fmax(dh, fabs(m->energy(sys->par, pi) / h0 - 1));
            dk = fmax(dk, fabs(m->casimir(sys->par, pi) / k0 - 1));
        }
    }
    cr_log_info("10^6 steps at dt = 1/8: max relative drift H %.3g, K %.3g; %.2f Newton iterations/step", dh, dk,
                (double)w.iterations / (double)w.steps);
    cr_expect_lt(dh, 1e-12, "H drift %.3g", dh);
    cr_expect_lt(dk, 1e-12, "K drift %.3g", dk);
    cr_expect_eq(w.steps, 1000000ul);
}

/* MATH 1a: the step is the implicit midpoint rule pi1 = pi0 + dt (Kmat pb) x (S^-1 pb). */
Test(lewis_simo, equals_the_implicit_midpoint_rule)
{
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        const sok3_system *sys = sc->system;
        const sok3_model *m = sys->model;
        if (!(m->methods & SOK3_METHOD_LEWIS_SIMO)) continue;
        sok3_workspace w;
        sok3_workspace_init(&w);
        const double dts[] = {0.125, 1.0 / 64, -0.1};
        for (int k = 0; k < 3; ++k) {
            double p0[3] = {sc->pi0[0] + 0.1, sc->pi0[1], sc->pi0[2] - 0.2}, p1[3] = {p0[0], p0[1], p0[2]};
            cr_assert_eq(sok3_lewis_simo.step(sys, &w, dts[k], p1, NULL), SOK3_OK);
            double pb[3], kpb[3], spb[3], c[3], r[3];
            for (int i = 0; i < 3; ++i) {
                pb[i] = (p0[i] + p1[i]) / 2;
                kpb[i] = sys->kdiag[i] * pb[i];
                spb[i] = pb[i] / sys->sdiag[i];
            }
            cross(kpb, spb, c);
            for (int i = 0; i < 3; ++i) r[i] = p1[i] - p0[i] - dts[k] * c[i];
            cr_expect_lt(norm_inf(r, 3), 1e-14 * norm_inf(p0, 3), "%s dt %g: midpoint residual %.3g", sc->name, dts[k],
                         norm_inf(r, 3));
        }
    }
}

/* The step is symmetric: dt then -dt returns to the start to round-off. */
Test(lewis_simo, is_symmetric)
{
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        const sok3_system *sys = sc->system;
        const sok3_model *m = sys->model;
        if (!(m->methods & SOK3_METHOD_LEWIS_SIMO)) continue;
        sok3_workspace w;
        sok3_workspace_init(&w);
        double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        cr_assert_eq(sok3_lewis_simo.step(sys, &w, 0.125, p, NULL), SOK3_OK);
        cr_assert_eq(sok3_lewis_simo.step(sys, &w, -0.125, p, NULL), SOK3_OK);
        cr_expect_lt(max_abs_diff(p, sc->pi0, 3), 1e-14, "%s: back to start within %.3g", sc->name,
                     max_abs_diff(p, sc->pi0, 3));
    }
}

/* One step against the Taylor expansion pi + dt f + dt^2/2 f' f: a second-order step is off by
 * O(dt^3). The step for -dt (cay(+X^K) pi, MATH 1a: the wrong sign of the Ad* convention) also
 * conserves H and K, but is off by O(dt): the detector must tell them apart. */
static double taylor_defect(const sok3_scene *sc, double dt, const double p1[3])
{
    const sok3_system *sys = sc->system;
    const sok3_model *m = sys->model;
    double f[3], g[3], e[3];
    m->rhs(sys->par, sc->pi0, f);
    /* f'(pi) f by a central difference of the (quadratic) rhs: exact up to round-off */
    double a[3], b[3], h = 1e-4;
    for (int i = 0; i < 3; ++i) {
        a[i] = sc->pi0[i] + h * f[i];
        b[i] = sc->pi0[i] - h * f[i];
    }
    double fa[3], fb[3];
    m->rhs(sys->par, a, fa);
    m->rhs(sys->par, b, fb);
    for (int i = 0; i < 3; ++i) {
        g[i] = (fa[i] - fb[i]) / (2 * h);
        e[i] = p1[i] - (sc->pi0[i] + dt * f[i] + dt * dt / 2 * g[i]);
    }
    return norm_inf(e, 3);
}

Test(lewis_simo, a_sign_error_in_the_step_is_detected)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    const sok3_model *m = sys->model;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double dt = 1.0 / 64, good[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, bad[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    cr_assert_eq(sok3_lewis_simo.step(sys, &w, dt, good, NULL), SOK3_OK);
    cr_assert_eq(sok3_lewis_simo.step(sys, &w, -dt, bad, NULL), SOK3_OK); /* what a sign error computes */
    const double dg = taylor_defect(sc, dt, good), db = taylor_defect(sc, dt, bad);
    cr_log_info("Taylor defect at dt = 1/64: correct step %.3g, sign-error step %.3g", dg, db);
    cr_expect_lt(dg, 10 * dt * dt * dt, "the correct step is not second order: defect %.3g", dg);
    cr_expect_gt(db, 0.1 * dt, "the sign error was not detected: defect %.3g", db);
    /* both conserve H and K: conservation alone cannot catch it */
    cr_expect_lt(fabs(m->energy(sys->par, bad) / m->energy(sys->par, sc->pi0) - 1), 1e-14);
}

/* MATH 1b: F_MK = S^-1 F, so Munthe-Kaas solved to convergence is the Lewis-Simo map. */
Test(munthe_kaas, solved_to_convergence_equals_lewis_simo)
{
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        const sok3_system *sys = sc->system;
        const sok3_model *m = sys->model;
        if (!(m->methods & SOK3_METHOD_MUNTHE_KAAS) || !(m->methods & SOK3_METHOD_LEWIS_SIMO)) continue;
        for (int full = 0; full < 2; ++full) {
            sok3_workspace w;
            sok3_workspace_init(&w);
            w.full_newton = full;
            double ls[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, mk[3] = {ls[0], ls[1], ls[2]};
            for (int n = 0; n < 100; ++n) {
                cr_assert_eq(sok3_lewis_simo.step(sys, &w, sc->dt, ls, NULL), SOK3_OK);
                cr_assert_eq(sok3_munthe_kaas.step(sys, &w, sc->dt, mk, NULL), SOK3_OK);
            }
            cr_expect_lt(max_abs_diff(ls, mk, 3), 1e-12, "%s (%s Newton): LS and MK differ by %.3g after 100 steps",
                         sc->name, full ? "full" : "simplified", max_abs_diff(ls, mk, 3));
        }
    }
}

/* Simplified Newton converges linearly, full Newton quadratically (MATH 1b): counts. */
Test(munthe_kaas, simplified_newton_needs_more_iterations_than_full)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    const double dts[] = {0.125, 1.0 / 512};
    for (int k = 0; k < 2; ++k) {
        sok3_workspace ws, wf;
        sok3_workspace_init(&ws);
        sok3_workspace_init(&wf);
        wf.full_newton = 1;
        double a[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, b[3] = {a[0], a[1], a[2]};
        for (int n = 0; n < 200; ++n) {
            cr_assert_eq(sok3_munthe_kaas.step(sys, &ws, dts[k], a, NULL), SOK3_OK);
            cr_assert_eq(sok3_munthe_kaas.step(sys, &wf, dts[k], b, NULL), SOK3_OK);
        }
        const double is = (double)ws.iterations / 200, iff = (double)wf.iterations / 200;
        cr_log_info("dt = %g: simplified %.2f, full %.2f iterations/step", dts[k], is, iff);
        cr_expect_leq(iff, 5.0);
        if (k == 0) cr_expect_gt(is, 2 * iff, "simplified %.2f vs full %.2f", is, iff);
    }
}

/* The paper's printed sign of (52) makes simplified Newton diverge at dt = 1/8 (MATH 1): with
 * the corrected DF(0) the step converges; with the printed one (emulated by the matrix of the
 * backward step, -dt) it does not. */
Test(munthe_kaas, the_printed_sign_of_52_diverges_at_dt_one_eighth)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    const sok3_model *m = sys->model;
    const double dt = 0.125;
    double x[3] = {0, 0, 0}, f[3], j[9], jp[9], kpi[3];
    m->mk_jacobian0(sys->par, sc->pi0, dt, j);
    /* printed (52): 1 + dt/2 S^-1 hat(Kmat pi): the transpose pattern of the corrected sign */
    for (int i = 0; i < 3; ++i) kpi[i] = sys->kdiag[i] * sc->pi0[i];
    const double hat[9] = {0, -kpi[2], kpi[1], kpi[2], 0, -kpi[0], -kpi[1], kpi[0], 0};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            cr_expect_lt(fabs(j[3 * r + c] - ((r == c) - dt / 2 * hat[3 * r + c] / sys->sdiag[r])), 1e-15);
            jp[3 * r + c] = (r == c) + dt / 2 * hat[3 * r + c] / sys->sdiag[r];
        }
    /* simplified Newton with the printed matrix, 60 iterations from the natural start */
    for (int i = 0; i < 3; ++i) x[i] = dt * sc->pi0[i] / sys->sdiag[i];
    double last = 0;
    for (int it = 0; it < 60; ++it) {
        m->mk_residual(sys->par, x, sc->pi0, dt, f);
        /* solve jp d = f by Cramer's rule (3x3) */
        const double det = jp[0] * (jp[4] * jp[8] - jp[5] * jp[7]) - jp[1] * (jp[3] * jp[8] - jp[5] * jp[6]) +
                           jp[2] * (jp[3] * jp[7] - jp[4] * jp[6]);
        double d[3];
        for (int c = 0; c < 3; ++c) {
            double mm[9];
            memcpy(mm, jp, sizeof mm);
            for (int r = 0; r < 3; ++r) mm[3 * r + c] = f[r];
            d[c] = (mm[0] * (mm[4] * mm[8] - mm[5] * mm[7]) - mm[1] * (mm[3] * mm[8] - mm[5] * mm[6]) +
                    mm[2] * (mm[3] * mm[7] - mm[4] * mm[6])) /
                   det;
        }
        for (int i = 0; i < 3; ++i) x[i] -= d[i];
        last = norm_inf(d, 3);
        if (!(last < 1e3)) break;
    }
    cr_expect(!(last < 1e-10), "the printed sign of (52) converged (last update %.3g)", last);
    sok3_workspace w;
    sok3_workspace_init(&w);
    double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    cr_expect_eq(sok3_munthe_kaas.step(sys, &w, dt, p, NULL), SOK3_OK, "the corrected sign must converge");
}

/* ---- hard cases: every failure leaves the state exactly as it was ---- */

static void expect_failure_unchanged(const sok3_system *sys, const sok3_stepper *st, sok3_workspace *w, double dt,
                                     const double pi_in[3], int with_a, int expected)
{
    double pi[3] = {pi_in[0], pi_in[1], pi_in[2]}, a[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double pi_copy[3], a_copy[9];
    memcpy(pi_copy, pi, sizeof pi);
    memcpy(a_copy, a, sizeof a);
    const unsigned long steps = w->steps, iterations = w->iterations, failures = w->failures;
    sok3_workspace before = *w;
    int rc = st->step(sys, w, dt, pi, with_a ? a : NULL);
    cr_expect_eq(rc, expected, "%s %s dt %g: got %d (%s), expected %d (%s)", sys->model->name, st->name, dt, rc,
                 sok3_strerror(rc), expected, sok3_strerror(expected));
    cr_expect(memcmp(pi, pi_copy, sizeof pi) == 0, "pi changed on failure");
    cr_expect(memcmp(a, a_copy, sizeof a) == 0, "A changed on failure");
    cr_expect_eq(w->steps, steps);
    cr_expect_eq(w->iterations, iterations);
    cr_expect_eq(w->failures, failures + 1);
    before.failures = w->failures; /* all else, the predictor history included, as it was */
    cr_expect(memcmp(&before, w, sizeof before) == 0, "the workspace changed on failure");
}

Test(hard_cases, a_step_onto_the_cayley_pole_is_singular)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 10.0, sc->pi0, 1, SOK3_ESINGULAR);
    expect_failure_unchanged(sys, &sok3_munthe_kaas, &w, 10.0, sc->pi0, 0, SOK3_ESINGULAR);
}

Test(hard_cases, newton_non_convergence_at_a_huge_step)
{
    const sok3_scene *sc = scene("definite_k");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    w.max_iter = 3;
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 5.0, sc->pi0, 1, SOK3_ENOCONV);
    expect_failure_unchanged(sys, &sok3_munthe_kaas, &w, 5.0, sc->pi0, 0, SOK3_ENOCONV);
}

Test(hard_cases, nan_and_inf_inputs_are_rejected)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    const double bad[][3] = {{NAN, 1, 1}, {0, INFINITY, 1}, {0, 1, -INFINITY}};
    for (int k = 0; k < 3; ++k) {
        expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 0.125, bad[k], 0, SOK3_ENONFINITE);
        expect_failure_unchanged(sys, &sok3_munthe_kaas, &w, 0.125, bad[k], 0, SOK3_ENONFINITE);
    }
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, NAN, sc->pi0, 0, SOK3_ENONFINITE);
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, INFINITY, sc->pi0, 0, SOK3_ENONFINITE);
}

Test(hard_cases, bad_arguments_are_rejected)
{
    const sok3_scene *sc = scene("stabilized_s7");
    /* the scene's model without its Munthe-Kaas kernels (every compiled-in model has them) */
    sok3_model no_mk = *sc->system->model;
    no_mk.mk_residual = NULL, no_mk.mk_jacobian = NULL, no_mk.mk_jacobian0 = NULL;
    sok3_system no_mk_sys = *sc->system;
    no_mk_sys.model = &no_mk;
    const sok3_system *sys = &no_mk_sys;
    sok3_workspace w;
    sok3_workspace_init(&w);
    expect_failure_unchanged(sys, &sok3_munthe_kaas, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
    w.full_newton = 1;
    expect_failure_unchanged(sys, &sok3_munthe_kaas, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
    sok3_workspace_init(&w);
    w.tol = 0;
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
    sok3_workspace_init(&w);
    w.max_iter = 0;
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
    sok3_workspace_init(&w);
    double pi[3] = {1, 1, 1};
    cr_expect_eq(sok3_lewis_simo.step(NULL, &w, 0.1, pi, NULL), SOK3_EINVAL);
    cr_expect_eq(sok3_munthe_kaas.step(NULL, &w, 0.1, pi, NULL), SOK3_EINVAL);
    cr_expect_eq(sok3_lewis_simo.step(sys, NULL, 0.1, pi, NULL), SOK3_EINVAL);
    cr_expect_eq(sok3_lewis_simo.step(sys, &w, 0.1, NULL, NULL), SOK3_EINVAL);
    sok3_system unbound;
    double par[64];
    cr_assert_eq(sok3_system_bind(&unbound, &sok3_parametric, sys->inertia, sys->gains, par, 64), SOK3_OK);
    unbound.par = NULL; /* a parametric system without its parameter block */
    expect_failure_unchanged(&unbound, &sok3_lewis_simo, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
    expect_failure_unchanged(&unbound, &sok3_munthe_kaas, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
}

Test(hard_cases, zero_momentum_stays_zero)
{
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        const sok3_system *sys = sc->system;
        sok3_workspace w;
        sok3_workspace_init(&w);
        double pi[3] = {0, 0, 0};
        for (int n = 0; n < 10; ++n) cr_assert_eq(sok3_lewis_simo.step(sys, &w, sc->dt, pi, NULL), SOK3_OK);
        cr_expect(pi[0] == 0 && pi[1] == 0 && pi[2] == 0, "%s: pi left 0", sc->name);
    }
}

/* An equilibrium on a principal axis: the other components stay exactly zero. */
Test(hard_cases, momentum_on_a_principal_axis_stays_on_it_exactly)
{
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        const sok3_system *sys = sc->system;
        for (int axis = 0; axis < 3; ++axis) {
            sok3_workspace w;
            sok3_workspace_init(&w);
            double pi[3] = {0, 0, 0};
            pi[axis] = 2;
            for (int n = 0; n < 100; ++n) cr_assert_eq(sok3_lewis_simo.step(sys, &w, sc->dt, pi, NULL), SOK3_OK);
            for (int i = 0; i < 3; ++i)
                if (i != axis)
                    cr_expect(pi[i] == 0, "%s axis %d: component %d = %.3g", sc->name, axis + 1, i + 1, pi[i]);
            /* the magnitude to round-off: C(X) pi divides two roundings of the same polynomial */
            cr_expect_lt(fabs(pi[axis] - 2), 1e-13, "%s axis %d: %.17g", sc->name, axis + 1, pi[axis]);
        }
    }
}

/* Section 7 (MATH 1d): L = K - eb3 I1 H is conserved; on either side of the separatrix its sign
 * decides the family of the orbit, and Lewis-Simo keeps it. */
Test(hard_cases, near_the_separatrix_the_sign_of_l_is_kept)
{
    const sok3_scene *sc = scene("stabilized_s7");
    const sok3_system *sys = sc->system;
    const sok3_model *m = sys->model;
    const double eb3 = 1 - sys->gains[2], i1 = sys->inertia[0];
    const double a2 = 1 / sys->inertia[0] - 1 / sys->inertia[2], a3 = 1 / sys->inertia[1] - 1 / sys->inertia[0];
    const double alpha_s = atan(sqrt(eb3 * a3 / a2)); /* (78) corrected */
    const double deltas[] = {-1e-6, 1e-6, -1e-9, 1e-9};
    for (int k = 0; k < 4; ++k) {
        const double al = alpha_s + deltas[k];
        double pi[3] = {0, 2 * cos(al), 2 * sin(al)}; /* (72) with beta = pi/2 */
        const double l0 = m->casimir(sys->par, pi) - eb3 * i1 * m->energy(sys->par, pi);
        sok3_workspace w;
        sok3_workspace_init(&w);
        for (int n = 0; n < 10000; ++n) {
            cr_assert_eq(sok3_lewis_simo.step(sys, &w, 0.1, pi, NULL), SOK3_OK);
            const double l = m->casimir(sys->par, pi) - eb3 * i1 * m->energy(sys->par, pi);
            if ((l > 0) != (l0 > 0)) {
                cr_expect_fail("delta %g: L changed sign at step %d (%.3g -> %.3g)", deltas[k], n, l0, l);
                break;
            }
        }
        cr_expect((l0 > 0) == (deltas[k] < 0), "delta %g: L0 = %.3g has the wrong sign", deltas[k], l0);
    }
}

Test(hard_cases, configuration_overflow_is_detected_not_written)
{
    /* For indefinite K, |A| grows like e^{5.5 t} (MATH 1a): it overflows double near t = 128. */
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, a[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    long n = 0;
    int rc = SOK3_OK;
    for (; n < 100000 && rc == SOK3_OK; ++n) rc = sok3_lewis_simo.step(sys, &w, 0.125, pi, a);
    cr_expect_eq(rc, SOK3_ENONFINITE, "overflow not reported (rc %d after %ld steps)", rc, n);
    for (int i = 0; i < 9; ++i) cr_expect(isfinite(a[i]), "A[%d] = %g written", i, a[i]);
    cr_log_info("configuration overflow reported at t = %g", (double)(n - 1) * 0.125);
    cr_expect_gt((double)n * 0.125, 50.0);
}

/* ---- the driver ---- */

Test(trajectory, writes_every_nth_state_from_t_zero)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    sok3_row rows[32];
    sok3_memory_sink ms;
    sok3_sink sink = sok3_memory_sink_make(&ms, rows, 32);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    long done = -1;
    cr_assert_eq(sok3_trajectory(sys, &sok3_lewis_simo, &w, 0.125, 24, 8, pi, NULL, &sink, &done), SOK3_OK);
    cr_expect_eq(done, 24);
    cr_expect_eq(ms.count, 4u);
    const double t[] = {0, 1, 2, 3};
    for (int i = 0; i < 4; ++i) cr_expect(rows[i].t == t[i], "row %d: t = %.17g", i, rows[i].t);
    cr_expect(memcmp(rows[3].pi, pi, sizeof pi) == 0);
    /* a full buffer is an error, not a silent truncation */
    sok3_memory_sink small;
    sok3_sink s2 = sok3_memory_sink_make(&small, rows, 2);
    cr_expect_eq(sok3_trajectory(sys, &sok3_lewis_simo, &w, 0.125, 24, 8, pi, NULL, &s2, &done), SOK3_ESINK);
}

Test(trajectory, reports_where_a_run_fails)
{
    const sok3_scene *sc = scene("definite_k");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    w.max_iter = 2;
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    long done = -1;
    cr_expect_eq(sok3_trajectory(sys, &sok3_lewis_simo, &w, 2.0, 10, 1, pi, NULL, NULL, &done), SOK3_ENOCONV);
    cr_expect_eq(done, 0);
    cr_expect(memcmp(pi, sc->pi0, sizeof pi) == 0);
}

/* An attitude method that fails on its k-th call (and is akw_cayley before): a failure at a chosen
 * step of one trajectory, which no real method offers on demand. */
static int attitude_calls_left;
static int akw_failing_at_k(const sok3_system *sys, sok3_attitude_workspace *aw, double dt, const double pi_n[3],
                            const double pi_np1[3], sok3_attitude_state *st)
{
    if (--attitude_calls_left == 0) return SOK3_ENONFINITE;
    return sok3_attitude_akw_cayley.step(sys, aw, dt, pi_n, pi_np1, st);
}

/* A failed attitude step undoes the dynamics step: pi, the attitude and the stepper's workspace
 * (counts, predictor history, the exact flow's cursor) are byte for byte those after step k - 1
 * of a separate run, for each dynamics method. */
Test(trajectory, a_failed_attitude_step_restores_the_stepper_workspace)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_attitude_method failing = sok3_attitude_akw_cayley;
    failing.step = akw_failing_at_k;
    const sok3_stepper *steppers[3] = {&sok3_lewis_simo, &sok3_munthe_kaas, &sok3_exact_flow};
    const double q0[4] = {0, 0, 0, 1};
    const long k = 12;
    for (int is = 0; is < 3; ++is) {
        sok3_workspace wa, wb; /* zeroed first: the padding is compared too */
        memset(&wa, 0, sizeof wa);
        memset(&wb, 0, sizeof wb);
        sok3_workspace_init(&wa);
        sok3_workspace_init(&wb);
        sok3_attitude_workspace awa, awb;
        sok3_attitude_workspace_init(&awa);
        sok3_attitude_workspace_init(&awb);
        sok3_attitude_state sa, sb;
        cr_assert_eq(sok3_attitude_init(&sa, q0), SOK3_OK);
        cr_assert_eq(sok3_attitude_init(&sb, q0), SOK3_OK);
        double pa[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, pb[3] = {pa[0], pa[1], pa[2]};
        long done = -1;
        cr_assert_eq(sok3_trajectory_attitude(sys, steppers[is], &wa, &sok3_attitude_akw_cayley, &awa, 0.125, k - 1, 1,
                                              pa, &sa, NULL, &done),
                     SOK3_OK);
        attitude_calls_left = (int)k;
        cr_assert_eq(sok3_trajectory_attitude(sys, steppers[is], &wb, &failing, &awb, 0.125, 3 * k, 1, pb, &sb, NULL,
                                              &done),
                     SOK3_ENONFINITE);
        cr_expect_eq(done, k - 1, "%s: done %ld", steppers[is]->name, done);
        cr_expect(memcmp(pa, pb, sizeof pa) == 0, "%s: pi is not that of step k - 1", steppers[is]->name);
        cr_expect(memcmp(&sa, &sb, sizeof sa) == 0, "%s: the attitude is not that of step k - 1", steppers[is]->name);
        cr_expect_eq(wb.steps, wa.steps, "%s: %lu steps counted, %lu taken", steppers[is]->name, wb.steps, wa.steps);
        cr_expect(memcmp(&wa, &wb, sizeof wa) == 0, "%s: the stepper workspace is not that after step k - 1",
                  steppers[is]->name);
        /* and the run continues from there as the separate run does */
        cr_assert_eq(steppers[is]->step(sys, &wa, 0.125, pa, NULL), SOK3_OK);
        cr_assert_eq(steppers[is]->step(sys, &wb, 0.125, pb, NULL), SOK3_OK);
        cr_expect(memcmp(pa, pb, sizeof pa) == 0, "%s: the next step differs", steppers[is]->name);
    }
}

/* MATH 1a: A_{n+1} pi_{n+1} = A_n cay(X^K) cay(-X^K) pi_n = A_n pi_n: the spatial momentum is
 * conserved, to round-off relative to |A| |pi| (A itself grows for indefinite K). */
Test(lewis_simo, conserves_the_spatial_momentum_with_the_configuration)
{
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        const sok3_system *sys = sc->system;
        sok3_workspace w;
        sok3_workspace_init(&w);
        double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, a[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        double worst = 0;
        for (int n = 0; n < 200; ++n) {
            cr_assert_eq(sok3_lewis_simo.step(sys, &w, sc->dt, pi, a), SOK3_OK);
            double ap[3], na = norm_inf(a, 9);
            for (int i = 0; i < 3; ++i) ap[i] = a[3 * i] * pi[0] + a[3 * i + 1] * pi[1] + a[3 * i + 2] * pi[2];
            const double e = max_abs_diff(ap, sc->pi0, 3) / (na * norm_inf(pi, 3));
            if (!(e <= worst)) worst = e;
        }
        cr_expect_lt(worst, 1e-13, "%s: A pi drifts by %.3g relative to |A||pi|", sc->name, worst);
    }
}

/* Every real type runs the same step (dt = 1/8, exact in each): long double and binary128 conserve H and K to their own
 * round-off and agree with double to double round-off over a short run. */
Test(lewis_simo, runs_in_long_double_and_binary128)
{
    const sok3_scene *sd = scene("stabilized_s7");
    const sok3_scene_l *sl = &sok3_scene_stabilized_s7_l;
    const sok3_system_l *ysl = sl->system;
    sok3_workspace wd;
    sok3_workspace_l wl;
    sok3_workspace_init(&wd);
    sok3_workspace_init_l(&wl);
    wl.tol = 1e-17L;
    double pd[3] = {sd->pi0[0], sd->pi0[1], sd->pi0[2]};
    long double pl[3] = {sl->pi0[0], sl->pi0[1], sl->pi0[2]};
    const long double h0 = ysl->model->energy(ysl->par, pl);
    for (int n = 0; n < 1000; ++n) {
        cr_assert_eq(sok3_lewis_simo.step(sd->system, &wd, 0.125, pd, NULL), SOK3_OK);
        cr_assert_eq(sok3_lewis_simo_l.step(ysl, &wl, 0.125L, pl, NULL), SOK3_OK);
    }
    const long double dh = ysl->model->energy(ysl->par, pl) / h0 - 1;
    cr_expect_lt(fabsl(dh), 1e-17L, "long double H drift %.3Lg", dh);
    for (int i = 0; i < 3; ++i)
        cr_expect_lt(fabs(pd[i] - (double)pl[i]), 1e-12, "component %d: double %.17g, long double %.20Lg", i, pd[i], pl[i]);
#ifdef SOK3_HAVE_FLOAT128
    const sok3_scene_q *sq = &sok3_scene_stabilized_s7_q;
    const sok3_system_q *ysq = sq->system;
    sok3_workspace_q wq;
    sok3_workspace_init_q(&wq);
    wq.tol = (sok3_float128)1e-30;
    sok3_float128 pq[3] = {sq->pi0[0], sq->pi0[1], sq->pi0[2]};
    const sok3_float128 hq0 = ysq->model->energy(ysq->par, pq);
    for (int n = 0; n < 1000; ++n)
        cr_assert_eq(sok3_lewis_simo_q.step(ysq, &wq, (sok3_float128)0.125, pq, NULL), SOK3_OK);
    sok3_float128 dq = ysq->model->energy(ysq->par, pq) / hq0 - 1;
    if (dq < 0) dq = -dq;
    cr_expect_lt((double)dq, 1e-31, "binary128 H drift %.3g", (double)dq);
    for (int i = 0; i < 3; ++i)
        cr_expect_lt(fabsl(pl[i] - (long double)pq[i]), 1e-15L, "component %d: long double %.20Lg, binary128 %.20Lg", i,
                     pl[i], (long double)pq[i]);
#endif
}

/* The parametric model in long double and binary128: bound by the runtime, its steps agree with
 * the scene's specialised kernels of the same type. */
Test(lewis_simo, parametric_long_double_and_binary128_match_the_specialised_steps)
{
    const sok3_scene_l *sl = &sok3_scene_stabilized_s7_l;
    const sok3_system_l *ysl = sl->system;
    sok3_system_l ml;
    long double parl[SOK3_PARAMETRIC_NPAR];
    cr_assert_eq(sok3_system_bind_l(&ml, &sok3_parametric_l, ysl->inertia, ysl->gains, parl, SOK3_PARAMETRIC_NPAR),
                 SOK3_OK);
    long double zero[3] = {0, 0, 0};
    cr_expect_eq(sok3_system_bind_l(&ml, &sok3_parametric_l, zero, ysl->gains, parl, SOK3_PARAMETRIC_NPAR),
                 SOK3_EDOMAIN);
    sok3_workspace_l w1, w2;
    sok3_workspace_init_l(&w1);
    sok3_workspace_init_l(&w2);
    long double a[3] = {sl->pi0[0], sl->pi0[1], sl->pi0[2]};
    long double b[3] = {a[0], a[1], a[2]};
    for (int n = 0; n < 200; ++n) {
        cr_assert_eq(sok3_lewis_simo_l.step(ysl, &w1, 0.125L, a, NULL), SOK3_OK);
        cr_assert_eq(sok3_lewis_simo_l.step(&ml, &w2, 0.125L, b, NULL), SOK3_OK);
    }
    for (int i = 0; i < 3; ++i) cr_expect_lt(fabsl(a[i] - b[i]), 1e-16L, "long double component %d", i);
#ifdef SOK3_HAVE_FLOAT128
    const sok3_scene_q *sq = &sok3_scene_stabilized_s7_q;
    const sok3_system_q *ysq = sq->system;
    sok3_system_q mq;
    sok3_float128 parq[SOK3_PARAMETRIC_NPAR];
    cr_assert_eq(sok3_system_bind_q(&mq, &sok3_parametric_q, ysq->inertia, ysq->gains, parq, SOK3_PARAMETRIC_NPAR),
                 SOK3_OK);
    sok3_workspace_q q1, q2;
    sok3_workspace_init_q(&q1);
    sok3_workspace_init_q(&q2);
    sok3_float128 c[3] = {sq->pi0[0], sq->pi0[1], sq->pi0[2]};
    sok3_float128 d[3] = {c[0], c[1], c[2]};
    for (int n = 0; n < 200; ++n) {
        cr_assert_eq(sok3_lewis_simo_q.step(ysq, &q1, (sok3_float128)0.125, c, NULL), SOK3_OK);
        cr_assert_eq(sok3_lewis_simo_q.step(&mq, &q2, (sok3_float128)0.125, d, NULL), SOK3_OK);
    }
    for (int i = 0; i < 3; ++i) {
        sok3_float128 e = c[i] - d[i];
        if (e < 0) e = -e;
        cr_expect_lt((double)e, 1e-30, "binary128 component %d", i);
    }
#endif
}

/* ---- the fused Newton kernel, the history predictor and the Newton-Kantorovich acceptance ---- */

TestSuite(newton, .timeout = 120);

/* paper_s4 at dt = 2^-6: once six steps are in the history, every step ends after exactly one
 * Newton iteration (the extrapolated start is within ~3e-10 of the root and the bound of
 * sok3/stepper.h accepts the first iterate); the residual-kernel path takes the same counts. */
Test(newton, one_iteration_per_step_from_the_history)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_model residual_model = *sys->model;
    residual_model.ls_newton = NULL; /* ls_residual and the 3x3 solve */
    sok3_system residual_path = *sys;
    residual_path.model = &residual_model;
    const sok3_system *systems[2] = {sys, &residual_path};
    for (int k = 0; k < 2; ++k) {
        sok3_workspace w;
        sok3_workspace_init(&w);
        double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        int more = 0;
        for (int n = 0; n < 1920; ++n) {
            cr_assert_eq(sok3_lewis_simo.step(systems[k], &w, 0x1p-6, p, NULL), SOK3_OK);
            if (n >= 6 && w.last_iterations != 1) ++more;
        }
        cr_expect_eq(more, 0, "%s path: %d steps after the first six took more than one iteration",
                     k ? "residual" : "fused", more);
        cr_expect_eq(w.history_len, 6);
        cr_log_info("%s path: %.4f iterations/step over 1920 steps", k ? "residual" : "fused",
                    (double)w.iterations / (double)w.steps);
    }
}

/* What the bound accepts is the root to round-off. Every step of a double trajectory (history
 * predictor, one iteration where the bound allows) against the same step in long double from a
 * fresh workspace, Newton converged to 1e-18 without history. Round-off of the step itself is a
 * few u |pi| (more at large dt, where C(X) pi amplifies the round-off of x by |Kmat| |x|); an
 * iterate accepted off the root by even the tolerance 1e-14 dt |S^-1 pi| would move pi by
 * ~1e-14 |pi|, far above the 16 u |pi| allowed. Indefinite K (paper_s4) and the section-7 scene,
 * dt from 1/4 (several iterations, det(1 - X^K/2) far from 1) to 2^-9. */
Test(newton, accepted_iterates_are_the_root_to_round_off)
{
    const char *names[2] = {"paper_s4", "stabilized_s7"};
    for (int is = 0; is < 2; ++is) {
        const sok3_scene *sc = scene(names[is]);
        const sok3_system *sys = sc->system;
        sok3_system_l ml;
        long double parl[SOK3_PARAMETRIC_NPAR];
        long double inl[3], gnl[3];
        for (int i = 0; i < 3; ++i) inl[i] = sys->inertia[i], gnl[i] = sys->gains[i];
        cr_assert_eq(sok3_system_bind_l(&ml, &sok3_parametric_l, inl, gnl, parl, SOK3_PARAMETRIC_NPAR), SOK3_OK);
        const double dts[5] = {0.25, 0x1p-3, 0x1p-5, 0x1p-6, 0x1p-9};
        for (int id = 0; id < 5; ++id) {
            const double dt = dts[id];
            sok3_workspace w;
            sok3_workspace_init(&w);
            double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, worst = 0;
            for (int n = 0; n < 400; ++n) {
                long double q[3] = {p[0], p[1], p[2]};
                cr_assert_eq(sok3_lewis_simo.step(sys, &w, dt, p, NULL), SOK3_OK);
                sok3_workspace_l wl;
                sok3_workspace_init_l(&wl);
                wl.extrapolation = 0;
                wl.tol = 1e-18L;
                wl.predictor = 3;
                cr_assert_eq(sok3_lewis_simo_l.step(&ml, &wl, dt, q, NULL), SOK3_OK);
                const double scale = norm_inf(p, 3);
                for (int i = 0; i < 3; ++i) worst = fmax(worst, (double)fabsl((long double)p[i] - q[i]) / scale);
            }
            cr_log_info("%s dt = %g: %.3f iterations/step, worst step error %.2g |pi|", names[is], dt,
                        (double)w.iterations / (double)w.steps, worst);
            cr_expect(worst <= 16 * 0x1p-53, "%s dt = %g: a step is %.3g |pi| off the long double step", names[is], dt,
                      worst);
        }
    }
}

/* The history is used only when the step continues the last one: a different pi (one ulp), dt or
 * model starts afresh, so the step equals, bit for bit, the step from a new workspace. */
Test(newton, the_history_restarts_unless_the_trajectory_continues)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_system other = *sys; /* another system of the same model and body */
    const double dt = 0x1p-6;
    for (int variant = 0; variant < 3; ++variant) {
        sok3_workspace w;
        sok3_workspace_init(&w);
        double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        for (int n = 0; n < 20; ++n) cr_assert_eq(sok3_lewis_simo.step(sys, &w, dt, p, NULL), SOK3_OK);
        cr_assert_eq(w.history_len, 6);
        double h = dt;
        const sok3_system *ss = sys;
        if (variant == 0) p[1] = nextafter(p[1], 10);
        if (variant == 1) h = dt * 0.5;
        if (variant == 2) ss = &other;
        double fresh[3] = {p[0], p[1], p[2]};
        sok3_workspace wf;
        sok3_workspace_init(&wf);
        cr_assert_eq(sok3_lewis_simo.step(ss, &w, h, p, NULL), SOK3_OK);
        cr_assert_eq(sok3_lewis_simo.step(ss, &wf, h, fresh, NULL), SOK3_OK);
        cr_expect(memcmp(p, fresh, sizeof p) == 0, "variant %d: the step used a stale history", variant);
        cr_expect_eq(w.history_len, 1, "variant %d: the history was not restarted", variant);
        cr_expect_eq(w.last_iterations, wf.last_iterations);
    }
}

/* Every extrapolation order, and none, lands on the same trajectory (to round-off); orders
 * outside 0..6 are refused. */
Test(newton, every_extrapolation_order_gives_the_same_trajectory)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    double ref[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    sok3_workspace w0;
    sok3_workspace_init(&w0);
    w0.extrapolation = 0;
    for (int n = 0; n < 500; ++n) cr_assert_eq(sok3_lewis_simo.step(sys, &w0, 0x1p-6, ref, NULL), SOK3_OK);
    for (int order = 1; order <= 6; ++order) {
        sok3_workspace w;
        sok3_workspace_init(&w);
        w.extrapolation = order;
        double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        for (int n = 0; n < 500; ++n) cr_assert_eq(sok3_lewis_simo.step(sys, &w, 0x1p-6, p, NULL), SOK3_OK);
        cr_expect(max_abs_diff(p, ref, 3) <= 1e-13 * norm_inf(ref, 3), "order %d: %.3g off", order, max_abs_diff(p, ref, 3));
        cr_log_info("extrapolation %d: %.3f iterations/step (none: %.3f)", order, (double)w.iterations / (double)w.steps,
                    (double)w0.iterations / (double)w0.steps);
        if (order == 6) cr_expect_lt(w.iterations, w0.iterations, "the history predictor saves no iteration");
    }
    sok3_workspace w;
    sok3_workspace_init(&w);
    w.extrapolation = 7;
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
    sok3_workspace_init(&w);
    w.extrapolation = -1;
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 0.1, sc->pi0, 0, SOK3_EINVAL);
}

/* A failure in the middle of a trajectory (a step onto the Cayley pole) leaves the history as it
 * was, and the trajectory continues on it. */
Test(newton, a_failure_keeps_the_history)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    for (int n = 0; n < 10; ++n) cr_assert_eq(sok3_lewis_simo.step(sys, &w, 0x1p-6, p, NULL), SOK3_OK);
    expect_failure_unchanged(sys, &sok3_lewis_simo, &w, 10.0, p, 0, SOK3_ESINGULAR);
    cr_assert_eq(sok3_lewis_simo.step(sys, &w, 0x1p-6, p, NULL), SOK3_OK);
    cr_expect_eq(w.last_iterations, 1, "the history was lost: %d iterations", w.last_iterations);
}

/* A start from the history that fails (here a corrupted history puts it beyond the Cayley pole)
 * is retried from the sweeps: the step then equals, bit for bit, the step from a new workspace,
 * for Lewis-Simo (fused and residual paths) and Munthe-Kaas. */
Test(newton, a_failed_start_from_the_history_is_retried_from_the_sweeps)
{
    const sok3_scene *sc = scene("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_model residual_model = *sys->model;
    residual_model.ls_newton = NULL;
    sok3_system residual_path = *sys;
    residual_path.model = &residual_model;
    const sok3_system *systems[3] = {sys, &residual_path, sys};
    for (int k = 0; k < 3; ++k) {
        int (*step)(const sok3_system *, sok3_workspace *, double, double *, double *) =
            k == 2 ? sok3_munthe_kaas.step : sok3_lewis_simo.step;
        sok3_workspace w;
        sok3_workspace_init(&w);
        double p[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
        for (int n = 0; n < 10; ++n) cr_assert_eq(step(systems[k], &w, 0x1p-6, p, NULL), SOK3_OK);
        for (int j = 0; j < 6; ++j) /* det(1 - X^K/2) = 1 - 10^2 - 10^2 < 0 at x = (10, 10, 0) */
            w.history[j][0] = w.history[j][1] = 10, w.history[j][2] = 0;
        double fresh[3] = {p[0], p[1], p[2]};
        sok3_workspace wf;
        sok3_workspace_init(&wf);
        cr_assert_eq(step(systems[k], &w, 0x1p-6, p, NULL), SOK3_OK, "case %d: the retry from the sweeps failed", k);
        cr_assert_eq(step(systems[k], &wf, 0x1p-6, fresh, NULL), SOK3_OK);
        cr_expect(memcmp(p, fresh, sizeof p) == 0, "case %d: the retried step differs from a fresh one", k);
        cr_expect_eq(w.last_iterations, wf.last_iterations + 1, "case %d: %d iterations, fresh %d + the failed start", k,
                     w.last_iterations, wf.last_iterations);
    }
}

/* The recoverable class: exactly the codes a smaller dt can cure; every code has a description. */
Test(status, recoverable_is_the_cayley_pole_and_non_convergence)
{
    const int recoverable[] = {SOK3_ESINGULAR, SOK3_ENOCONV};
    const int other[] = {SOK3_OK, SOK3_EINVAL, SOK3_EDOMAIN, SOK3_ENONFINITE, SOK3_ESINK, -1, 99};
    for (size_t i = 0; i < sizeof recoverable / sizeof recoverable[0]; ++i)
        cr_expect(sok3_status_recoverable(recoverable[i]), "%d", recoverable[i]);
    for (size_t i = 0; i < sizeof other / sizeof other[0]; ++i)
        cr_expect(!sok3_status_recoverable(other[i]), "%d", other[i]);
    for (int c = SOK3_OK; c <= SOK3_ESINK; ++c) cr_expect_str_neq(sok3_strerror(c), sok3_strerror(99), "%d", c);
    /* a step over the pole is recoverable, and a smaller step then succeeds */
    const sok3_scene *sc = scene("paper_s4");
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    const int rc = sok3_lewis_simo.step(sc->system, &w, 4.0, pi, NULL);
    cr_expect(rc != SOK3_OK && sok3_status_recoverable(rc), "dt = 4: %d (%s)", rc, sok3_strerror(rc));
    cr_expect_eq(sok3_lewis_simo.step(sc->system, &w, 1.0 / 64, pi, NULL), SOK3_OK);
}

/* White box (runtime/exact_add_impl.h, docs/MATH.md 2c): the slope of the exact flow's dn step,
 * 1 / (2 sqrt t) read off t's bits, is within 3.5 % on every binade of double's normal range and
 * never too large below it (down to 0), which is what makes that step contract dn's error. */
#define SOK3_REAL SOK3_REAL_DOUBLE
#include "../runtime/real_math.h"
#include "../runtime/exact_add_impl.h"

Test(exact_step, the_slope_is_within_3_5_percent_and_never_too_large)
{
    double lo = 1, hi = -1;
    for (int e = -1022; e <= 1; ++e)
        for (int k = 0; k < 4096; ++k) {
            const double t = ldexp(1 + k / 4096.0, e), rel = half_rsqrt_guess_(t) * 2 * sqrt(t) - 1;
            lo = rel < lo ? rel : lo;
            hi = rel > hi ? rel : hi;
        }
    cr_log_info("[exact_step] slope on the normal range: relative error in [%.5f, %.5f]", lo, hi);
    cr_assert(lo >= -0.035 && hi <= 0.035, "relative error in [%g, %g]", lo, hi);
    for (double t = 0x1p-1074; t < DBL_MIN; t *= 3) {
        const double ratio = half_rsqrt_guess_(t) * 2 * sqrt(t);
        cr_assert(ratio > 0 && ratio <= 1, "t = %g: slope %g times the true one", t, ratio);
    }
    cr_assert(isfinite(half_rsqrt_guess_(0)) && half_rsqrt_guess_(0) > 0);
}
