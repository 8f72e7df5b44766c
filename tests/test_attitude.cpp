// The attitude methods (runtime/attitude.c, sok3/attitude.h; MATH.md 1c, the paper's section 5)
// against the independent 40-digit Taylor reference (reference/taylor.hpp) on the paper's scene
// paper_s4: norms, shadow switching, orders of convergence, the paper's Fig. 6 point B, the
// closed forms of the individual steps, and every error condition with the state unchanged.
//
// The error is the paper's (69) with attitudes compared, not signs: the maximum over the steps of
// d(q_n, q_ref(t_n)) = min(|q_n - q_ref|, |q_n + q_ref|).
#include <criterion/criterion.h>

#include <cln/real.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "elliptic.hpp"
#include "from_cln.hpp"
#include "rng.h"
#include "scene.hpp"
#include "taylor.hpp"

extern "C" {
#include "sok3/attitude.h"
#include "sok3/sok3.h"
#include "scenes.h"
#include "sok3/stepper.h"
#include "sok3/trajectory.h"
#include "sok3_parametric.h"
}

namespace {

// The scene paper_s4 and its system (the specialised model paper_s4 bound to its body).
const sok3_scene *paper_s4()
{
    const sok3_scene *sc = sok3_scene_find("paper_s4");
    cr_assert_not_null(sc, "paper_s4 not compiled in");
    return sc;
}

const sok3_system *paper() { return paper_s4()->system; }

// The columns of sok3/methods.def, one row per attitude method in the table's order, with the
// method's descriptor: what the tests below know of a method besides its behaviour.
struct method_row {
    const char *name;
    const sok3_attitude_method *am;
    unsigned method, bit;
    int order, mrp;
    unsigned kernels;
    int symmetric;
};

const method_row method_rows[] = {
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) \
    {#name, &sok3_attitude_##name, SOK3_METHOD_##NAME, bit, order, mrp, kernels, symmetric},
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
};

const method_row &row_of(const sok3_attitude_method *am)
{
    for (const method_row &r : method_rows)
        if (r.am == am) return r;
    cr_assert_fail("%s: not in sok3/methods.def", am->name);
    return method_rows[0];
}

// Whether sys's model has every kernel method am calls.
bool runs_on(const sok3_attitude_method *am, const sok3_system *sys)
{
    const unsigned need = row_of(am).kernels;
    return (sok3_model_kernels(sys->model) & need) == need;
}

sok3::scene paper_scene() { return sok3::load_scene(std::string(SOK3_SOURCE_DIR) + "/scenes/paper_s4.toml"); }

// The reference on the grid t = k / 256, k = 0 .. 7680 ([0, 30]): it contains every step of every
// dt = 2^-e, e <= 8, used below.
constexpr int k_fine = 256;
constexpr int k_steps = 30 * k_fine;

struct reference_grid {
    std::vector<std::array<double, 3>> pi;
    std::vector<std::array<double, 4>> q;
};

// Read from the file sok3ref wrote for this ctest run (tests/CMakeLists.txt, the fixture
// reference_for_test_attitude: t,pi1..pi3,q1..q4 at 25 digits, each read as the nearest double);
// computed here with the same reference integrator when the file is not there (a run by hand).
bool read_reference(reference_grid &g)
{
    std::FILE *f = std::fopen(SOK3_ATTITUDE_REFERENCE, "r");
    if (!f) return false;
    char line[1024];
    bool ok = std::fgets(line, sizeof line, f) && std::strncmp(line, "t,pi1,pi2,pi3,q1,q2,q3,q4", 25) == 0;
    for (int k = 0; ok && k <= k_steps; ++k) {
        double t, v[7];
        ok = std::fgets(line, sizeof line, f) &&
             std::sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6) == 8 &&
             t == static_cast<double>(k) / k_fine;
        if (ok) {
            g.pi.push_back({v[0], v[1], v[2]});
            g.q.push_back({v[3], v[4], v[5], v[6]});
        }
    }
    ok = ok && !std::fgets(line, sizeof line, f);
    std::fclose(f);
    cr_assert(ok, "%s: not the reference on t = k/256, 0 <= t <= 30 (rerun ctest)", SOK3_ATTITUDE_REFERENCE);
    return true;
}

const reference_grid &reference()
{
    static reference_grid g;
    if (!g.pi.empty()) return g;
    if (read_reference(g)) return g;
    const sok3::scene sc = paper_scene();
    std::vector<cln::cl_RA> times;
    for (int k = 0; k <= k_steps; ++k) times.push_back(cln::cl_RA(k) / k_fine);
    const std::vector<sok3ref::state> st = sok3ref::integrate(sc.inertia, sc.gains, sc.pi0, sc.attitude0, times, 40);
    for (const sok3ref::state &s : st) {
        g.pi.push_back({cln::double_approx(s.pi[0]), cln::double_approx(s.pi[1]), cln::double_approx(s.pi[2])});
        g.q.push_back({cln::double_approx(s.q[0]), cln::double_approx(s.q[1]), cln::double_approx(s.q[2]),
                       cln::double_approx(s.q[3])});
    }
    return g;
}

double norm4(const double q[4]) { return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }

double max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i)
        if (!(std::fabs(a[i] - b[i]) <= m)) m = std::fabs(a[i] - b[i]);
    return m;
}

enum class momentum { lewis_simo, exact };

// Error (69) of method `am` at step dt on [0, 30] from the scene's attitude (the identity). The
// momenta Pi_n, Pi_{n+1} driving the attitude come either from Lewis-Simo at the same dt (the
// paper's setting: the total error includes the dynamics' second-order error) or from the
// reference (exact to double: the error is the attitude method's alone).
double error69(const sok3_attitude_method *am, int e, momentum src)
{
    const sok3_scene *sc = paper_s4();
    const sok3_system *sys = sc->system;
    const reference_grid &ref = reference();
    const double dt = std::ldexp(1.0, -e);
    const long every = k_fine >> e, n = 30L << e;
    sok3_workspace ws;
    sok3_workspace_init(&ws);
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st;
    cr_assert_eq(sok3_attitude_init(&st, sc->attitude0), SOK3_OK);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, err = 0;
    for (long s = 1; s <= n; ++s) {
        double next[3];
        if (src == momentum::lewis_simo) {
            std::memcpy(next, pi, sizeof next);
            cr_assert_eq(sok3_lewis_simo.step(sys, &ws, dt, next, nullptr), SOK3_OK);
        } else {
            std::memcpy(next, ref.pi[static_cast<size_t>(s * every)].data(), sizeof next);
        }
        const int rc = sok3_attitude_step(am, sys, &w, dt, pi, next, &st);
        cr_assert_eq(rc, SOK3_OK, "%s: step %ld at dt 2^-%d: %s", am->name, s, e, sok3_strerror(rc));
        std::memcpy(pi, next, sizeof pi);
        err = std::fmax(err, sok3_quat_distance(st.q, ref.q[static_cast<size_t>(s * every)].data()));
    }
    return err;
}

// Observed orders log2(e(dt) / e(dt/2)) for dt = 2^-lo .. 2^-hi, each within tol of `order`.
void expect_order(const sok3_attitude_method *am, momentum src, int lo, int hi, double order, double tol)
{
    const char *name = am->name;
    std::vector<double> errs;
    for (int e = lo; e <= hi; ++e) errs.push_back(error69(am, e, src));
    for (size_t i = 0; i + 1 < errs.size(); ++i) {
        const double p = std::log2(errs[i] / errs[i + 1]);
        std::fprintf(stderr, "  %-13s %-10s dt 2^-%zu: error (69) %.4e, observed order %.4f\n", name,
                     src == momentum::exact ? "exact Pi" : "LS Pi", lo + i, errs[i], p);
        cr_expect(std::fabs(p - order) <= tol, "%s (%s Pi): observed order %.4f between dt = 2^-%zu and 2^-%zu", name,
                  src == momentum::exact ? "exact" : "Lewis-Simo", p, lo + i, lo + i + 1);
    }
    std::fprintf(stderr, "  %-13s %-10s dt 2^-%d: error (69) %.4e\n", name, src == momentum::exact ? "exact Pi" : "LS Pi",
                 hi, errs.back());
}

void hat(const double x[3], double h[9])
{
    const double v[9] = {0, -x[2], x[1], x[2], 0, -x[0], -x[1], x[0], 0};
    std::memcpy(h, v, sizeof v);
}

void matmul(const double a[9], const double b[9], double c[9])
{
    double t[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) t[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    std::memcpy(c, t, sizeof t);
}

// Uniform in [-1, 1) from the tests' stream (tests/rng.h).
double next(uint64_t &g) { return sok3_rng_uniform(&g, -1, 1); }

}  // namespace

TestSuite(attitude_norms, .timeout = 120);
TestSuite(attitude_order, .timeout = 600);
TestSuite(attitude_shadow, .timeout = 300);
TestSuite(attitude_fig6, .timeout = 300);
TestSuite(attitude_steps, .timeout = 60);
TestSuite(attitude_errors, .timeout = 60);
TestSuite(attitude_periodic, .timeout = 300);

// ---- norms ----

// 10^4 steps at dt = 1/8 driven by Lewis-Simo: the quaternion methods keep |q| = 1 to round-off
// (they multiply by unit quaternions, or project onto S^3), the MRP methods keep |s| <= 1 at
// every step (and their q, computed from s, is unit to round-off too).
Test(attitude_norms, quaternion_methods_hold_the_unit_norm_and_mrp_stays_in_the_unit_ball_over_ten_thousand_steps)
{
    const sok3_scene *sc = paper_s4();
    const sok3_system *sys = sc->system;
    const double dt = 0.125;
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        sok3_workspace ws;
        sok3_workspace_init(&ws);
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        cr_assert_eq(sok3_attitude_init(&st, sc->attitude0), SOK3_OK);
        double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, dn = 0, smax = 0;
        for (int s = 0; s < 10000; ++s) {
            double next[3] = {pi[0], pi[1], pi[2]};
            cr_assert_eq(sok3_lewis_simo.step(sys, &ws, dt, next, nullptr), SOK3_OK);
            cr_assert_eq(sok3_attitude_step(am, sys, &w, dt, pi, next, &st), SOK3_OK, "%s step %d", am->name, s);
            std::memcpy(pi, next, sizeof pi);
            dn = std::fmax(dn, std::fabs(norm4(st.q) - 1));
            smax = std::fmax(smax, std::sqrt(st.s[0] * st.s[0] + st.s[1] * st.s[1] + st.s[2] * st.s[2]));
        }
        std::fprintf(stderr, "  %-13s max ||q| - 1| = %.2e, max |s| = %.15f, switches %lu, Newton iterations/step %.2f\n",
                     am->name, dn, smax, w.switches, static_cast<double>(w.iterations) / 1e4);
        cr_expect(dn < 1e-13, "%s: max ||q| - 1| = %.3g over 10^4 steps", am->name, dn);
        cr_expect(smax <= 1, "%s: max |s| = %.17g", am->name, smax);
        if (am->mrp) cr_expect(w.switches > 0, "%s: no shadow switch in 10^4 steps", am->name);
    }
}

// ---- orders ----
//
// With Pi from Lewis-Simo the total error is the attitude method's plus the propagated error of
// the dynamics, which is itself second order; so the attitude method's own order is measured
// with the exact momentum (the reference's Pi_n and Pi_{n+1}, rounded to double) and the
// end-to-end order with Lewis-Simo at the same dt.

// Every method's order is its column of sok3/methods.def: 2 for the corrected methods, 1 for the
// paper's literal Buss and Hairer, 4 for RK4 (MATH.md 1c).
//
// The paper's own Table 1 shows first order for Buss and Hairer: its Buss leaves the torque out
// of Omega_dot (line 4), its Hairer evaluates f at t_n at both ends of the trapezoid (67). A
// first-order error C1 dt comes with a C2 dt^2 of its own and, driven by Lewis-Simo, of the
// dynamics, C2 large: its observed order is checked within 0.2, and end to end it comes down to 1
// from above (1.29 and 1.41 between 2^-4 and 2^-5), so that check starts at 2^-6.
//
// RK4 with Omega at the midpoint from the Hermite interpolant of the exact Pi is fourth order in
// the attitude; driven by Lewis-Simo its error is that of the dynamics, second order: end to end a
// method shows the lower of its order and the stepper's.

static double order_tolerance(const sok3_attitude_method *am) { return am->order == 1 ? 0.2 : 0.1; }

// The step sizes 2^-lo .. 2^-hi of the exact-momentum order check: 2^-4 .. 2^-8, where every
// error is far above the round-off floor (about 2e-14 after 7680 steps); a sixth-order method
// reaches that floor at 2^-7 (error 3e-14), so it is measured on 2^-1 .. 2^-5 (errors 1e-3 ..
// 6e-11).
static int order_hi(const sok3_attitude_method *am) { return am->order >= 6 ? 5 : 8; }

Test(attitude_order, every_method_has_its_tables_order_with_the_exact_momentum)
{
    for (const method_row &r : method_rows) {
        cr_assert_eq(r.am->order, r.order, "%s", r.name);
        expect_order(r.am, momentum::exact, order_hi(r.am) - 4, order_hi(r.am), r.order, order_tolerance(r.am));
    }
}

Test(attitude_order, driven_by_lewis_simo_every_method_has_the_lower_of_its_order_and_the_steppers)
{
    for (const method_row &r : method_rows)
        expect_order(r.am, momentum::lewis_simo, r.order == 1 ? 6 : 4, 8, std::min(r.order, sok3_lewis_simo.order),
                     order_tolerance(r.am));
}

// ---- shadow switching ----

// A switch s -> -s/|s|^2 changes s by O(1) but not the attitude: R(q) (55) is continuous across
// it (it moves by one step's rotation, as on any other step), q itself is continuous, and the
// switched s is the shadow of the unswitched one (same R to round-off). Driven by the exact
// momentum, so that the error printed is the method's.
Test(attitude_shadow, switching_keeps_the_rotation_matrix_continuous)
{
    const sok3_scene *sc = paper_s4();
    const sok3_system *sys = sc->system;
    const reference_grid &ref = reference();
    const int e = 6;
    const double dt = std::ldexp(1.0, -e);
    int nmrp = 0;
    for (const method_row &r : method_rows) {
        if (!r.mrp) continue;
        ++nmrp;
        const sok3_attitude_method *am = r.am;
        const char *name = r.name;
        cr_assert_eq(am->mrp, 1, "%s", name);
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        cr_assert_eq(sok3_attitude_init(&st, sc->attitude0), SOK3_OK);
        double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, worst_ratio = 0, err = 0;
        unsigned long seen = 0;
        for (long s = 1; s <= (30L << e); ++s) {
            double next[3], r0[9], r1[9], q0s[4], q1s[4];
            std::memcpy(next, ref.pi[static_cast<size_t>(s << (8 - e))].data(), sizeof next);
            const sok3_attitude_state before = st;
            cr_assert_eq(sok3_attitude_step(am, sys, &w, dt, pi, next, &st), SOK3_OK);
            err = std::fmax(err, sok3_quat_distance(st.q, ref.q[static_cast<size_t>(s << (8 - e))].data()));
            sok3_quat_from_mrp(before.s, q0s);
            sok3_quat_from_mrp(st.s, q1s);
            sok3_quat_to_matrix(q0s, r0);
            sok3_quat_to_matrix(q1s, r1);
            // One step turns the body by an angle of about dt |Omega|, and R(q_{n+1}) - R(q_n) =
            // R(q_n) (R(r) - 1) has entries at most |R(r) - 1|_2 = 2 sin(angle/2) <= angle:
            // the bound is three times dt |Omega_n|.
            double om[3];
            sys->model->omega(sys->par, pi, om);
            const double bound = 3 * dt * std::sqrt(om[0] * om[0] + om[1] * om[1] + om[2] * om[2]);
            const double dr = max_abs_diff(r0, r1, 9);
            if (w.switches > seen) {
                seen = w.switches;
                const double ds = max_abs_diff(before.s, st.s, 3), dq = max_abs_diff(before.q, st.q, 4);
                double unswitched[3], ru[9], qu[4];
                sok3_mrp_shadow(st.s, unswitched);
                sok3_quat_from_mrp(unswitched, qu);
                sok3_quat_to_matrix(qu, ru);
                const double n2 = unswitched[0] * unswitched[0] + unswitched[1] * unswitched[1] +
                                  unswitched[2] * unswitched[2];
                if (seen <= 3)
                    std::fprintf(stderr,
                                 "  %-8s switch %lu at t = %.5f: |ds| = %.3f, |dR| = %.2e (bound %.2e), |dq| = %.2e, "
                                 "|s_unswitched| = %.6f\n",
                                 name, seen, static_cast<double>(s) * dt, ds, dr, bound, dq, std::sqrt(n2));
                cr_expect(ds > 0.5, "%s: s did not jump at switch %lu (|ds| = %.3g)", name, seen, ds);
                cr_expect(n2 > 1, "%s: the unswitched s has |s| = %.17g <= 1", name, std::sqrt(n2));
                cr_expect(max_abs_diff(ru, r1, 9) < 1e-14, "%s: R(shadow s) != R(s) at switch %lu", name, seen);
                cr_expect(dq < 0.5 * bound, "%s: q jumped by %.3g at switch %lu", name, dq, seen);
            }
            worst_ratio = std::fmax(worst_ratio, dr / bound);
            std::memcpy(pi, next, sizeof pi);
        }
        std::fprintf(stderr, "  %-8s %lu switches on [0, 30] at dt = 2^-%d, max |dR| / bound = %.3f, error (69) %.2e\n",
                     name, w.switches, e, worst_ratio, err);
        cr_expect(w.switches >= 2, "%s: only %lu switches", name, w.switches);
        cr_expect(worst_ratio <= 1, "%s: R(q) jumped (max |dR| / bound = %.3g)", name, worst_ratio);
        cr_expect(err < (am->order == 4 ? 1e-6 : 4e-3), "%s: error %.3g", name, err); /* about 3x below */
    }
    cr_expect_gt(nmrp, 0, "no MRP method in sok3/methods.def");
}

// The algebra behind it, on seeded random s with |s| > 1: the shadow is an involution onto |s| < 1,
// has the same R, and is the MRP of -q.
Test(attitude_shadow, the_shadow_set_is_the_same_attitude)
{
    uint64_t g = 0x9e3779b97f4a7c15ULL;
    for (int k = 0; k < 1000; ++k) {
        double s[3] = {3 * next(g), 3 * next(g), 3 * next(g)}, t[3], u[3], q[4], p[4], rq[9], rp[9], back[3];
        const double n2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
        if (n2 <= 1) continue;
        sok3_mrp_shadow(s, t);
        sok3_mrp_shadow(t, u);
        sok3_quat_from_mrp(s, q);
        sok3_quat_from_mrp(t, p);
        sok3_quat_to_matrix(q, rq);
        sok3_quat_to_matrix(p, rp);
        cr_expect(t[0] * t[0] + t[1] * t[1] + t[2] * t[2] < 1);
        cr_expect(max_abs_diff(s, u, 3) < 1e-14 * n2);
        cr_expect(max_abs_diff(rq, rp, 9) < 1e-14);
        for (int i = 0; i < 4; ++i) cr_expect(std::fabs(p[i] + q[i]) < 1e-15, "quat_from_mrp(shadow) != -quat_from_mrp");
        // s = q/(1 - q4) (56) and the shadow choice
        cr_expect(q[3] > 0 && p[3] < 0);
        for (int i = 0; i < 3; ++i) cr_expect(std::fabs(s[i] - q[i] / (1 - q[3])) < 1e-13 * n2);
        cr_expect_eq(sok3_mrp_from_quat(q, back), -1);
        cr_expect(max_abs_diff(back, t, 3) < 1e-15);
        cr_expect_eq(sok3_mrp_from_quat(p, back), 1);
        cr_expect(max_abs_diff(back, t, 3) < 1e-15);
    }
}

// ---- Fig. 6 ----

// Over one period of Pi (from the Jacobi-elliptic closed form, T = 2.47977502730782539...) from
// the identity, the attitude mapped to the shadow set |s| <= 1 is the paper's point B,
// s = (0, -0.085, -0.337), phi = 4 arccot |s| = 4.944 (to the printed digits): the reference, and
// every corrected method driven by Lewis-Simo with dt = T / 2048.
Test(attitude_fig6, one_period_from_the_identity_reaches_the_papers_point_b)
{
    const sok3::scene sc = paper_scene();
    const cln::cl_F period = sok3ref::elliptic_period(sc.inertia, sc.gains, sc.pi0[1], sc.pi0[2], 40);
    const double T = cln::double_approx(period);
    std::fprintf(stderr, "  period T = %.17f\n", T);
    cr_expect(std::fabs(T - 2.47977502730782539) < 1e-15, "T = %.17g", T);
    const sok3ref::state x = sok3ref::integrate(sc.inertia, sc.gains, sc.pi0, sc.attitude0, {cln::rational(period)}, 40)[0];
    const double qr[4] = {cln::double_approx(x.q[0]), cln::double_approx(x.q[1]), cln::double_approx(x.q[2]),
                          cln::double_approx(x.q[3])};
    auto check = [](const char *who, const double q[4]) {
        double s[3];
        sok3_mrp_from_quat(q, s);
        const double phi = sok3_mrp_angle(s);
        std::fprintf(stderr, "  %-13s s = (%.5f, %.5f, %.5f), phi = %.5f\n", who, s[0], s[1], s[2], phi);
        cr_expect(std::fabs(s[0]) < 5e-4 && std::fabs(s[1] + 0.085) < 5e-4 && std::fabs(s[2] + 0.337) < 5e-4,
                  "%s: s = (%.5f, %.5f, %.5f)", who, s[0], s[1], s[2]);
        cr_expect(std::fabs(phi - 4.944) < 5e-4, "%s: phi = %.5f", who, phi);
    };
    check("reference", qr);
    const sok3_scene *ps = paper_s4();
    const sok3_system *sys = ps->system;
    const int n = 2048;
    const double dt = T / n;
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        if (am->order == 1) continue;
        sok3_workspace ws;
        sok3_workspace_init(&ws);
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        cr_assert_eq(sok3_attitude_init(&st, ps->attitude0), SOK3_OK);
        double pi[3] = {ps->pi0[0], ps->pi0[1], ps->pi0[2]};
        for (int s = 0; s < n; ++s) {
            double next[3] = {pi[0], pi[1], pi[2]};
            cr_assert_eq(sok3_lewis_simo.step(sys, &ws, dt, next, nullptr), SOK3_OK);
            cr_assert_eq(sok3_attitude_step(am, sys, &w, dt, pi, next, &st), SOK3_OK);
            std::memcpy(pi, next, sizeof pi);
        }
        // Pi has come back (to the Lewis-Simo error at this dt).
        cr_expect(max_abs_diff(pi, ps->pi0, 3) < 1e-4, "%s: Pi(T) - Pi0 = %.3g", am->name, max_abs_diff(pi, ps->pi0, 3));
        cr_expect(sok3_quat_distance(st.q, qr) < 1e-4, "%s: d(q(T), q_ref(T)) = %.3g", am->name,
                  sok3_quat_distance(st.q, qr));
        check(am->name, st.q);
        // The state's own s is that same point.
        double s[3];
        sok3_mrp_from_quat(st.q, s);
        cr_expect(max_abs_diff(s, st.s, 3) < 1e-12, "%s: state s is not the shadow-set MRP of q", am->name);
    }
}

// ---- single steps against closed forms ----

// akw_cayley's quaternion is that of the AKW Cayley matrix (1 + W)(1 - W)^-1, W = dt/2 hat(Omega_{n+1/2}):
// R(q_{n+1}) = R(q_n) (1 + W)(1 - W)^-1; akw_exp's that of exp(dt hat(Omega_{n+1/2})) (Rodrigues),
// on both sides of the Taylor branch of quat_from_rotvec.
Test(attitude_steps, akw_steps_are_the_cayley_and_exponential_rotations)
{
    const sok3_system *m = paper();
    uint64_t g = 12345;
    for (int k = 0; k < 400; ++k) {
        const double scale = k < 200 ? 0.3 : 3; /* Taylor branch and trigonometric branch */
        double pi0[3], pi1[3], q[4];
        for (int i = 0; i < 3; ++i) {
            pi0[i] = 2 * next(g);
            pi1[i] = pi0[i] + 0.1 * next(g);
        }
        for (double &v : q) v = next(g);
        const double nq = norm4(q);
        for (double &v : q) v /= nq;
        const double dt = scale * (0.5 + 0.5 * next(g));
        double om0[3], om1[3], om[3];
        m->model->omega(m->par, pi0, om0);
        m->model->omega(m->par, pi1, om1);
        for (int i = 0; i < 3; ++i) om[i] = (om0[i] + om1[i]) / 2;
        double rq[9];
        sok3_quat_to_matrix(q, rq);
        // Cayley: (1 + W)(1 - W)^-1 with the inverse by the adjugate.
        {
            double w3[3] = {dt / 2 * om[0], dt / 2 * om[1], dt / 2 * om[2]}, h[9], p[9], mm[9], inv[9], c[9], want[9];
            hat(w3, h);
            for (int i = 0; i < 9; ++i) {
                p[i] = (i % 4 == 0) + h[i];
                mm[i] = (i % 4 == 0) - h[i];
            }
            const double det = mm[0] * (mm[4] * mm[8] - mm[5] * mm[7]) - mm[1] * (mm[3] * mm[8] - mm[5] * mm[6]) +
                               mm[2] * (mm[3] * mm[7] - mm[4] * mm[6]);
            inv[0] = (mm[4] * mm[8] - mm[5] * mm[7]) / det;
            inv[1] = (mm[2] * mm[7] - mm[1] * mm[8]) / det;
            inv[2] = (mm[1] * mm[5] - mm[2] * mm[4]) / det;
            inv[3] = (mm[5] * mm[6] - mm[3] * mm[8]) / det;
            inv[4] = (mm[0] * mm[8] - mm[2] * mm[6]) / det;
            inv[5] = (mm[2] * mm[3] - mm[0] * mm[5]) / det;
            inv[6] = (mm[3] * mm[7] - mm[4] * mm[6]) / det;
            inv[7] = (mm[1] * mm[6] - mm[0] * mm[7]) / det;
            inv[8] = (mm[0] * mm[4] - mm[1] * mm[3]) / det;
            matmul(p, inv, c);
            matmul(rq, c, want);
            sok3_attitude_workspace w;
            sok3_attitude_workspace_init(&w);
            sok3_attitude_state st;
            cr_assert_eq(sok3_attitude_init(&st, q), SOK3_OK);
            cr_assert_eq(sok3_attitude_akw_cayley.step(m, &w, dt, pi0, pi1, &st), SOK3_OK);
            double got[9];
            sok3_quat_to_matrix(st.q, got);
            cr_expect(max_abs_diff(got, want, 9) < 1e-14, "akw_cayley: |R - R_n cay| = %.3g (dt %g)",
                      max_abs_diff(got, want, 9), dt);
            // the angle is 2 atan |W|
            double r[4];
            sok3_quat_from_cayley(w3, r);
            const double nw = std::sqrt(w3[0] * w3[0] + w3[1] * w3[1] + w3[2] * w3[2]);
            cr_expect(std::fabs(2 * std::atan2(std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), r[3]) -
                                2 * std::atan(nw)) < 1e-14);
        }
        // Exponential: Rodrigues in long double.
        {
            const long double x[3] = {(long double)dt * om[0], (long double)dt * om[1], (long double)dt * om[2]};
            const long double th = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
            const long double a = std::sin(th) / th, b = (1 - std::cos(th)) / (th * th);
            const long double h[9] = {0, -x[2], x[1], x[2], 0, -x[0], -x[1], x[0], 0};
            double e[9], want[9];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    long double h2 = 0;
                    for (int l = 0; l < 3; ++l) h2 += h[3 * i + l] * h[3 * l + j];
                    e[3 * i + j] = static_cast<double>((i == j) + a * h[3 * i + j] + b * h2);
                }
            matmul(rq, e, want);
            sok3_attitude_workspace w;
            sok3_attitude_workspace_init(&w);
            sok3_attitude_state st;
            cr_assert_eq(sok3_attitude_init(&st, q), SOK3_OK);
            cr_assert_eq(sok3_attitude_akw_exp.step(m, &w, dt, pi0, pi1, &st), SOK3_OK);
            double got[9];
            sok3_quat_to_matrix(st.q, got);
            cr_expect(max_abs_diff(got, want, 9) < 2e-15 * (1 + static_cast<double>(th)),
                      "akw_exp: |R - R_n exp| = %.3g (|X| = %g)", max_abs_diff(got, want, 9), static_cast<double>(th));
        }
    }
    // quat_from_rotvec on both sides of its branch point h^2 = |x|^2/4 = 3/16 agrees with sin/cos.
    for (double f : {0.999999, 1.0, 1.000001, 1e-3, 1e-9, 0.0}) {
        const double h = std::sqrt(0.1875) * f, x[3] = {2 * h * 0.6, 0.0, 2 * h * 0.8};
        double r[4];
        sok3_quat_from_rotvec(x, r);
        const double want[4] = {h == 0 ? 0 : std::sin(h) * 0.6, 0, h == 0 ? 0 : std::sin(h) * 0.8, std::cos(h)};
        cr_expect(max_abs_diff(r, want, 4) <= 2.3e-16, "quat_from_rotvec at h = %.17g: off by %.3g", h,
                  max_abs_diff(r, want, 4));
    }
}

// Buss with the model's omega_dot is the paper's Buss when there is no torque (eps = 0), and
// differs from it when there is (eps3 = 5).
Test(attitude_steps, buss_paper_is_buss_without_the_torque)
{
    const sok3_system *spec = paper();
    const double none[3] = {0, 0, 0};
    std::vector<double> par(sok3_parametric.npar);
    sok3_system free;
    cr_assert_eq(sok3_system_bind(&free, &sok3_parametric, spec->inertia, none, par.data(), par.size()), SOK3_OK);
    const double pi0[3] = {0.3, -1.2, 0.7}, pi1[3] = {0.31, -1.19, 0.72}, q0[4] = {0.1, -0.2, 0.3, 0.9};
    for (const sok3_system *m : {static_cast<const sok3_system *>(&free), spec}) {
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state a, b;
        cr_assert_eq(sok3_attitude_init(&a, q0), SOK3_OK);
        b = a;
        cr_assert_eq(sok3_attitude_buss.step(m, &w, 0.1, pi0, pi1, &a), SOK3_OK);
        cr_assert_eq(sok3_attitude_buss_paper.step(m, &w, 0.1, pi0, pi1, &b), SOK3_OK);
        const double d = max_abs_diff(a.q, b.q, 4);
        if (m == spec)
            cr_expect(d > 1e-4, "with torque: buss and buss_paper agree (%.3g)", d);
        else
            cr_expect(d < 1e-15, "without torque: buss and buss_paper differ by %.3g", d);
    }
}

// The Hairer step is the symmetric projection of the trapezoidal rule: its result is the
// trapezoidal step (solved here as a 4x4 linear system with Q(q) of MATH 1c, independently of the
// quaternion product) normalised, the exact solution of the projection equations for linear f.
Test(attitude_steps, hairer_is_the_projected_trapezoidal_rule)
{
    const sok3_system *m = paper();
    uint64_t g = 777;
    for (int k = 0; k < 200; ++k) {
        double pi0[3], pi1[3], q[4];
        for (int i = 0; i < 3; ++i) {
            pi0[i] = 1.5 * next(g);
            pi1[i] = pi0[i] + 0.3 * next(g);
        }
        for (double &v : q) v = next(g);
        const double nq = norm4(q);
        for (double &v : q) v /= nq;
        const double dt = 0.075 * (1 + next(g)); /* dt |Omega| < 0.75: Newton contracts */
        for (int paper_variant = 0; paper_variant < 2; ++paper_variant) {
            double om0[3], om1[3];
            m->model->omega(m->par, pi0, om0);
            m->model->omega(m->par, paper_variant ? pi0 : pi1, om1);
            // q_dot = 1/2 Q(q) Omega, Q = [[q4,-q3,q2],[q3,q4,-q1],[-q2,q1,q4],[-q1,-q2,-q3]], is
            // linear in q: q_dot = M(Omega) q with M the 4x4 matrix below.
            auto mat = [](const double o[3], double M[16]) {
                const double v[16] = {0,     o[2],  -o[1], o[0],  -o[2], 0, o[0], o[1],
                                      o[1], -o[0], 0,     o[2],  -o[0], -o[1], -o[2], 0};
                for (int i = 0; i < 16; ++i) M[i] = v[i] / 2;
            };
            double M0[16], M1[16], A[16], rhs[4], y[4];
            mat(om0, M0);
            mat(om1, M1);
            for (int i = 0; i < 4; ++i) {
                rhs[i] = q[i];
                for (int j = 0; j < 4; ++j) {
                    rhs[i] += dt / 2 * M0[4 * i + j] * q[j];
                    A[4 * i + j] = (i == j) - dt / 2 * M1[4 * i + j];
                }
            }
            // check the matrix against the kinematics at one point: M(Omega) q = 1/2 Q(q) Omega
            {
                const double Q[12] = {q[3], -q[2], q[1], q[2], q[3], -q[0], -q[1], q[0], q[3], -q[0], -q[1], -q[2]};
                for (int i = 0; i < 4; ++i) {
                    double a = 0, b = 0;
                    for (int j = 0; j < 4; ++j) a += M0[4 * i + j] * q[j];
                    for (int j = 0; j < 3; ++j) b += Q[3 * i + j] * om0[j] / 2;
                    cr_assert(std::fabs(a - b) < 1e-15);
                }
            }
            // Gaussian elimination with partial pivoting.
            for (int c = 0; c < 4; ++c) {
                int p = c;
                for (int r = c + 1; r < 4; ++r)
                    if (std::fabs(A[4 * r + c]) > std::fabs(A[4 * p + c])) p = r;
                for (int j = 0; j < 4; ++j) std::swap(A[4 * c + j], A[4 * p + j]);
                std::swap(rhs[c], rhs[p]);
                for (int r = c + 1; r < 4; ++r) {
                    const double l = A[4 * r + c] / A[4 * c + c];
                    for (int j = c; j < 4; ++j) A[4 * r + j] -= l * A[4 * c + j];
                    rhs[r] -= l * rhs[c];
                }
            }
            for (int c = 3; c >= 0; --c) {
                double s = rhs[c];
                for (int j = c + 1; j < 4; ++j) s -= A[4 * c + j] * y[j];
                y[c] = s / A[4 * c + c];
            }
            const double ny = norm4(y);
            for (double &v : y) v /= ny;
            sok3_attitude_workspace w;
            sok3_attitude_workspace_init(&w);
            sok3_attitude_state st;
            cr_assert_eq(sok3_attitude_init(&st, q), SOK3_OK);
            cr_assert_eq((paper_variant ? sok3_attitude_hairer_paper : sok3_attitude_hairer).step(m, &w, dt, pi0, pi1, &st), SOK3_OK);
            cr_expect(max_abs_diff(st.q, y, 4) < 1e-14, "%s: off the projected trapezoid by %.3g (dt %g)",
                      paper_variant ? "hairer_paper" : "hairer", max_abs_diff(st.q, y, 4), dt);
            cr_expect(std::fabs(norm4(st.q) - 1) < 4e-16, "norm %.17g", norm4(st.q));
            cr_expect(w.last_iterations >= 1 && w.last_iterations < w.max_iter);
        }
    }
}

// The methods symmetric in sok3/methods.def (AKW's two and Hairer's): the step for -dt with the
// momenta swapped undoes the step (to round-off); the others (Heun, Buss, RK4, the paper's
// literal forms) do not.
// The Magnus methods keep the exact orbit in their workspace. Driven by a method that keeps H and K
// (the exact flow, Lewis-Simo), Pi_n stays on its level set, so the orbit is set up once and every
// later step continues it; the result equals setting the orbit up from Pi_n at every step (a fresh
// workspace per step) to round-off. A Pi_n off the level set by more than exact_tol (here
// Lewis-Simo's scaled by 1 + 1e-9 each step) sets the orbit up again at every step.
Test(attitude_steps, magnus_continues_its_orbit_on_the_level_set_and_equals_a_fresh_set_up)
{
    const sok3_scene *sc = paper_s4();
    const sok3_system *sys = sc->system;
    const double dt = 0.125;
    for (const sok3_attitude_method *am : {&sok3_attitude_magnus4, &sok3_attitude_magnus6}) {
        for (int src = 0; src < 3; ++src) {
            const sok3_stepper *dyn = src == 0 ? &sok3_exact_flow : &sok3_lewis_simo;
            const char *what = src == 0 ? "exact_flow" : src == 1 ? "lewis_simo" : "lewis_simo x (1 + 1e-9)";
            sok3_workspace ws;
            sok3_workspace_init(&ws);
            sok3_attitude_workspace w;
            sok3_attitude_workspace_init(&w);
            sok3_attitude_state st, fresh;
            cr_assert_eq(sok3_attitude_init(&st, sc->attitude0), SOK3_OK);
            fresh = st;
            double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, diff = 0;
            for (int s = 1; s <= 240; ++s) {
                double next[3] = {pi[0], pi[1], pi[2]};
                cr_assert_eq(dyn->step(sys, &ws, dt, next, nullptr), SOK3_OK);
                if (src == 2)
                    for (double &x : next) x *= 1 + 1e-9;
                cr_assert_eq(am->step(sys, &w, dt, pi, next, &st), SOK3_OK, "%s step %d", am->name, s);
                sok3_attitude_workspace w1;
                sok3_attitude_workspace_init(&w1);
                cr_assert_eq(am->step(sys, &w1, dt, pi, next, &fresh), SOK3_OK);
                cr_assert_eq(w1.exact_setups, 1u);
                diff = std::fmax(diff, sok3_quat_distance(st.q, fresh.q));
                std::memcpy(pi, next, sizeof pi);
            }
            std::fprintf(stderr, "  %s driven by %s: %lu orbit set-ups in 240 steps; |q - q(fresh set-up)| <= %.2e\n",
                         am->name, what, w.exact_setups, diff);
            cr_expect_eq(w.exact_setups, src == 2 ? 240u : 1u, "%s driven by %s", am->name, what);
            cr_expect(diff <= 1e-13, "%s driven by %s: %.3g", am->name, what, diff);
        }
    }
}

Test(attitude_steps, the_symmetric_methods_are_reversible)
{
    const sok3_system *m = paper();
    const double pi0[3] = {0.3, 1.7, 0.6}, pi1[3] = {0.45, 1.68, 0.55}, q0[4] = {0.5, -0.5, 0.5, -0.5}, dt = 0.125;
    int nsymmetric = 0, nother = 0;
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        cr_assert_eq(sok3_attitude_init(&st, q0), SOK3_OK);
        const sok3_attitude_state start = st;
        cr_assert_eq(sok3_attitude_step(am, m, &w, dt, pi0, pi1, &st), SOK3_OK);
        cr_assert_eq(sok3_attitude_step(am, m, &w, -dt, pi1, pi0, &st), SOK3_OK);
        const double d = sok3_quat_distance(st.q, start.q);
        if (row_of(am).symmetric) {
            ++nsymmetric;
            cr_expect(d < 1e-15, "%s: back and forth misses by %.3g", am->name, d);
        } else {
            ++nother;
            cr_expect(d > 1e-9, "%s: unexpectedly reversible (%.3g)", am->name, d);
        }
    }
    cr_expect(nsymmetric > 0 && nother > 0, "%d symmetric methods, %d others", nsymmetric, nother);
}

// The model's mrp_rate is the rate of s = q/(1 - q4) under q_dot = 1/2 q (x) (Omega, 0): by the
// chain rule s_dot = q_dot/(1 - q4) + q q4_dot/(1 - q4)^2 (the sign is the negative of (58)).
Test(attitude_steps, the_mrp_rate_kernel_is_the_quaternion_kinematics)
{
    const sok3_system *m = paper();
    uint64_t g = 4242;
    for (int k = 0; k < 500; ++k) {
        double s[3], om[3], q[4], qd[4], sdot[3], want[3];
        for (int i = 0; i < 3; ++i) {
            s[i] = next(g) / 1.8;
            om[i] = 3 * next(g);
        }
        sok3_quat_from_mrp(s, q);
        const double w4[4] = {om[0], om[1], om[2], 0};
        sok3_quat_mul(q, w4, qd);
        for (double &v : qd) v /= 2;
        for (int i = 0; i < 3; ++i) want[i] = qd[i] / (1 - q[3]) + q[i] * qd[3] / ((1 - q[3]) * (1 - q[3]));
        m->model->mrp_rate(m->par, s, om, sdot);
        cr_expect(max_abs_diff(sdot, want, 3) < 1e-14, "mrp_rate off by %.3g", max_abs_diff(sdot, want, 3));
    }
}

// The descriptors are the lines of sok3/methods.def, in its order: each found under its name, with
// its bit, order and mrp columns; paper_s4 (whose scene lists every method) has them all.
Test(attitude_steps, every_method_is_in_the_table_under_its_scene_name)
{
    const size_t n = sizeof method_rows / sizeof method_rows[0];
    cr_assert_eq(sok3_nattitude_methods, n);
    unsigned seen = 0;
    for (size_t i = 0; i < n; ++i) {
        const method_row &r = method_rows[i];
        const sok3_attitude_method *am = sok3_attitude_find(r.name);
        cr_assert_eq(am, r.am, "%s", r.name);
        cr_assert_eq(sok3_attitude_methods[i], r.am, "%s: not at %zu in sok3_attitude_methods", r.name, i);
        cr_expect_str_eq(am->name, r.name);
        cr_expect_eq(am->method, r.method, "%s", r.name);
        cr_expect_eq(am->method, 1u << r.bit, "%s", r.name);
        cr_expect(r.bit >= 8, "%s: bit %u is a dynamics bit", r.name, r.bit);
        cr_expect_eq(am->order, r.order, "%s", r.name);
        cr_expect_eq(am->mrp, r.mrp, "%s", r.name);
        cr_expect_eq(am->kernels, r.kernels, "%s", r.name);
        cr_expect_eq(am->symmetric, r.symmetric, "%s", r.name);
        cr_expect_eq(seen & am->method, 0u, "%s: bit %u twice", r.name, r.bit);
        seen |= am->method;
        cr_expect(r.kernels & SOK3_NEEDS_OMEGA, "%s: every method needs omega", r.name);
        cr_expect(paper()->model->methods & am->method, "paper_s4 lacks %s", r.name);
    }
    cr_expect_null(sok3_attitude_find("akw"));
    cr_expect_null(sok3_attitude_find(nullptr));
}

// ---- errors ----

namespace {

using method_filter = std::function<bool(const method_row &)>;

bool is_mrp(const method_row &r) { return r.mrp != 0; }

// Every method (or those `only` selects by their columns), the call's code, and the state and
// workspace counts (but failures) unchanged. Returns the number of methods tried.
int expect_failure(const sok3_system *m, sok3_attitude_workspace *w, double dt, const double *pi0, const double *pi1,
                   sok3_attitude_state *st, int want, const char *what, const method_filter &only = nullptr)
{
    int tried = 0;
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        if (only && !only(row_of(am))) continue;
        ++tried;
        sok3_attitude_state before;
        if (st) std::memcpy(&before, st, sizeof before);
        sok3_attitude_workspace wbefore;
        if (w) std::memcpy(&wbefore, w, sizeof wbefore);
        const int rc = sok3_attitude_step(am, m, w, dt, pi0, pi1, st);
        cr_expect_eq(rc, want, "%s, %s: got %d (%s), want %d", what, am->name, rc, sok3_strerror(rc), want);
        if (st) cr_expect(std::memcmp(&before, st, sizeof before) == 0, "%s, %s: state changed", what, am->name);
        if (w) {
            cr_expect_eq(w->failures, wbefore.failures + 1, "%s, %s: failure not counted", what, am->name);
            wbefore.failures = w->failures;
            cr_expect(std::memcmp(&wbefore, w, sizeof wbefore) == 0, "%s, %s: workspace changed", what, am->name);
        }
    }
    cr_expect_gt(tried, 0, "%s: no method selected", what);
    return tried;
}

// Every method `only` selects succeeds from (a copy of) *st.
void expect_success(const sok3_system *m, double dt, const double *pi0, const double *pi1, const sok3_attitude_state *st,
                    const char *what, const method_filter &only)
{
    int tried = 0;
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        if (!only(row_of(am))) continue;
        ++tried;
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state t = *st;
        const int rc = sok3_attitude_step(am, m, &w, dt, pi0, pi1, &t);
        cr_expect_eq(rc, SOK3_OK, "%s, %s: got %d (%s)", what, am->name, rc, sok3_strerror(rc));
    }
    cr_expect_gt(tried, 0, "%s: no method selected", what);
}

}  // namespace

Test(attitude_errors, bad_quaternions_are_refused_with_the_state_unchanged)
{
    const sok3_system *m = paper();
    const double pi0[3] = {0.1, 1.9, 0.6}, pi1[3] = {0.2, 1.9, 0.55};
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st;
    cr_assert_eq(sok3_attitude_init(&st, paper_s4()->attitude0), SOK3_OK);
    st.q[0] = st.q[1] = st.q[2] = st.q[3] = 0;
    expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "zero quaternion");
    st.q[3] = std::nan("");
    expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "NaN quaternion");
    st.q[3] = INFINITY;
    expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "infinite quaternion");
    st.q[3] = 2;
    expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "quaternion of norm 2");
    // init refuses zero and non-finite quaternions and normalises the others
    const double zero[4] = {0, 0, 0, 0}, nanq[4] = {0, std::nan(""), 0, 1}, two[4] = {0, 0, 0, 2};
    sok3_attitude_state t, before;
    std::memset(&t, 0x5a, sizeof t);
    before = t;
    cr_expect_eq(sok3_attitude_init(&t, zero), SOK3_EINVAL);
    cr_expect_eq(sok3_attitude_init(&t, nanq), SOK3_EINVAL);
    cr_expect_eq(sok3_attitude_init(&t, nullptr), SOK3_EINVAL);
    cr_expect_eq(sok3_attitude_init(nullptr, two), SOK3_EINVAL);
    cr_expect(std::memcmp(&t, &before, sizeof t) == 0);
    cr_expect_eq(sok3_attitude_init(&t, two), SOK3_OK);
    cr_expect(t.q[3] == 1 && t.s[0] == 0 && t.s[1] == 0 && t.s[2] == 0);
    // the MRP methods also refuse an s that is not the attitude of q, or outside |s| <= 1
    cr_assert_eq(sok3_attitude_init(&st, two), SOK3_OK);
    st.s[1] = 0.5;
    expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "s inconsistent with q", is_mrp);
    expect_success(m, 0.125, pi0, pi1, &st, "the quaternion methods ignore s", std::not_fn(is_mrp));
    const double q2[4] = {0, 0, 0, -1};
    cr_assert_eq(sok3_attitude_init(&st, q2), SOK3_OK);
    st.s[2] = 1.5; /* the shadow of (0, 0, -1/1.5) is not q2 anyway; and |s| > 1 */
    expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "|s| > 1", is_mrp);
    st.s[2] = std::nan("");
    expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "NaN s", is_mrp);
}

Test(attitude_errors, non_finite_momenta_and_steps_are_refused_with_the_state_unchanged)
{
    const sok3_system *m = paper();
    const double good[3] = {0.1, 1.9, 0.6}, nan3[3] = {0.1, std::nan(""), 0.6}, inf3[3] = {INFINITY, 1.9, 0.6},
                 huge[3] = {1e300, 1e300, 1e300};
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st;
    const double q0[4] = {0.5, 0.5, -0.5, -0.5};
    cr_assert_eq(sok3_attitude_init(&st, q0), SOK3_OK);
    expect_failure(m, &w, 0.125, nan3, good, &st, SOK3_ENONFINITE, "NaN pi_n");
    expect_failure(m, &w, 0.125, good, nan3, &st, SOK3_ENONFINITE, "NaN pi_np1");
    expect_failure(m, &w, 0.125, inf3, good, &st, SOK3_ENONFINITE, "infinite pi_n");
    expect_failure(m, &w, 0.125, good, inf3, &st, SOK3_ENONFINITE, "infinite pi_np1");
    expect_failure(m, &w, std::nan(""), good, good, &st, SOK3_ENONFINITE, "NaN dt");
    expect_failure(m, &w, INFINITY, good, good, &st, SOK3_ENONFINITE, "infinite dt");
    // finite input whose Omega, rates or result overflow
    expect_failure(m, &w, 1e300, huge, huge, &st, SOK3_ENONFINITE, "overflow");
}

Test(attitude_errors, null_arguments_missing_kernels_and_bad_settings_are_refused)
{
    const sok3_system *m = paper();
    const double pi0[3] = {0.1, 1.9, 0.6}, pi1[3] = {0.2, 1.9, 0.55};
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st;
    cr_assert_eq(sok3_attitude_init(&st, paper_s4()->attitude0), SOK3_OK);
    expect_failure(nullptr, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "NULL system");
    expect_failure(m, nullptr, 0.125, pi0, pi1, &st, SOK3_EINVAL, "NULL workspace");
    expect_failure(m, &w, 0.125, nullptr, pi1, &st, SOK3_EINVAL, "NULL pi_n");
    expect_failure(m, &w, 0.125, pi0, nullptr, &st, SOK3_EINVAL, "NULL pi_np1");
    expect_failure(m, &w, 0.125, pi0, pi1, nullptr, SOK3_EINVAL, "NULL state");
    cr_expect_eq(sok3_attitude_step(nullptr, m, &w, 0.125, pi0, pi1, &st), SOK3_EINVAL);

    // A model without a kernel: every method that calls it (its kernels column) refuses, every
    // other method runs (so none calls a kernel its column omits).
    int stripped = 0;
#define SOK3_TEST_STRIP_KERNEL_(name, NAME, kind, ret, params, args, doc, batch)                               \
    if (m->model->name) {                                                                                      \
        sok3_model c = *m->model;                                                                              \
        c.name = nullptr;                                                                                      \
        sok3_system cs = *m;                                                                                   \
        cs.model = &c;                                                                                         \
        const auto needs = [](const method_row &r) { return (r.kernels & SOK3_NEEDS_##NAME) != 0; };          \
        bool any = false;                                                                                      \
        for (const method_row &r : method_rows) any = any || needs(r);                                         \
        if (any) {                                                                                             \
            expect_failure(&cs, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "no " #name " kernel", needs);          \
            ++stripped;                                                                                        \
        }                                                                                                      \
        if (!std::all_of(std::begin(method_rows), std::end(method_rows), needs))                               \
            expect_success(&cs, 0.125, pi0, pi1, &st, "without " #name, std::not_fn(needs));                   \
    }
    SOK3_KERNELS(SOK3_TEST_STRIP_KERNEL_, double)
#undef SOK3_TEST_STRIP_KERNEL_
    unsigned needed = 0;
    for (const method_row &r : method_rows) needed |= r.kernels;
    cr_expect_eq(stripped, __builtin_popcount(needed), "%d of the kernels the methods need stripped", stripped);
    // a scene generated without some method's kernels (free_body lists no MRP method) still runs
    // the methods whose kernels it has, and refuses the others
    const sok3_scene *fb = sok3_scene_find("free_body");
    cr_assert_not_null(fb);
    const auto on_free_body = [fb](const method_row &r) { return runs_on(r.am, fb->system); };
    expect_failure(fb->system, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "free_body lacks the kernels",
                   std::not_fn(on_free_body));
    expect_success(fb->system, 0.125, pi0, pi1, &st, "free_body", on_free_body);
    // an unbound parametric model
    sok3_system unbound = *m;
    unbound.model = &sok3_parametric;
    unbound.par = nullptr;
    expect_failure(&unbound, &w, 0.125, pi0, pi1, &st, SOK3_EINVAL, "unbound parametric model");

    sok3_attitude_workspace bad = w;
    bad.tol = 0;
    expect_failure(m, &bad, 0.125, pi0, pi1, &st, SOK3_EINVAL, "tol = 0");
    bad = w;
    bad.tol = std::nan("");
    expect_failure(m, &bad, 0.125, pi0, pi1, &st, SOK3_EINVAL, "tol = NaN");
    bad = w;
    bad.max_iter = 0;
    expect_failure(m, &bad, 0.125, pi0, pi1, &st, SOK3_EINVAL, "max_iter = 0");
    bad = w;
    bad.unit_tol = 0;
    expect_failure(m, &bad, 0.125, pi0, pi1, &st, SOK3_EINVAL, "unit_tol = 0");
}

// The iterative methods (Hairer's: simplified Newton, which converges linearly): a method that
// takes more than one iteration at the default settings cannot reach the tolerance with one
// allowed: SOK3_ENOCONV, the state unchanged; the others do not iterate and run with any limit.
Test(attitude_errors, the_iterative_methods_report_no_convergence_with_the_state_unchanged)
{
    const sok3_system *m = paper();
    const double pi0[3] = {0.1, 1.9, 0.6}, pi1[3] = {0.3, 1.85, 0.5};
    sok3_attitude_state st;
    cr_assert_eq(sok3_attitude_init(&st, paper_s4()->attitude0), SOK3_OK);
    int iterative = 0;
    for (const method_row &r : method_rows) {
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state t = st;
        cr_assert_eq(r.am->step(m, &w, 0.125, pi0, pi1, &t), SOK3_OK, "%s", r.name);
        const int iterations = w.last_iterations;
        std::fprintf(stderr, "  %-13s at dt = 1/8: %d Newton iterations\n", r.name, iterations);
        sok3_attitude_workspace_init(&w);
        w.max_iter = 1;
        if (iterations > 1) {
            ++iterative;
            expect_failure(m, &w, 0.125, pi0, pi1, &st, SOK3_ENOCONV, "one Newton iteration",
                           [&r](const method_row &x) { return &x == &r; });
        } else {
            t = st;
            cr_expect_eq(r.am->step(m, &w, 0.125, pi0, pi1, &t), SOK3_OK, "%s with max_iter = 1", r.name);
        }
    }
    cr_expect_gt(iterative, 0, "no method iterates");
}

// ---- monodromy: sok3_trajectory_periodic ----

// The commensurate grid of paper_s4: per_period = 20 2^j steps of dt_j = T / per_period, output
// every 2^j steps at t = m dt_0 (dividing by 2^j is exact), m = 0 .. 242 (t <= 30).
constexpr long k_periodic_outputs = 242;

std::vector<sok3_row> periodic_rows(const sok3_attitude_method *am, int j, double *dt)
{
    const sok3_scene *sc = paper_s4();
    const long per = 20L << j, every = 1L << j;
    std::vector<sok3_period_point> period(static_cast<size_t>(per + 1));
    std::vector<sok3_row> rows(k_periodic_outputs + 1);
    sok3_memory_sink ms;
    const sok3_sink sink = sok3_memory_sink_make(&ms, rows.data(), rows.size());
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st;
    cr_assert_eq(sok3_attitude_init(&st, sc->attitude0), SOK3_OK);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    long done = -1;
    const int rc = sok3_trajectory_periodic(sc->system, am, &w, per, period.data(), k_periodic_outputs * every, every, pi,
                                            &st, &sink, &done, dt);
    cr_assert_eq(rc, SOK3_OK, "%s: %s", am->name, sok3_strerror(rc));
    cr_assert_eq(done, k_periodic_outputs * every);
    cr_assert_eq(ms.count, rows.size());
    cr_assert_eq(w.steps, static_cast<unsigned long>(per), "one period of attitude steps, no more");
    return rows;
}

// Against stepping: the monodromy reproduces sok3_trajectory_attitude with the exact flow on the
// same grid (the same Magnus steps for the first period, then Q(t + T) = Q(T) Q(t) in place of
// the steps) to round-off, with one period of attitude steps instead of twelve.
Test(attitude_periodic, the_monodromy_equals_stepping_the_exact_flow_and_magnus_over_twelve_periods)
{
    const sok3_scene *sc = paper_s4();
    for (const sok3_attitude_method *am : {&sok3_attitude_magnus4, &sok3_attitude_magnus6}) {
        double dt = 0;
        const std::vector<sok3_row> rows = periodic_rows(am, 1, &dt);
        std::vector<sok3_row> stepped(k_periodic_outputs + 1);
        sok3_memory_sink ms;
        const sok3_sink sink = sok3_memory_sink_make(&ms, stepped.data(), stepped.size());
        sok3_workspace ws;
        sok3_workspace_init(&ws);
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        cr_assert_eq(sok3_attitude_init(&st, sc->attitude0), SOK3_OK);
        double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]}, dq = 0, dp = 0;
        cr_assert_eq(sok3_trajectory_attitude(sc->system, &sok3_exact_flow, &ws, am, &w, dt, k_periodic_outputs * 2, 2, pi,
                                              &st, &sink, nullptr),
                     SOK3_OK);
        for (size_t m = 0; m < rows.size(); ++m) {
            cr_assert_eq(rows[m].t, stepped[m].t);
            dq = std::fmax(dq, sok3_quat_distance(rows[m].q, stepped[m].q));
            dp = std::fmax(dp, max_abs_diff(rows[m].pi, stepped[m].pi, 3));
        }
        std::fprintf(stderr, "  %s: monodromy against stepping, dt = T/40, t <= %.3f: |dq| <= %.2e, |dPi| <= %.2e\n",
                     am->name, rows.back().t, dq, dp);
        cr_expect(dq <= 1e-13 && dp <= 1e-13, "%s: %.3g %.3g", am->name, dq, dp);
    }
}

// Against the 40-digit reference on the commensurate grid: magnus6's order 6 survives the
// monodromy (dt = T/20 .. T/160), and the error is that of stepping.
Test(attitude_periodic, the_monodromy_keeps_magnus6_sixth_order_against_the_40_digit_reference)
{
    double dt0 = 0;
    const std::vector<sok3_row> rows0 = periodic_rows(&sok3_attitude_magnus6, 0, &dt0);
    const sok3::scene sc = paper_scene();
    std::vector<cln::cl_RA> times;
    for (long m = 0; m <= k_periodic_outputs; ++m) times.push_back(cln::rational(cln::cl_F(static_cast<double>(m) * dt0)));
    const std::vector<sok3ref::state> ref = sok3ref::integrate(sc.inertia, sc.gains, sc.pi0, sc.attitude0, times, 40);
    double prev = 0;
    for (int j = 0; j <= 3; ++j) {
        double dt = 0, err = 0;
        const std::vector<sok3_row> rows = periodic_rows(&sok3_attitude_magnus6, j, &dt);
        cr_assert_eq(dt, dt0 / (1 << j));
        for (size_t m = 0; m < rows.size(); ++m) {
            cr_assert_eq(rows[m].t, static_cast<double>(m) * dt0);
            const double q[4] = {cln::double_approx(ref[m].q[0]), cln::double_approx(ref[m].q[1]),
                                 cln::double_approx(ref[m].q[2]), cln::double_approx(ref[m].q[3])};
            const double p[3] = {cln::double_approx(ref[m].pi[0]), cln::double_approx(ref[m].pi[1]),
                                 cln::double_approx(ref[m].pi[2])};
            err = std::fmax(err, std::fmax(sok3_quat_distance(rows[m].q, q), max_abs_diff(rows[m].pi, p, 3)));
        }
        const double order = j ? std::log2(prev / err) : 0;
        std::fprintf(stderr, "  magnus6 monodromy dt = T/%ld: error %.3e%s", 20L << j, err, j ? "" : "\n");
        if (j) std::fprintf(stderr, ", observed order %.4f\n", order);
        if (j) cr_expect(std::fabs(order - 6) <= 0.1, "T/%ld: order %.4f", 20L << j, order);
        prev = err;
    }
}

Test(attitude_periodic, a_non_periodic_orbit_and_bad_arguments_are_refused_with_nothing_written)
{
    const sok3_scene *sc = paper_s4();
    std::vector<sok3_period_point> period(21);
    sok3_row row;
    sok3_memory_sink ms;
    const sok3_sink sink = sok3_memory_sink_make(&ms, &row, 1);
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st, st0;
    cr_assert_eq(sok3_attitude_init(&st, sc->attitude0), SOK3_OK);
    st0 = st;
    double dt = 0;
    const double axis[3] = {0, 0, 1.5}; /* an equilibrium: no period */
    double pi[3] = {axis[0], axis[1], axis[2]};
    long done = -1;
    cr_expect_eq(sok3_trajectory_periodic(sc->system, &sok3_attitude_magnus6, &w, 20, period.data(), 10, 1, pi, &st, &sink,
                                          &done, &dt),
                 SOK3_EINVAL);
    cr_expect_eq(done, 0);
    std::memcpy(pi, sc->pi0, sizeof pi);
    cr_expect_eq(sok3_trajectory_periodic(sc->system, &sok3_attitude_magnus6, &w, 0, period.data(), 10, 1, pi, &st, &sink,
                                          &done, &dt),
                 SOK3_EINVAL);
    cr_expect_eq(sok3_trajectory_periodic(sc->system, &sok3_attitude_magnus6, &w, 20, nullptr, 10, 1, pi, &st, &sink, &done,
                                          &dt),
                 SOK3_EINVAL);
    cr_expect_eq(sok3_trajectory_periodic(sc->system, &sok3_attitude_magnus6, &w, 20, period.data(), 10, 0, pi, &st, &sink,
                                          &done, &dt),
                 SOK3_EINVAL);
    cr_expect_eq(ms.count, 0u);
    cr_expect(std::memcmp(&st, &st0, sizeof st) == 0);
    cr_expect(std::memcmp(pi, sc->pi0, sizeof pi) == 0);
    cr_expect_eq(w.steps, 0u);
}

// ---- the attitude error angle (sok3_quat_angle; docs/MATH.md 1e) ----

namespace {

template <class R> R next_up(R x)
{
    if constexpr (std::is_same<R, long double>::value) return std::nextafter(x, (R)INFINITY);
#ifdef SOK3_HAVE_FLOAT128
    else if constexpr (std::is_same<R, sok3_float128>::value) return nextafterq(x, (R)INFINITY);
#endif
    else return std::nextafter(x, (R)INFINITY);
}

// The largest error, in ulps of the correctly rounded angle, of angle(p, q) over inputs whose
// product conj(p) (x) q the kit computes exactly (p the identity; q any four numbers of R) and
// over random unit p, q (the reference from the product d the kit computes, sok3_quat_mul's
// bits): 2 atan2(|v|, |w|) of d in CLN at 60 digits.
template <class R> double angle_error(R (*angle)(const R *, const R *), void (*mul)(const R *, const R *, R *))
{
    const cln::float_format_t ff = cln::float_format(60);
    uint64_t g = 0x2545f4914f6cdd1du;
    double worst = 0;
    const double marks[] = {0, 1e-300, 1e-30, 1e-8, 0.2, 0.25, 0.5, 0.75, 0.9, 1}; // t = min/max near the seams
    for (int i = 0; i < 6000; ++i) {
        R p[4] = {0, 0, 0, 1}, q[4], d[4];
        if (i < 4000) { // the product exact: d = q
            const double t = i % 3 ? sok3_rng_uniform(&g, 0, 1) : marks[i / 3 % 10] * (1 + sok3_rng_uniform(&g, -1e-3, 1e-3));
            const double big = sok3_rng_uniform(&g, 0.1, 2), small = big * t;
            const int swap = i / 2 % 2, axis = i % 3;
            // extra bits below the double's: the wider types get inputs of their own width
            const R lo = (R)sok3_rng_uniform(&g, -1, 1) * (R)0x1p-60;
            const R huge = i % 11 == 0 ? (R)0x1p700 : 1; /* |v|^2 beyond the double range: the scaled branch */
            const R y = (R)(swap ? big : small) * (1 + lo) * huge, x = (R)(swap ? small : big) * (i % 5 ? 1 : -1) * huge;
            for (int k = 0; k < 3; ++k) q[k] = 0;
            q[axis] = y, q[3] = x;
            if (i % 7 == 0) q[(axis + 1) % 3] = y / 3; // two components: the norm rounds
        } else { // random unit p and q
            for (R *v : {p, q}) {
                R n2 = 0;
                for (int k = 0; k < 4; ++k) v[k] = (R)sok3_rng_uniform(&g, -1, 1), n2 += v[k] * v[k];
                for (int k = 0; k < 4; ++k) v[k] /= std::sqrt((double)n2);
            }
        }
        const R pc[4] = {-p[0], -p[1], -p[2], p[3]};
        mul(pc, q, d);
        const cln::cl_R y2 = cln::square(exact_rational(d[0])) + cln::square(exact_rational(d[1])) +
                             cln::square(exact_rational(d[2]));
        const cln::cl_F y = cln::sqrt(cln::cl_float(y2, ff)), x = cln::cl_float(cln::abs(exact_rational(d[3])), ff);
        const cln::cl_F ref = (cln::zerop(y) && cln::zerop(x)) ? cln::cl_float(0, ff) : cln::cl_float(2 * cln::atan(x, y), ff);
        const R got = angle(p, q), near = from_cln<R>(ref);
        const cln::cl_R ulp = exact_rational(next_up(near)) - exact_rational(near);
        const double e = cln::double_approx(cln::abs(exact_rational(got) - ref) / ulp);
        cr_assert(e <= 4, "angle %d: %.20Lg against %.20Lg: %.2f ulps", i, (long double)got, (long double)near, e);
        worst = std::max(worst, e);
    }
    return worst;
}

} // namespace

TestSuite(attitude_angle, .timeout = 120);

Test(attitude_angle, within_four_ulps_of_cln_in_every_type)
{
    const double ed = angle_error<double>(sok3_quat_angle, sok3_quat_mul);
    const double el = angle_error<long double>(sok3_quat_angle_l, sok3_quat_mul_l);
    std::fprintf(stderr, "[attitude_angle] largest error: double %.2f, long double %.2f ulps\n", ed, el);
#ifdef SOK3_HAVE_FLOAT128
    const double eq = angle_error<sok3_float128>(sok3_quat_angle_q, sok3_quat_mul_q);
    std::fprintf(stderr, "[attitude_angle] largest error: binary128 %.2f ulps\n", eq);
#endif
}

// The batch gives the scalar bits; the same attitude (q and -q) is angle 0 from the identity;
// a non-finite product is NaN.
Test(attitude_angle, the_batch_is_the_scalar_and_the_edges)
{
    uint64_t g = 0x9e3779b97f4a7c15u;
    enum { L = SOK3_BATCH_LANES };
    for (int r = 0; r < 200; ++r) {
        double p[4], q[4][L], out[L];
        for (int k = 0; k < 4; ++k) p[k] = sok3_rng_uniform(&g, -1, 1);
        for (int k = 0; k < 4; ++k)
            for (int l = 0; l < L; ++l) q[k][l] = sok3_rng_uniform(&g, -1, 1) * (l == 3 ? 1e-200 : 1);
        sok3_quat_angle_batch(p, q, out);
        for (int l = 0; l < L; ++l) {
            const double ql[4] = {q[0][l], q[1][l], q[2][l], q[3][l]}, a = sok3_quat_angle(p, ql);
            cr_assert(std::memcmp(&a, &out[l], sizeof a) == 0, "lane %d: %.17g against %.17g", l, out[l], a);
        }
    }
    const double id[4] = {0, 0, 0, 1}, minus[4] = {0, 0, 0, -1}, turn[4] = {1, 0, 0, 0};
    cr_assert_eq(sok3_quat_angle(id, id), 0);
    cr_assert_eq(sok3_quat_angle(id, minus), 0, "q and -q: one attitude");
    cr_assert_eq(sok3_quat_angle(id, turn), 2 * (double)(1.5707963267948966192313216916397514420985846996876L));
    const double bad[4] = {NAN, 0, 0, 1}, inf[4] = {INFINITY, 0, 0, 1};
    cr_assert(std::isnan(sok3_quat_angle(id, bad)) && std::isnan(sok3_quat_angle(id, inf)) && std::isnan(sok3_quat_angle(inf, id)));
}
