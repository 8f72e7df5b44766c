// The exact flow of the momentum (sok3/exact.h, sok3_exact_flow) against the 40-digit Taylor
// reference (reference/taylor.hpp, which shares nothing with it), on every compiled-in scene, on
// random bodies of every sign pattern of b, across the separatrix, and over long runs; the
// blow-up time against an exact value; the step's contract.
//
// Errors are normwise, max_i |Pi_i - ref_i| / |ref|, against the reference of the exact scene
// (the system's constants are its values rounded once), and the bounds say where they come from.
#include <criterion/criterion.h>

#include <cln/float.h>
#include <cln/real.h>

#include <array>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "elliptic.hpp"
#include "from_cln.hpp"
#include "rng.h"
#include "scene.hpp"
#include "taylor.hpp"

extern "C" {
#include "scenes.h"
#include "sok3/sok3.h"
#include "sok3_paper_s4.h" /* the model of stabilized_s7, in every type */
#include "sok3_parametric.h"
}

using GiNaC::ex;
using GiNaC::numeric;

namespace {

double to_double(const cln::cl_F &x) { return cln::double_approx(x); }

// The reference Pi at the times t_k = k * dt (k = 0..n), exact rationals throughout.
std::vector<std::array<double, 3>> reference(const ex inertia[3], const ex gains[3], const ex pi0[3], const numeric &dt,
                                             int n)
{
    const ex q0[4] = {0, 0, 0, 1};
    std::vector<cln::cl_RA> times;
    for (int k = 0; k <= n; ++k) times.push_back(cln::the<cln::cl_RA>((dt * k).to_cl_N()));
    std::vector<std::array<double, 3>> out;
    for (const sok3ref::state &s : sok3ref::integrate(inertia, gains, pi0, q0, times, 40))
        out.push_back({to_double(s.pi[0]), to_double(s.pi[1]), to_double(s.pi[2])});
    return out;
}

double norm_error(const double a[3], const std::array<double, 3> &r)
{
    const double scale = std::fmax(std::fabs(r[0]), std::fmax(std::fabs(r[1]), std::fabs(r[2])));
    double e = 0;
    for (int i = 0; i < 3; ++i) e = std::fmax(e, std::fabs(a[i] - r[i]));
    return e / scale;
}

numeric exact_of(double v) { return numeric(cln::rational(cln::cl_DF(v))); }

// n exact-flow steps of size dt from pi on sys; the worst error against ref (n + 1 rows).
double run_against(const sok3_system *sys, const double pi0[3], double dt, const std::vector<std::array<double, 3>> &ref,
                   int resync = 64)
{
    sok3_workspace w;
    sok3_workspace_init(&w);
    w.exact_resync = resync;
    double pi[3] = {pi0[0], pi0[1], pi0[2]}, worst = norm_error(pi, ref[0]);
    for (size_t k = 1; k < ref.size(); ++k) {
        cr_assert_eq(sok3_exact_flow.step(sys, &w, dt, pi, nullptr), SOK3_OK, "step %zu", k);
        worst = std::fmax(worst, norm_error(pi, ref[k]));
    }
    cr_expect_eq(w.steps, ref.size() - 1);
    return worst;
}

}  // namespace

TestSuite(exact, .timeout = 120);

// Every compiled-in scene whose orbit does not blow up, over 240 of its own steps (paper_s4: dt =
// 1/8 to t = 30): the stepped flow is the closed form to round-off. The bound 4e-14 is the issue's
// 2e-14 target with a factor 2: the b_i are rounded once and the phase error grows as eps lambda t.
Test(exact, every_scene_matches_the_taylor_reference)
{
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        sok3_exact_orbit o;
        const int rc = sok3_exact_orbit_init(&o, sc->system, sc->pi0);
        if (rc == SOK3_EBLOWUP) continue;
        cr_assert_eq(rc, SOK3_OK, "%s: %s", sc->name, sok3_strerror(rc));
        const sok3::scene file = sok3::load_scene(std::string(SOK3_SOURCE_DIR) + "/scenes/" + sc->name + ".toml");
        const numeric dt = GiNaC::ex_to<numeric>(file.dt);
        const int n = 240;
        const std::vector<std::array<double, 3>> ref = reference(file.inertia, file.gains, file.pi0, dt, n);
        const double err = run_against(sc->system, sc->pi0, sc->dt, ref);
        std::fprintf(stderr, "[exact] %-14s orbit kind %d, condition %.3g: worst error %.2e over %d steps of %g\n",
                     sc->name, o.kind, o.condition, err, n, sc->dt);
        cr_expect(err <= 4e-14, "%s: error %.3g against the reference", sc->name, err);
    }
}

// Random bodies and gains of every sign pattern (mixed signs of b: bounded; all of one sign:
// blow-up, checked below) on the parametric model; 20 steps of 1/16 from a random Pi0. Bodies are
// exact rationals (the reference takes them exactly); the parametric system rounds them once.
Test(exact, random_bodies_match_the_reference)
{
    uint64_t g = 0x9e3779b97f4a7c15u;
    int elliptic = 0, blowups = 0, definite = 0, indefinite = 0, about[3] = {0, 0, 0};
    double worst = 0;
    for (int trial = 0; trial < 64; ++trial) {
        const int i3 = 2 + (int)(sok3_rng_next(&g) % 5), i2 = i3 + 1 + (int)(sok3_rng_next(&g) % 4);
        const int i1 = i2 + 1 + (int)(sok3_rng_next(&g) % (unsigned)i3); /* I1 <= I2 + I3 */
        const ex inertia[3] = {numeric(i1, 4), numeric(i2, 4), numeric(i3, 4)};
        const ex gains[3] = {numeric((int)(sok3_rng_next(&g) % 9) - 4, 2), numeric((int)(sok3_rng_next(&g) % 9) - 4, 2),
                             numeric((int)(sok3_rng_next(&g) % 9) - 4, 2)};
        bool unit = false;
        for (const ex &e : gains) unit = unit || e == 1;
        if (unit) continue;
        double I[3], eps[3], pi0[3], par[SOK3_PARAMETRIC_NPAR];
        ex pi_ex[3];
        for (int i = 0; i < 3; ++i) {
            I[i] = GiNaC::ex_to<numeric>(inertia[i]).to_double();
            eps[i] = GiNaC::ex_to<numeric>(gains[i]).to_double();
            pi0[i] = sok3_rng_uniform(&g, -1.5, 1.5);
            pi_ex[i] = exact_of(pi0[i]);
        }
        sok3_system sys;
        cr_assert_eq(sok3_system_bind(&sys, &sok3_parametric, I, eps, par, SOK3_PARAMETRIC_NPAR), SOK3_OK);
        sok3_exact_orbit o;
        const int rc = sok3_exact_orbit_init(&o, &sys, pi0);
        if (rc == SOK3_EBLOWUP) {
            ++blowups;
            continue;
        }
        cr_assert_eq(rc, SOK3_OK);
        cr_expect(o.kind == SOK3_ORBIT_ELLIPTIC, "trial %d: kind %d", trial, o.kind);
        ++elliptic;
        /* K (sys.kdiag) definite or indefinite; the orbit's axis p (D > 0 about one of the two
           axes other than o, D < 0 about the other: counted by axis) */
        const bool def = (sys.kdiag[0] > 0) == (sys.kdiag[1] > 0) && (sys.kdiag[1] > 0) == (sys.kdiag[2] > 0);
        ++(def ? definite : indefinite);
        ++about[o.p];
        const std::vector<std::array<double, 3>> ref = reference(inertia, gains, pi_ex, numeric(1, 16), 20);
        const double err = run_against(&sys, pi0, 1.0 / 16, ref);
        worst = std::fmax(worst, err);
        cr_expect(err <= 1e-13 * o.condition, "trial %d: error %.3g (condition %.3g)", trial, err, o.condition);
    }
    std::fprintf(stderr,
                 "[exact] random bodies: %d elliptic (worst error %.2e; K definite %d, indefinite %d; about axis 1, 2, 3: "
                 "%d, %d, %d), %d blow-up\n",
                 elliptic, worst, definite, indefinite, about[0], about[1], about[2], blowups);
    cr_expect(elliptic >= 8 && blowups >= 2, "the draws covered %d elliptic and %d blow-up orbits", elliptic, blowups);
    cr_expect(definite > 0 && indefinite > 0, "K definite %d, indefinite %d", definite, indefinite);
    cr_expect((about[0] > 0) + (about[1] > 0) + (about[2] > 0) >= 3, "orbits about every axis: %d %d %d", about[0],
              about[1], about[2]);
}

// Both sides of the separatrix of paper_s4 (orbits about Pi2 and about Pi3 meet where D = 0):
// Pi0 = (0, 2 cos al, 2 sin al) with al = alpha_s (1 +- r), r from 1e-1 to 1e-12. The error is
// compared with the problem's own conditioning: the change of the reference under a relative
// change of 2^-52 of Pi0 (the two 40-digit runs), plus round-off.
Test(exact, separatrix_sweep_within_the_conditioning)
{
    const sok3_system *sys = sok3_scene_find("paper_s4")->system;
    const ex inertia[3] = {1, numeric(7, 10), numeric(2, 5)}, gains[3] = {0, 0, 5};
    // tan^2 alpha_s = eb3 a3 / a2 (MATH.md 1d): a2 = 1 - 5/2 = -3/2, a3 = 10/7 - 1 = 3/7, eb3 = -4
    const double alpha_s = std::atan(std::sqrt((-4.0 * 3.0 / 7.0) / -1.5));
    double worst_ratio = 0;
    int sides[2] = {0, 0};
    for (int e = 1; e <= 12; e += 1)
        for (int side = -1; side <= 1; side += 2) {
            const double al = alpha_s * (1 + side * std::pow(10.0, -e));
            const double pi0[3] = {0, 2 * std::cos(al), 2 * std::sin(al)};
            sok3_exact_orbit o;
            cr_assert_eq(sok3_exact_orbit_init(&o, sys, pi0), SOK3_OK);
            ++sides[o.p == 1 ? 0 : 1];
            const ex p0[3] = {0, exact_of(pi0[1]), exact_of(pi0[2])};
            const ex p1[3] = {0, exact_of(pi0[1]) * (1 + numeric(1, 1L << 52)), exact_of(pi0[2])};
            const int n = 40;
            const auto ref = reference(inertia, gains, p0, numeric(1, 4), n);
            const auto moved = reference(inertia, gains, p1, numeric(1, 4), n);
            double cond = 0;
            for (int k = 0; k <= n; ++k) {
                const double a[3] = {moved[k][0], moved[k][1], moved[k][2]};
                cond = std::fmax(cond, norm_error(a, ref[k]));
            }
            const double err = run_against(sys, pi0, 0.25, ref);
            const double ratio = err / (cond + 4 * DBL_EPSILON);
            worst_ratio = std::fmax(worst_ratio, ratio);
            cr_expect(ratio <= 16, "r = 1e-%d side %d: error %.3g, 1-ulp change of the solution %.3g", e, side, err, cond);
        }
    std::fprintf(stderr, "[exact] separatrix sweep r = 1e-1 .. 1e-12, both sides (%d about Pi2, %d about Pi3): "
                         "worst error / conditioning = %.2f\n", sides[0], sides[1], worst_ratio);
    cr_expect(sides[0] > 0 && sides[1] > 0, "both sides of the separatrix");
}

// 1e5 steps of 1/8 on paper_s4 without re-synchronisation (exact_resync = 0): the renormalised
// recurrence keeps H and K to round-off. (Without the renormalisation sn^2 + cn^2 - 1 grows from
// 3e-15 to 2.6 in 1000 steps, EXACT_FLOW.md 3: this test fails then.)
Test(exact, renormalised_recurrence_keeps_h_and_k)
{
    const sok3_scene *sc = sok3_scene_find("paper_s4");
    const sok3_system *sys = sc->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    w.exact_resync = 0;
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    const double h0 = sys->model->energy(sys->par, pi), k0 = sys->model->casimir(sys->par, pi);
    double dh = 0, dk = 0;
    for (long n = 0; n < 100000; ++n) {
        cr_assert_eq(sok3_exact_flow.step(sys, &w, 0.125, pi, nullptr), SOK3_OK);
        dh = std::fmax(dh, std::fabs(sys->model->energy(sys->par, pi) / h0 - 1));
        dk = std::fmax(dk, std::fabs(sys->model->casimir(sys->par, pi) / k0 - 1));
    }
    std::fprintf(stderr, "[exact] 1e5 steps of 1/8, no resync: max |dH/H| %.2e, |dK/K| %.2e\n", dh, dk);
    cr_expect(dh <= 2e-15 && dk <= 2e-15, "drift dH %.3g, dK %.3g", dh, dk);
    // and the stepped state equals the closed form evaluated at t = 12500 within the phase error
    // eps lambda t (about 1e-11 here)
    sok3_exact_orbit o;
    cr_assert_eq(sok3_exact_orbit_init(&o, sys, sc->pi0), SOK3_OK);
    double direct[3];
    sok3_exact_orbit_at(&o, 12500.0, direct);
    double e = 0;
    for (int i = 0; i < 3; ++i) e = std::fmax(e, std::fabs(direct[i] - pi[i]));
    cr_expect(e <= 64 * DBL_EPSILON * o.lambda * 12500.0, "stepped vs direct at t = 12500: %.3g", e);
}

// A body of paper_s4 with eps2 = 2 (eb2 = -1): every b_i > 0, and the orbit blows up. With the
// symmetric start where w1 = w2 = w3 the dynamics reduce to v' = 2 sqrt(|b1 b2 b3|) v^{3/2} for v =
// w_i: t* = 1 / sqrt(|b1 b2 b3| w) exactly. The Taylor reference reaches 0.999 t* and not 1.001 t*.
Test(exact, blowup_time_is_exact_and_refused)
{
    const double I[3] = {1, 0.7, 0.4}, eps[3] = {0, 2, 0};
    double par[SOK3_PARAMETRIC_NPAR], b[3];
    sok3_system sys;
    cr_assert_eq(sok3_system_bind(&sys, &sok3_parametric, I, eps, par, SOK3_PARAMETRIC_NPAR), SOK3_OK);
    const double one[3] = {1, 1, 1};
    sys.model->rhs(sys.par, one, b);
    cr_assert(b[0] > 0 && b[1] > 0 && b[2] > 0, "b = (%g, %g, %g)", b[0], b[1], b[2]);
    const double pi0[3] = {std::sqrt(b[0]), std::sqrt(b[1]), std::sqrt(b[2])}; /* w_i = 1 */
    sok3_exact_orbit o;
    cr_assert_eq(sok3_exact_orbit_init(&o, &sys, pi0), SOK3_EBLOWUP);
    cr_expect_eq(o.kind, SOK3_ORBIT_BLOWUP);
    const double t_star = 1 / std::sqrt(b[0] * b[1] * b[2]);
    cr_expect(std::fabs(o.t_blowup / t_star - 1) <= 8 * DBL_EPSILON, "t* = %.17g, exact %.17g", o.t_blowup, t_star);
    // backward: W first falls to its minimum (a Pi_i through zero), so the backward time is longer
    cr_expect(o.t_blowup_back > t_star, "backward %.17g", o.t_blowup_back);
    // the step refuses, leaving everything as it was
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {pi0[0], pi0[1], pi0[2]};
    cr_expect_eq(sok3_exact_flow.step(&sys, &w, 0.01, pi, nullptr), SOK3_EBLOWUP);
    cr_expect(pi[0] == pi0[0] && pi[1] == pi0[1] && pi[2] == pi0[2]);
    cr_expect_eq(w.steps, 0u);
    cr_expect_eq(w.failures, 1u);
    // the Taylor reference of the exact body (the doubles above, exactly) agrees on t*
    const ex inertia[3] = {1, exact_of(0.7), exact_of(0.4)}, gains[3] = {0, 2, 0};
    const ex p0[3] = {exact_of(pi0[0]), exact_of(pi0[1]), exact_of(pi0[2])}, q0[4] = {0, 0, 0, 1};
    const numeric before = exact_of(0.999 * t_star), after = exact_of(1.001 * t_star);
    sok3ref::integrate(inertia, gains, p0, q0, {cln::the<cln::cl_RA>(before.to_cl_N())}, 20);
    bool threw = false;
    try {
        sok3ref::integrate(inertia, gains, p0, q0, {cln::the<cln::cl_RA>(after.to_cl_N())}, 20);
    } catch (const std::runtime_error &) {
        threw = true;
    }
    cr_expect(threw, "the reference integrated past 1.001 t*");
}

// The contract: bad arguments and non-finite input fail with the state unchanged.
Test(exact, bad_arguments_leave_the_state)
{
    const sok3_system *sys = sok3_scene_find("paper_s4")->system;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {0.1, 1.9, 0.6}, a[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    cr_expect_eq(sok3_exact_flow.step(sys, &w, 0.1, pi, a), SOK3_EINVAL, "no SO_K(3) configuration");
    cr_expect_eq(sok3_exact_flow.step(nullptr, &w, 0.1, pi, nullptr), SOK3_EINVAL);
    cr_expect_eq(sok3_exact_flow.step(sys, nullptr, 0.1, pi, nullptr), SOK3_EINVAL);
    cr_expect_eq(sok3_exact_flow.step(sys, &w, NAN, pi, nullptr), SOK3_ENONFINITE);
    double bad[3] = {0.1, INFINITY, 0.6};
    cr_expect_eq(sok3_exact_flow.step(sys, &w, 0.1, bad, nullptr), SOK3_ENONFINITE);
    cr_expect(pi[0] == 0.1 && pi[1] == 1.9 && pi[2] == 0.6 && std::isinf(bad[1]));
    cr_expect_eq(w.steps, 0u);
    cr_expect_eq(w.failures, 4u); /* the call without a workspace counts nowhere */
    // an equilibrium stays put; dt < 0 runs the flow backwards
    double eq[3] = {0, 1.5, 0};
    cr_expect_eq(sok3_exact_flow.step(sys, &w, 0.1, eq, nullptr), SOK3_OK);
    cr_expect(eq[0] == 0 && eq[1] == 1.5 && eq[2] == 0);
    double fwd[3] = {0.1, 1.9, 0.6};
    sok3_workspace_init(&w);
    for (int k = 0; k < 100; ++k) cr_assert_eq(sok3_exact_flow.step(sys, &w, 0.1, fwd, nullptr), SOK3_OK);
    sok3_workspace_init(&w);
    for (int k = 0; k < 100; ++k) cr_assert_eq(sok3_exact_flow.step(sys, &w, -0.1, fwd, nullptr), SOK3_OK);
    cr_expect(std::fabs(fwd[0] - 0.1) + std::fabs(fwd[1] - 1.9) + std::fabs(fwd[2] - 0.6) <= 1e-13, "back to the start");
}

// The same flow in long double and binary128 on paper_s4 (stabilized_s7's Pi0, the model in all
// three types), against the reference at t = 30, to the type's round-off times lambda t.
Test(exact, every_precision)
{
    const ex inertia[3] = {1, numeric(7, 10), numeric(2, 5)}, gains[3] = {0, 0, 5};
    const ex pi0[3] = {0, numeric(8, 5), numeric(6, 5)}, q0[4] = {0, 0, 0, 1};
    const sok3ref::state ref = sok3ref::integrate(inertia, gains, pi0, q0, {cln::cl_RA(30)}, 40)[0];
    {
        sok3_workspace_l w;
        sok3_workspace_init_l(&w);
        long double pi[3] = {0, 1.6L, 1.2L};
        for (int k = 0; k < 300; ++k)
            cr_assert_eq(sok3_exact_flow_l.step(sok3_scene_stabilized_s7_l.system, &w, 0.1L, pi, nullptr), SOK3_OK);
        long double e = 0;
        for (int i = 0; i < 3; ++i) e = std::fmax(e, std::fabs(pi[i] - from_cln<long double>(ref.pi[i])));
        std::fprintf(stderr, "[exact] long double: error at t = 30 %.2Le\n", e);
        cr_expect(e <= 1e-16L, "long double: %.3Lg", e);
    }
#ifdef SOK3_HAVE_FLOAT128
    {
        sok3_workspace_q w;
        sok3_workspace_init_q(&w);
        sok3_float128 pi[3] = {0, (sok3_float128)8 / 5, (sok3_float128)6 / 5};
        for (int k = 0; k < 300; ++k)
            cr_assert_eq(sok3_exact_flow_q.step(sok3_scene_stabilized_s7_q.system, &w, (sok3_float128)1 / 10, pi, nullptr),
                         SOK3_OK);
        double e = 0;
        for (int i = 0; i < 3; ++i) e = std::fmax(e, (double)fabsq(pi[i] - from_cln<sok3_float128>(ref.pi[i])));
        std::fprintf(stderr, "[exact] binary128: error at t = 30 %.2e\n", e);
        cr_expect(e <= 1e-28, "binary128: %.3g", e);
    }
#endif
}

// The cursor (sok3/exact.h): sok3_exact_cursor_walk, which steps its lanes a block at a time, gives
// the points of sok3_exact_cursor_next bit for bit, from any starting point (aligned to a block or
// not), across re-synchronisations (resync 1, 3, 64) and without them (0), and leaves the cursor
// where next would; the stepper sok3_exact_flow gives the same points again.
Test(exact, cursor_walk_equals_next_bit_for_bit)
{
    const sok3_scene *sc = sok3_scene_find("paper_s4");
    cr_assert(sc);
    for (int resync : {0, 1, 3, 64}) {
        for (long head : {0L, 1L, 2L, 3L, 5L}) {
            sok3_exact_cursor a, b;
            cr_assert_eq(sok3_exact_cursor_init(&a, sc->system, sc->pi0, 0.125, resync), SOK3_OK);
            b = a;
            const long n = 1000;
            std::vector<std::array<double, 3>> pa(static_cast<size_t>(n)), pb(static_cast<size_t>(n));
            for (long k = 0; k < head; ++k) cr_assert_eq(sok3_exact_cursor_next(&a, pa[static_cast<size_t>(k)].data()), SOK3_OK);
            cr_assert_eq(sok3_exact_cursor_walk(&a, n - head, reinterpret_cast<double (*)[3]>(pa[static_cast<size_t>(head)].data())),
                         SOK3_OK);
            for (long k = 0; k < n; ++k) cr_assert_eq(sok3_exact_cursor_next(&b, pb[static_cast<size_t>(k)].data()), SOK3_OK);
            cr_expect(std::memcmp(pa.data(), pb.data(), sizeof(double) * 3 * static_cast<size_t>(n)) == 0,
                      "resync %d, head %ld: walk differs from next", resync, head);
            cr_expect(std::memcmp(&a, &b, sizeof a) == 0, "resync %d, head %ld: the cursors differ", resync, head);
            sok3_workspace w;
            sok3_workspace_init(&w);
            w.exact_resync = resync;
            double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
            for (long k = 0; k < n; ++k) {
                cr_assert_eq(sok3_exact_flow.step(sc->system, &w, 0.125, pi, nullptr), SOK3_OK);
                cr_assert(std::memcmp(pi, pb[static_cast<size_t>(k)].data(), sizeof pi) == 0, "stepper, point %ld", k + 1);
            }
        }
    }
    // a chain made NaN (white box, as an overflow would): the walk stops with SOK3_ENONFINITE at
    // the block holding its point
    for (int resync : {0, 64}) {
        sok3_exact_cursor a, b;
        cr_assert_eq(sok3_exact_cursor_init(&a, sc->system, sc->pi0, 0.125, resync), SOK3_OK);
        std::vector<std::array<double, 3>> pa(200), pb(200);
        cr_assert_eq(sok3_exact_cursor_walk(&a, 40, reinterpret_cast<double (*)[3]>(pa.data())), SOK3_OK);
        a.chain[1][2] = NAN; // chain 2 carries point 43
        b = a;
        cr_assert_eq(sok3_exact_cursor_walk(&a, 160, reinterpret_cast<double (*)[3]>(pa[40].data())), SOK3_ENONFINITE);
        long k = 40;
        for (; k < 200 && sok3_exact_cursor_next(&b, pb[static_cast<size_t>(k)].data()) == SOK3_OK; ++k) {
        }
        cr_assert_eq(k, 42, "next stops before point 43, not %ld", k + 1);
        // the walk takes whole blocks: it stops at the failing block's start, at the last point
        // it wrote (sok3/exact.h), where next wrote two more of the block
        cr_assert_eq(a.n, 40, "the walk stops at point %ld, not 40", a.n);
        cr_assert(std::memcmp(a.pi, pa[39].data(), sizeof a.pi) == 0, "the cursor is at the last point written");
    }
}

// Every compiled-in scene whose Pi0 has the form (0, d, g) of sok3ref's Jacobi-elliptic closed form
// (reference/elliptic.hpp, `sok3ref --elliptic`: a second, independent 40-digit reference): the
// stepped exact flow over 240 of the scene's steps matches it as it matches the Taylor series.
Test(exact, every_scene_matches_sok3refs_elliptic_closed_form)
{
    int compared = 0;
    for (size_t s = 0; s < sok3_nscenes; ++s) {
        const sok3_scene *sc = sok3_scenes[s];
        const sok3::scene file = sok3::load_scene(std::string(SOK3_SOURCE_DIR) + "/scenes/" + sc->name + ".toml");
        if (!sok3ref::has_elliptic_form(file.pi0)) continue;
        sok3_exact_orbit o;
        if (sok3_exact_orbit_init(&o, sc->system, sc->pi0) != SOK3_OK || o.kind != SOK3_ORBIT_ELLIPTIC) continue;
        const numeric dt = GiNaC::ex_to<numeric>(file.dt);
        std::vector<cln::cl_RA> times;
        for (int k = 0; k <= 240; ++k) times.push_back(cln::the<cln::cl_RA>((dt * k).to_cl_N()));
        std::vector<std::array<double, 3>> ref;
        for (const auto &p : sok3ref::elliptic_pi(file.inertia, file.gains, file.pi0[1], file.pi0[2], times, 40))
            ref.push_back({to_double(p[0]), to_double(p[1]), to_double(p[2])});
        const double err = run_against(sc->system, sc->pi0, sc->dt, ref);
        std::fprintf(stderr, "[exact] %-14s against sok3ref's elliptic closed form: worst error %.2e over 240 steps\n",
                     sc->name, err);
        cr_expect(err <= 4e-14, "%s: error %.3g", sc->name, err);
        ++compared;
    }
    cr_expect_geq(compared, 2, "scenes with the form (0, d, g): %d", compared);
}

// ---- some b_i = 0 (MATH.md 2c): no valid body has it (I strictly ordered, eps_i != 1), so a test
// model supplies it: rhs Pi_i' = b_i Pi_j Pi_k with chosen b (the exact flow reads b off rhs). ----
namespace {
double test_b[3];
void test_rhs(const double *par, const double pi[3], double dpi[3])
{
    (void)par;
    dpi[0] = test_b[0] * pi[1] * pi[2];
    dpi[1] = test_b[1] * pi[2] * pi[0];
    dpi[2] = test_b[2] * pi[0] * pi[1];
}

// The same ODE by classical RK4 in long double at h = dt/256 (independent of the closed form).
void rk4_l(const double b[3], long double y[3], double dt)
{
    const long double h = (long double)dt / 256;
    auto f = [&](const long double p[3], long double d[3]) {
        d[0] = b[0] * p[1] * p[2];
        d[1] = b[1] * p[2] * p[0];
        d[2] = b[2] * p[0] * p[1];
    };
    for (int s = 0; s < 256; ++s) {
        long double k1[3], k2[3], k3[3], k4[3], z[3];
        f(y, k1);
        for (int i = 0; i < 3; ++i) z[i] = y[i] + h / 2 * k1[i];
        f(z, k2);
        for (int i = 0; i < 3; ++i) z[i] = y[i] + h / 2 * k2[i];
        f(z, k3);
        for (int i = 0; i < 3; ++i) z[i] = y[i] + h * k3[i];
        f(z, k4);
        for (int i = 0; i < 3; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
}
}  // namespace

// b_i = 0 on each axis in turn, with b_p b_q of both signs (mu < 0: Pi_p, Pi_q rotate; mu > 0:
// they grow hyperbolically) and with two b zero (mu = 0: linear growth): the orbit is classified
// DEGENERATE (period 2 pi / sqrt(-mu) when it rotates), and 64 steps of 1/16 match RK4 in long
// double to round-off times the growth.
Test(exact, some_b_zero_is_the_degenerate_closed_form)
{
    sok3_model m;
    std::memset(&m, 0, sizeof m);
    m.name = "test_b";
    m.rhs = test_rhs;
    const sok3_system sys = {&m, nullptr, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    const double cases[][3] = {{0, 0.7, -1.3}, {0.9, 0, -0.4}, {-0.6, 1.1, 0}, {0, 0.7, 1.3}, {0.5, 0, 0.8},
                               {0, 0, 1.2}};
    const double pi0[3] = {0.8, -0.6, 0.5};
    for (const auto &b : cases) {
        std::memcpy(test_b, b, sizeof test_b);
        sok3_exact_orbit o;
        cr_assert_eq(sok3_exact_orbit_init(&o, &sys, pi0), SOK3_OK);
        cr_expect_eq(o.kind, SOK3_ORBIT_DEGENERATE, "b = (%g, %g, %g)", b[0], b[1], b[2]);
        cr_expect_eq(b[o.o], 0.0, "b = (%g, %g, %g): o = %d", b[0], b[1], b[2], o.o);
        if (o.mu < 0)
            cr_expect(std::fabs(o.period - 2 * M_PI / std::sqrt(-o.mu)) <= 1e-15 * o.period, "period %.17g", o.period);
        else
            cr_expect(std::isinf(o.period));
        sok3_workspace w;
        sok3_workspace_init(&w);
        double pi[3] = {pi0[0], pi0[1], pi0[2]}, worst = 0;
        long double y[3] = {pi0[0], pi0[1], pi0[2]};
        for (int k = 1; k <= 64; ++k) {
            cr_assert_eq(sok3_exact_flow.step(&sys, &w, 1.0 / 16, pi, nullptr), SOK3_OK);
            rk4_l(b, y, 1.0 / 16);
            const long double scale = std::fmax(std::fabs((double)y[0]), std::fmax(std::fabs((double)y[1]), std::fabs((double)y[2])));
            for (int i = 0; i < 3; ++i) worst = std::fmax(worst, (double)(std::fabs((long double)pi[i] - y[i]) / scale));
        }
        std::fprintf(stderr, "[exact] b = (%4.1f, %4.1f, %4.1f): mu = %+.3f, worst relative error %.2e over 64 steps\n",
                     b[0], b[1], b[2], o.mu, worst);
        cr_expect(worst <= 1e-14, "b = (%g, %g, %g): %.3g", b[0], b[1], b[2], worst);
    }
}

// Lanes whose stride takes the denominator's product and lanes whose stride divides
// (exact_add_impl.h: m S^2 <= 1/4 or not): counted from the cursors' public fields.
static void count_series(const sok3_exact_batch &b, int lanes, int &series, int &divides)
{
    series = divides = 0;
    for (int l = 0; l < lanes; ++l) {
        const sok3_exact_cursor &c = b.lane[l];
        if (b.status[l] != SOK3_OK || c.orbit.kind != SOK3_ORBIT_ELLIPTIC) continue;
        (c.orbit.m * (c.stride[0] * c.stride[0]) <= 0.25 ? series : divides) += 1;
    }
}

// The batch (sok3_exact_batch): eight trajectories stepped together give each lane's own cursor's
// points bit for bit, from an unaligned start, across re-synchronisations, with a degenerate lane
// (b_3 = 0: not on the vectors), a lane that blows up (refused at set-up: its status, rows of NaN)
// and an unused lane; none of them changes the others. At dt = 1/8 every stride takes the
// denominator's product; at dt = 2 one lane divides, and the batch selects lane by lane.
static void batch_lanes_equal_their_cursors(double dt, int want_divides)
{
    uint64_t g = 0x243f6a8885a308d3u;
    std::vector<sok3_system> sys(SOK3_BATCH_LANES);
    std::vector<std::array<double, SOK3_PARAMETRIC_NPAR>> par(SOK3_BATCH_LANES);
    const sok3_system *ptr[SOK3_BATCH_LANES];
    double pi0[SOK3_BATCH_LANES][3];
    int elliptic = 0;
    sok3_model degenerate;
    std::memset(&degenerate, 0, sizeof degenerate);
    degenerate.name = "test_b";
    degenerate.rhs = test_rhs;
    const double b_degenerate[3] = {0.5, -0.8, 0};
    std::memcpy(test_b, b_degenerate, sizeof test_b);
    const sok3_system deg = {&degenerate, nullptr, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        // lanes 0..5: random bodies (elliptic or blow-up, as drawn); 6: degenerate; 7: unused
        for (;;) {
            const double i3 = 0.5 + sok3_rng_uniform(&g, 0, 1), i2 = i3 + 0.2 + sok3_rng_uniform(&g, 0, 1);
            const double I[3] = {i2 + sok3_rng_uniform(&g, 0.1, i3), i2, i3};
            const double eps[3] = {sok3_rng_uniform(&g, -2, 2), sok3_rng_uniform(&g, -2, 2), sok3_rng_uniform(&g, -2, 2)};
            if (sok3_system_bind(&sys[l], &sok3_parametric, I, eps, par[l].data(), SOK3_PARAMETRIC_NPAR) == SOK3_OK) break;
        }
        for (double &x : pi0[l]) x = sok3_rng_uniform(&g, -1.5, 1.5);
        ptr[l] = l == 6 ? &deg : &sys[l];
    }
    sok3_exact_batch b;
    cr_assert_eq(sok3_exact_batch_init(&b, ptr, pi0, 7, dt, 64), SOK3_OK);
    int blowups = 0, series, divides;
    count_series(b, 7, series, divides);
    cr_assert(series >= 1 && (want_divides ? divides >= 1 : divides == 0), "dt %g: %d lanes of the product, %d dividing",
              dt, series, divides);
    for (int l = 0; l < 7; ++l) {
        elliptic += b.status[l] == SOK3_OK && b.lane[l].orbit.kind == SOK3_ORBIT_ELLIPTIC;
        blowups += b.status[l] == SOK3_EBLOWUP;
    }
    cr_assert_eq(b.status[7], SOK3_EINVAL, "the unused lane");
    cr_assert_eq(b.lane[6].orbit.kind, SOK3_ORBIT_DEGENERATE);
    const long n = 1000, head = 3;
    std::vector<double> rows(static_cast<size_t>(n) * SOK3_BATCH_LANES * 3);
    auto row = reinterpret_cast<double (*)[3][SOK3_BATCH_LANES]>(rows.data());
    cr_assert_eq(sok3_exact_batch_walk(&b, head, row), SOK3_OK);
    cr_assert_eq(sok3_exact_batch_walk(&b, n - head, row + head), SOK3_OK);
    for (int l = 0; l < 8; ++l) {
        if (l == 7 || b.status[l] == SOK3_EBLOWUP) {
            for (long k = 0; k < n; ++k) cr_assert(std::isnan(row[k][0][l]), "lane %d (refused): row %ld", l, k);
            continue;
        }
        cr_assert_eq(b.status[l], SOK3_OK, "lane %d: %s", l, sok3_strerror(b.status[l]));
        sok3_exact_cursor c;
        cr_assert_eq(sok3_exact_cursor_init(&c, ptr[l], pi0[l], dt, 64), SOK3_OK);
        for (long k = 0; k < n; ++k) {
            double p[3];
            cr_assert_eq(sok3_exact_cursor_next(&c, p), SOK3_OK);
            const double got[3] = {row[k][0][l], row[k][1][l], row[k][2][l]};
            cr_assert(std::memcmp(p, got, sizeof p) == 0, "lane %d, point %ld: (%.17g %.17g %.17g) against (%.17g %.17g %.17g)",
                      l, k + 1, got[0], got[1], got[2], p[0], p[1], p[2]);
        }
    }
    std::fprintf(stderr,
                 "[exact] batch, dt %g: %d elliptic lanes (%d dividing), %d refused (blow-up), 1 degenerate: every lane "
                 "equals its cursor\n",
                 dt, elliptic, divides, blowups);
    cr_expect(elliptic >= 3 && blowups >= 1, "the draws covered %d elliptic lanes and %d blow-ups", elliptic, blowups);
    // lanes with different axes: the batch's select of Pi's components, not only its uniform path
    int axes = 0;
    for (int l = 0; l < 7; ++l)
        if (b.status[l] == SOK3_OK && b.lane[l].orbit.kind == SOK3_ORBIT_ELLIPTIC)
            axes |= 1 << (3 * b.lane[l].orbit.o + b.lane[l].orbit.q);
    cr_expect(__builtin_popcount(static_cast<unsigned>(axes)) >= 2, "the elliptic lanes share one set of axes");
}

Test(exact, batch_lanes_equal_their_own_cursors_bit_for_bit)
{
    batch_lanes_equal_their_cursors(0.125, 0);
    batch_lanes_equal_their_cursors(2.0, 1);
}

// A lane exactly on its separatrix (D = 0: the closed form of sok3_jacobi_at at mc = 0, its
// cursor's, not the lanes' evaluation) among elliptic ones: the batch's re-synchronising blocks
// then go to the cursors (batch_resync_, where otherwise the vectors take them), and every lane
// still equals its own cursor bit for bit, across several re-synchronisations.
Test(exact, a_separatrix_lane_resynchronises_by_its_cursor)
{
    const sok3_scene *sc = sok3_scene_find("paper_s4");
    sok3_exact_orbit o;
    cr_assert_eq(sok3_exact_orbit_init(&o, sc->system, sc->pi0), SOK3_OK);
    // Pi0 with w_j = w_k exactly (w_i = Pi_i^2 / |b_i|, sok3_exact_orbit_init's), j, k the axes
    // other than o: Pi_k within a few ulps of the real solution, for Pi_j = 0.7, 0.701, ... until
    // the rounded w agree (w_k moves by about two ulps an ulp of Pi_k: about every other Pi_j)
    const int j = (o.o + 1) % 3, k = (o.o + 2) % 3;
    double sep[3] = {0, 0, 0};
    sep[o.o] = 0.3;
    int found = 0;
    for (int a = 0; a < 100 && !found; ++a) {
        sep[j] = 0.7 + 1e-3 * a;
        const double wj = sep[j] * sep[j] / std::fabs(o.b[j]);
        double x = sep[j] * std::sqrt(std::fabs(o.b[k]) / std::fabs(o.b[j]));
        for (int t = 0; t < 8; ++t) x = std::nextafter(x, 0.0);
        for (int t = 0; t < 16 && !found; ++t, x = std::nextafter(x, 2 * x)) {
            found = x * x / std::fabs(o.b[k]) == wj;
            sep[k] = x;
        }
    }
    sok3_exact_orbit so;
    cr_assert_eq(sok3_exact_orbit_init(&so, sc->system, sep), SOK3_OK);
    cr_assert_eq(so.kind, SOK3_ORBIT_SEPARATRIX, "Pi0 (%.17g %.17g %.17g) is not on the separatrix", sep[0], sep[1],
                 sep[2]);
    const sok3_system *ptr[SOK3_BATCH_LANES];
    double pi0[SOK3_BATCH_LANES][3];
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        ptr[l] = sc->system;
        for (int i = 0; i < 3; ++i) pi0[l][i] = l == 3 ? sep[i] : sc->pi0[i] * (1 + 1e-3 * l);
    }
    const long n = 1100;
    const int resync = 16; // a re-synchronising block every 64 points
    sok3_exact_batch b;
    cr_assert_eq(sok3_exact_batch_init(&b, ptr, pi0, SOK3_BATCH_LANES, 0.125, resync), SOK3_OK);
    std::vector<double> rows(static_cast<size_t>(n) * SOK3_BATCH_LANES * 3);
    auto row = reinterpret_cast<double (*)[3][SOK3_BATCH_LANES]>(rows.data());
    cr_assert_eq(sok3_exact_batch_walk(&b, 5, row), SOK3_OK);
    cr_assert_eq(sok3_exact_batch_walk(&b, n - 5, row + 5), SOK3_OK);
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        cr_assert_eq(b.status[l], SOK3_OK, "lane %d: %s", l, sok3_strerror(b.status[l]));
        cr_assert_eq(b.lane[l].orbit.kind, l == 3 ? SOK3_ORBIT_SEPARATRIX : SOK3_ORBIT_ELLIPTIC, "lane %d", l);
        sok3_exact_cursor c;
        cr_assert_eq(sok3_exact_cursor_init(&c, ptr[l], pi0[l], 0.125, resync), SOK3_OK);
        for (long t = 0; t < n; ++t) {
            double p[3];
            cr_assert_eq(sok3_exact_cursor_next(&c, p), SOK3_OK);
            const double got[3] = {row[t][0][l], row[t][1][l], row[t][2][l]};
            cr_assert(std::memcmp(p, got, sizeof p) == 0, "lane %d, point %ld", l, t + 1);
        }
    }
}

// A lane that fails on the vectors (white box: one of its chains is made NaN, as an overflow
// would make it; elliptic orbits are bounded, so no drawn orbit does) keeps the points its own
// cursor gives before the failing one, stops there with SOK3_ENONFINITE, and changes nothing in
// the other lanes.
static void a_failing_lane_keeps_its_good_points(const sok3_system *sys, const double base[3], double dt)
{
    const sok3_system *ptr[SOK3_BATCH_LANES];
    double pi0[SOK3_BATCH_LANES][3];
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        ptr[l] = sys;
        for (int i = 0; i < 3; ++i) pi0[l][i] = base[i] * (1 + 1e-3 * l);
    }
    const long n = 300, head = 40; // a block of the vectors from point 41: chain 2 carries point 43
    const int bad = 5;
    sok3_exact_batch b;
    cr_assert_eq(sok3_exact_batch_init(&b, ptr, pi0, SOK3_BATCH_LANES, dt, 64), SOK3_OK);
    int series, divides;
    count_series(b, SOK3_BATCH_LANES, series, divides);
    cr_assert(dt < 1 ? divides == 0 : series == 0, "dt %g: %d lanes of the product, %d dividing", dt, series, divides);
    if (dt < 1) cr_assert(series == SOK3_BATCH_LANES);
    std::vector<double> rows(static_cast<size_t>(n) * SOK3_BATCH_LANES * 3);
    auto row = reinterpret_cast<double (*)[3][SOK3_BATCH_LANES]>(rows.data());
    cr_assert_eq(sok3_exact_batch_walk(&b, head, row), SOK3_OK);
    sok3_exact_cursor own[SOK3_BATCH_LANES];
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) own[l] = b.lane[l]; // the lanes' cursors after point 40
    b.lane[bad].chain[1][2] = NAN;
    own[bad].chain[1][2] = NAN;
    cr_assert_eq(sok3_exact_batch_walk(&b, n - head, row + head), SOK3_OK);
    cr_assert_eq(b.status[bad], SOK3_ENONFINITE);
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        long k = head, stop = n;
        for (; k < n; ++k) {
            double p[3];
            if (sok3_exact_cursor_next(&own[l], p) != SOK3_OK) {
                stop = k;
                break;
            }
            const double got[3] = {row[k][0][l], row[k][1][l], row[k][2][l]};
            cr_assert(std::memcmp(p, got, sizeof p) == 0, "lane %d, point %ld", l, k + 1);
        }
        if (l != bad) {
            cr_assert_eq(stop, n, "lane %d stopped at point %ld", l, stop + 1);
            cr_assert_eq(b.status[l], SOK3_OK);
            continue;
        }
        cr_assert_eq(stop, head + 2, "the lane fails at point 43 (its chain 2), not at %ld", stop + 1);
        for (k = stop; k < n; ++k) cr_assert(std::isnan(row[k][0][l]), "row %ld after the failure", k + 1);
    }
}

// paper_s4 at dt = 1/8: the vector path (uniform axes, the product); a body near its separatrix
// (m ~ 1) at dt = 1: the lanes' loop, every lane dividing
Test(exact, a_lane_that_fails_on_the_vectors_keeps_its_good_points)
{
    const sok3_scene *sc = sok3_scene_find("paper_s4");
    a_failing_lane_keeps_its_good_points(sc->system, sc->pi0, 0.125);
    sok3_system near;
    double par[SOK3_PARAMETRIC_NPAR];
    const double I[3] = {2, 1.5, 1}, eps[3] = {0, 0, -0.2}, pi0[3] = {0.01, 1, 0.01};
    cr_assert_eq(sok3_system_bind(&near, &sok3_parametric, I, eps, par, SOK3_PARAMETRIC_NPAR), SOK3_OK);
    a_failing_lane_keeps_its_good_points(&near, pi0, 1.0);
}
