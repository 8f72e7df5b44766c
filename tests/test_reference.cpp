// The high-precision reference (reference/): the Taylor integrator against the Jacobi-elliptic
// closed form, the first integrals, its own precision, exact equilibria, the closed-form attitude
// for constant Omega, the period, and bad input.
#include <criterion/criterion.h>

#include <cln/float.h>
#include <cln/integer.h>
#include <cln/rational.h>
#include <cln/real.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "elliptic.hpp"
#include "scene.hpp"
#include "taylor.hpp"

using cln::cl_F;
using cln::cl_I;
using cln::cl_RA;
using GiNaC::ex;
using GiNaC::numeric;

namespace {

sok3::scene load(const char *name)
{
    return sok3::load_scene(std::string(SOK3_SOURCE_DIR) + "/scenes/" + name + ".toml");
}

double dbl(const cl_F &x) { return cln::double_approx(x); }

// |x| as a double; differences of interest are ~1e-45, far inside the double range.
double mag(const cl_F &x) { return std::fabs(cln::double_approx(x)); }

double max_diff(const cl_F *a, const cl_F *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = std::fmax(m, mag(a[i] - b[i]));
    return m;
}

std::vector<cl_RA> grid(const cl_RA &dt, long n)
{
    std::vector<cl_RA> t;
    for (long k = 0; k <= n; ++k) t.push_back(dt * k);
    return t;
}

// H = 1/2 sum Pi_i^2 / (I_i eb_i), K = 1/2 sum k_i Pi_i^2, k = (eb2 eb3, eb1 eb3, eb1 eb2).
struct integrals {
    cl_F h, k;
};
integrals first_integrals(const sok3::scene &s, const cl_F pi[3], long digits)
{
    cl_F eb[3], inertia[3];
    for (int i = 0; i < 3; ++i) {
        eb[i] = sok3ref::to_float(1 - s.gains[i], digits, "eb");
        inertia[i] = sok3ref::to_float(s.inertia[i], digits, "I");
    }
    const cl_F kk[3] = {eb[1] * eb[2], eb[0] * eb[2], eb[0] * eb[1]};
    cl_F h = cln::cl_float(0, eb[0]), k = h;
    for (int i = 0; i < 3; ++i) {
        const cl_F p = cln::cl_float(pi[i], eb[0]);
        h = h + p * p / (inertia[i] * eb[i]);
        k = k + kk[i] * p * p;
    }
    return {cln::scale_float(h, -1), cln::scale_float(k, -1)};
}

cl_F qnorm(const cl_F q[4]) { return cln::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }

void expect_matches_elliptic(const ex inertia[3], const ex gains[3], const ex pi0[3],
                             const std::vector<cl_RA> &times, double tol, const char *what)
{
    const ex q0[4] = {0, 0, 0, 1};
    const std::vector<sok3ref::state> xs = sok3ref::integrate(inertia, gains, pi0, q0, times, 40);
    const std::vector<std::array<cl_F, 3>> el =
        sok3ref::elliptic_pi(inertia, gains, pi0[1], pi0[2], times, 40);
    for (std::size_t k = 0; k < times.size(); ++k) {
        const double e = max_diff(xs[k].pi, el[k].data(), 3);
        cr_expect(e < tol, "%s: t = %g: |Pi_taylor - Pi_elliptic| = %.3g (tol %.1g)", what,
                  cln::double_approx(times[k]), e, tol);
    }
}

}  // namespace

TestSuite(reference, .timeout = 300);

// (1) The Taylor integrator against the closed form (0 < m < 1 about Pi2 for paper_s4; m < 0
// about Pi3, the negative-parameter transformation, for free_body).
Test(reference, taylor_matches_elliptic_scenes)
{
    const std::vector<cl_RA> times = {1, cl_RA(15) / 2, 30};
    for (const char *name : {"paper_s4", "free_body", "stabilized_s7"}) {
        const sok3::scene s = load(name);
        expect_matches_elliptic(s.inertia, s.gains, s.pi0, times, 1e-30, name);
    }
}

// The remaining branches of the closed form: m2 > 1 (so the orbit is about Pi3 with 0 < m3 < 1,
// the reciprocal modulus) and gains with b = (+, +, -) (about Pi2 with m2 < 0).
Test(reference, taylor_matches_elliptic_branches)
{
    const std::vector<cl_RA> times = {cl_RA(1) / 3, 1, cl_RA(15) / 2, 30};
    const sok3::scene s = load("paper_s4");
    {
        const ex pi0[3] = {0, 1, 2};
        const sok3ref::elliptic_orbit o = sok3ref::elliptic_orbit_of(s.inertia, s.gains, pi0[1], pi0[2]);
        cr_expect(o.axis == 3 && cln::plusp(o.m) && o.m < cln::cl_float(1, o.m), "m2 > 1: axis %d, m %g", o.axis, dbl(o.m));
        expect_matches_elliptic(s.inertia, s.gains, pi0, times, 1e-30, "pi0 = (0, 1, 2)");
    }
    {
        const ex gains[3] = {0, 2, 5};
        const ex pi0[3] = {0, numeric(3, 2), numeric(-1, 2)};
        const sok3ref::elliptic_orbit o = sok3ref::elliptic_orbit_of(s.inertia, gains, pi0[1], pi0[2]);
        cr_expect(o.axis == 2 && cln::minusp(o.m), "b = (+,+,-): axis %d, m %g", o.axis, dbl(o.m));
        expect_matches_elliptic(s.inertia, gains, pi0, times, 1e-30, "gains (0, 2, 5)");
    }
    {
        const sok3::scene f = load("free_body");
        const sok3ref::elliptic_orbit o = sok3ref::elliptic_orbit_of(f.inertia, f.gains, f.pi0[1], f.pi0[2]);
        cr_expect(o.axis == 3 && cln::minusp(o.m), "free body: axis %d, m %g", o.axis, dbl(o.m));
        const sok3ref::elliptic_orbit p = sok3ref::elliptic_orbit_of(s.inertia, s.gains, s.pi0[1], s.pi0[2]);
        cr_expect(p.axis == 2 && cln::plusp(p.m) && p.m < cln::cl_float(1, p.m), "paper_s4: axis %d, m %g", p.axis, dbl(p.m));
    }
}

// (2) H, K and |q| are conserved (paper_s4, and a general Pi0 with three gains).
Test(reference, first_integrals_conserved)
{
    for (const char *name : {"paper_s4", "three_gains"}) {
        const sok3::scene s = load(name);
        const std::vector<cl_RA> times = grid(cl_RA(1) / 4, 120);  // [0, 30]
        const std::vector<sok3ref::state> xs = sok3ref::integrate(s.inertia, s.gains, s.pi0, s.attitude0, times, 40);
        const integrals i0 = first_integrals(s, xs[0].pi, 60);
        double eh = 0, ek = 0, eq = 0;
        for (const sok3ref::state &x : xs) {
            const integrals i = first_integrals(s, x.pi, 60);
            eh = std::fmax(eh, mag((i.h - i0.h) / i0.h));
            ek = std::fmax(ek, mag((i.k - i0.k) / i0.k));
            eq = std::fmax(eq, mag(qnorm(x.q) - 1));
        }
        cr_expect(eh < 1e-35, "%s: relative drift of H %.3g", name, eh);
        cr_expect(ek < 1e-35, "%s: relative drift of K %.3g", name, ek);
        cr_expect(eq < 1e-35, "%s: ||q| - 1| %.3g", name, eq);
    }
}

// (3) Raising the precision from 40 to 60 digits changes the result at t = 30 by < 1e-33.
Test(reference, self_consistent_in_precision)
{
    for (const char *name : {"paper_s4", "three_gains"}) {
        const sok3::scene s = load(name);
        const std::vector<cl_RA> times = {30};
        const sok3ref::state a = sok3ref::integrate(s.inertia, s.gains, s.pi0, s.attitude0, times, 40)[0];
        const sok3ref::state b = sok3ref::integrate(s.inertia, s.gains, s.pi0, s.attitude0, times, 60)[0];
        const double ep = max_diff(a.pi, b.pi, 3), eq = max_diff(a.q, b.q, 4);
        cr_expect(ep < 1e-33, "%s: |Pi_40 - Pi_60| = %.3g", name, ep);
        cr_expect(eq < 1e-33, "%s: |q_40 - q_60| = %.3g", name, eq);
    }
}

// The output grid does not change the result (the steps differ, the answer does not), and t = 0
// returns the initial state.
Test(reference, independent_of_output_grid)
{
    const sok3::scene s = load("paper_s4");
    const std::vector<sok3ref::state> fine = sok3ref::integrate(s.inertia, s.gains, s.pi0, s.attitude0, grid(cl_RA(1) / 8, 240), 40);
    const std::vector<sok3ref::state> one = sok3ref::integrate(s.inertia, s.gains, s.pi0, s.attitude0, {30}, 40);
    const double ep = max_diff(fine.back().pi, one[0].pi, 3), eq = max_diff(fine.back().q, one[0].q, 4);
    cr_expect(ep < 1e-36 && eq < 1e-36, "grid 1/8 vs one output: %.3g, %.3g", ep, eq);
    for (int i = 0; i < 3; ++i)
        cr_expect(fine[0].pi[i] == sok3ref::to_float(s.pi0[i], 40, "pi0"), "t = 0: pi%d changed", i + 1);
    for (int j = 0; j < 4; ++j)
        cr_expect(fine[0].q[j] == sok3ref::to_float(s.attitude0[j], 40, "q0"), "t = 0: q%d changed", j + 1);
}

// (4) Pi0 on a principal axis is an equilibrium: the other components stay exactly zero.
Test(reference, principal_axis_exact)
{
    const sok3::scene s = load("paper_s4");
    const ex axes[3][3] = {{numeric(3, 2), 0, 0}, {0, 2, 0}, {0, 0, numeric(-1, 3)}};
    const std::vector<cl_RA> times = {1, cl_RA(15) / 2, 30};
    for (int a = 0; a < 3; ++a) {
        const std::vector<sok3ref::state> xs = sok3ref::integrate(s.inertia, s.gains, axes[a], s.attitude0, times, 40);
        for (const sok3ref::state &x : xs)
            for (int i = 0; i < 3; ++i) {
                const cl_F want = sok3ref::to_float(axes[a][i], 40, "pi");
                cr_expect(x.pi[i] == want, "axis %d: pi%d = %.17g, want exactly %.17g", a + 1, i + 1,
                          dbl(x.pi[i]), dbl(want));
                if (i != a) cr_expect(cln::zerop(x.pi[i]), "axis %d: pi%d not exactly 0", a + 1, i + 1);
            }
    }
}

// (5) For constant Omega: q(t) = q0 (x) (sin(|w| t/2) w/|w|, cos(|w| t/2)).
Test(reference, attitude_closed_form_constant_omega)
{
    const sok3::scene s = load("paper_s4");
    const ex q0[4] = {numeric(1, 2), numeric(-1, 2), numeric(1, 2), numeric(1, 2)};
    const ex axes[3][3] = {{numeric(3, 2), 0, 0}, {0, 2, 0}, {0, 0, numeric(-1, 3)}};
    const std::vector<cl_RA> times = {1, cl_RA(15) / 2, 30};
    for (int a = 0; a < 3; ++a) {
        const std::vector<sok3ref::state> xs = sok3ref::integrate(s.inertia, s.gains, axes[a], q0, times, 40);
        cl_F w[3], q0f[4];
        for (int i = 0; i < 3; ++i) w[i] = sok3ref::to_float(axes[a][i] / s.inertia[i], 60, "w");
        for (int j = 0; j < 4; ++j) q0f[j] = sok3ref::to_float(q0[j], 60, "q0");
        const cl_F wn = cln::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        for (std::size_t k = 0; k < times.size(); ++k) {
            const cl_F half = cln::scale_float(wn * cln::cl_float(times[k], wn), -1);
            const cl_F sn = cln::sin(half), cs = cln::cos(half);
            cl_F v[3];
            for (int i = 0; i < 3; ++i) v[i] = sn * w[i] / wn;
            // (u, u4) (x) (v, v4) = (u4 v + v4 u + u x v, u4 v4 - u.v)
            const cl_F *u = q0f;
            const cl_F want[4] = {
                u[3] * v[0] + cs * u[0] + (u[1] * v[2] - u[2] * v[1]),
                u[3] * v[1] + cs * u[1] + (u[2] * v[0] - u[0] * v[2]),
                u[3] * v[2] + cs * u[2] + (u[0] * v[1] - u[1] * v[0]),
                u[3] * cs - (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]),
            };
            const double e = max_diff(xs[k].q, want, 4);
            cr_expect(e < 1e-35, "axis %d, t = %g: |q - q_exact| = %.3g", a + 1, dbl(cln::cl_float(times[k], wn)), e);
        }
    }
}

// MATH 1c, Fig. 6: the kinematics integrated over one period of Pi from the identity, mapped to
// the MRP shadow set (s = q/(1 - q4), -s/|s|^2 when |s| > 1), give the paper's point B,
// s = (0, -0.085, -0.337), phi = 4 arccot |s| = 4.944.
Test(reference, paper_fig6_point_b)
{
    const sok3::scene s = load("paper_s4");
    const cl_F period = sok3ref::elliptic_period(s.inertia, s.gains, s.pi0[1], s.pi0[2], 40);
    const sok3ref::state x = sok3ref::integrate(s.inertia, s.gains, s.pi0, s.attitude0, {cln::rational(period)}, 40)[0];
    double m[3], n2 = 0;
    for (int i = 0; i < 3; ++i) {
        m[i] = dbl(x.q[i]) / (1 - dbl(x.q[3]));
        n2 += m[i] * m[i];
    }
    if (n2 > 1) {
        for (double &v : m) v = -v / n2;
        n2 = 1 / n2;
    }
    const double phi = 4 * std::atan(1 / std::sqrt(n2));
    cr_expect(std::fabs(m[0]) < 5e-4 && std::fabs(m[1] + 0.085) < 5e-4 && std::fabs(m[2] + 0.337) < 5e-4,
              "s = (%.4f, %.4f, %.4f)", m[0], m[1], m[2]);
    cr_expect(std::fabs(phi - 4.944) < 5e-4, "phi = %.4f", phi);
}

// (6) One period of the closed form brings Pi back to Pi0 (Taylor and elliptic), half of it not.
Test(reference, elliptic_period)
{
    const sok3::scene s = load("paper_s4"), f = load("free_body");
    struct item {
        const ex *inertia, *gains;
        ex pi0[3];
        const char *what;
    };
    const ex g2[3] = {0, 2, 5};
    const item items[] = {
        {s.inertia, s.gains, {s.pi0[0], s.pi0[1], s.pi0[2]}, "paper_s4"},
        {f.inertia, f.gains, {f.pi0[0], f.pi0[1], f.pi0[2]}, "free_body"},
        {s.inertia, s.gains, {0, 1, 2}, "m2 > 1"},
        {s.inertia, g2, {0, numeric(3, 2), numeric(-1, 2)}, "b = (+,+,-)"},
    };
    const ex q0[4] = {0, 0, 0, 1};
    for (const item &it : items) {
        const cl_F period = sok3ref::elliptic_period(it.inertia, it.gains, it.pi0[1], it.pi0[2], 50);
        const cl_RA tp = cln::rational(period), th = tp / 2;
        cl_F p0[3];
        for (int i = 0; i < 3; ++i) p0[i] = sok3ref::to_float(it.pi0[i], 40, "pi0");
        const std::vector<sok3ref::state> xs = sok3ref::integrate(it.inertia, it.gains, it.pi0, q0, {th, tp}, 40);
        const double e = max_diff(xs[1].pi, p0, 3);
        cr_expect(e < 1e-30, "%s: T = %.17g: |Pi(T) - Pi0| = %.3g (Taylor)", it.what, dbl(period), e);
        const double eh = max_diff(xs[0].pi, p0, 3);
        cr_expect(eh > 1e-2, "%s: Pi(T/2) = Pi0 already (%.3g): T is not the least period", it.what, eh);
        const std::array<cl_F, 3> pe = sok3ref::elliptic_pi(it.inertia, it.gains, it.pi0[1], it.pi0[2], tp, 40);
        const double ee = max_diff(pe.data(), p0, 3);
        cr_expect(ee < 1e-30, "%s: |Pi(T) - Pi0| = %.3g (elliptic)", it.what, ee);
    }
}

// The Jacobi functions: K against GiNaC's EllipticK, the identities, and the derivative
// sn' = cn dn (central differences at 80 digits) for every branch of m.
Test(reference, jacobi_functions)
{
    const long d = 80;
    const auto fl = [&](const ex &x) { return sok3ref::to_float(x, d, "x"); };
    for (const ex &m : {ex(numeric(1, 2)), ex(numeric(1, 10)), ex(numeric(999, 1000))}) {
        const cl_F k = sok3ref::elliptic_k(fl(m));
        GiNaC::Digits = 90;
        const cl_F want = fl(GiNaC::EllipticK(GiNaC::sqrt(m).evalf()).evalf());  // modulus k = sqrt(m)
        GiNaC::Digits = 17;
        cr_expect(mag(k - want) < 1e-75, "K(%g) = %.17g, GiNaC %.17g", dbl(fl(m)), dbl(k), dbl(want));
    }
    // K(m) for m < 0: K(-1) = K(1/2)/sqrt(2) (A&S 17.4.17), and sn(K|m) = 1 below.
    {
        const cl_F k = sok3ref::elliptic_k(fl(-1));
        const cl_F want = sok3ref::elliptic_k(fl(numeric(1, 2))) / cln::sqrt(fl(2));
        cr_expect(mag(k - want) < 1e-75, "K(-1)");
    }
    const cl_F h = fl(numeric(1, 10)) * cln::cl_float(cl_RA(1) / cln::expt_pos(cl_I(10), 24), fl(1));
    for (const ex &m : {ex(-3), ex(numeric(-1, 7)), ex(0), ex(numeric(3, 10)), ex(numeric(9999, 10000)), ex(1),
                        ex(numeric(5, 2))}) {
        const cl_F mf = fl(m);
        if (mf < cln::cl_float(1, mf)) {
            const cl_F kk = sok3ref::elliptic_k(mf);
            const std::array<cl_F, 3> j = sok3ref::jacobi_sncndn(kk, mf);
            const cl_F one = cln::cl_float(1, mf);
            cr_expect(mag(j[0] - one) < 1e-70 && mag(j[1]) < 1e-70 && mag(j[2] - cln::sqrt(one - mf)) < 1e-70,
                      "m = %g: sn(K) = %.17g, cn(K) = %.3g, dn(K) = %.17g", dbl(mf), dbl(j[0]), dbl(j[1]), dbl(j[2]));
        }
        for (const ex &u : {ex(numeric(7, 10)), ex(numeric(-53, 10)), ex(41)}) {
            const cl_F uf = fl(u);
            const std::array<cl_F, 3> j = sok3ref::jacobi_sncndn(uf, mf);
            const cl_F one = fl(1);
            cr_expect(mag(j[0] * j[0] + j[1] * j[1] - one) < 1e-75, "m = %g, u = %g: sn^2 + cn^2 - 1", dbl(mf), dbl(uf));
            cr_expect(mag(j[2] * j[2] + mf * j[0] * j[0] - one) < 1e-75, "m = %g, u = %g: dn^2 + m sn^2 - 1", dbl(mf), dbl(uf));
            const std::array<cl_F, 3> jp = sok3ref::jacobi_sncndn(uf + h, mf), jm = sok3ref::jacobi_sncndn(uf - h, mf);
            const cl_F two_h = cln::scale_float(h, 1);
            const double e0 = mag((jp[0] - jm[0]) / two_h - j[1] * j[2]);
            const double e1 = mag((jp[1] - jm[1]) / two_h + j[0] * j[2]);
            const double e2 = mag((jp[2] - jm[2]) / two_h + mf * j[0] * j[1]);
            cr_expect(e0 < 1e-40 && e1 < 1e-40 && e2 < 1e-40,
                      "m = %g, u = %g: derivative errors %.3g %.3g %.3g", dbl(mf), dbl(uf), e0, e1, e2);
        }
    }
}

// (7) Bad input.
Test(reference, bad_input_throws)
{
    const sok3::scene s = load("paper_s4");
    const ex *I = s.inertia, *G = s.gains, *P = s.pi0, *Q = s.attitude0;
    auto throws_invalid = [](auto f) {
        try {
            f();
        } catch (const std::invalid_argument &) {
            return true;
        } catch (...) {
            return false;
        }
        return false;
    };
    using v = std::vector<cl_RA>;
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, P, Q, v{1, 1}, 40); }), "repeated time");
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, P, Q, v{2, 1}, 40); }), "decreasing times");
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, P, Q, v{-1, 1}, 40); }), "negative time");
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, P, Q, v{1}, 5); }), "digits 5");
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, P, Q, v{1}, 1000); }), "digits 1000");
    const GiNaC::symbol x("x");
    const ex sym[3] = {x, 1, 1};
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, sym, Q, v{1}, 40); }), "symbolic pi0");
    const ex cplx[3] = {0, GiNaC::I, 1};
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, cplx, Q, v{1}, 40); }), "complex pi0");
    const ex bad_i[3] = {1, 0, numeric(2, 5)};
    cr_expect(throws_invalid([&] { sok3ref::integrate(bad_i, G, P, Q, v{1}, 40); }), "I2 = 0");
    const ex bad_q[4] = {0, 0, 1, 1};
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, G, P, bad_q, v{1}, 40); }), "|q0| != 1");
    const ex bad_g[3] = {GiNaC::sqrt(ex(-1)), 0, 0};
    cr_expect(throws_invalid([&] { sok3ref::integrate(I, bad_g, P, Q, v{1}, 40); }), "complex gain");

    // The closed form: separatrix (b2 g^2 = b3 d^2: g/d = sqrt(8/7) for the paper's gains),
    // unbounded orbit (all b > 0), no period for an equilibrium, digits.
    cr_expect(throws_invalid([&] { sok3ref::elliptic_pi(I, G, 1, GiNaC::sqrt(ex(numeric(8, 7))), 1, 40); }),
              "separatrix");
    cr_expect(throws_invalid([&] { sok3ref::elliptic_period(I, G, 1, GiNaC::sqrt(ex(numeric(8, 7))), 40); }),
              "separatrix period");
    // The same separatrix as a point of MATH 1d's plane Pi3 = sqrt(eb3 a3 / a2) Pi2, |Pi| = 2.
    const ex alpha_s = GiNaC::atan(GiNaC::sqrt(ex(numeric(8, 7))));
    cr_expect(throws_invalid([&] { sok3ref::elliptic_pi(I, G, 2 * GiNaC::cos(alpha_s), 2 * GiNaC::sin(alpha_s), 1, 40); }),
              "separatrix (alpha_s)");
    const ex up[3] = {0, 2, -1};  // b = (+, +, +)
    cr_expect(throws_invalid([&] { sok3ref::elliptic_pi(I, up, 1, 1, 1, 40); }), "unbounded");
    cr_expect(throws_invalid([&] { sok3ref::elliptic_period(I, G, 2, 0, 40); }), "equilibrium period");
    cr_expect(throws_invalid([&] { sok3ref::elliptic_pi(I, G, 1, 1, 1, 3); }), "elliptic digits");
    cr_expect(throws_invalid([&] { sok3ref::elliptic_k(cln::cl_float(1, cln::float_format(40))); }), "K(1)");
    const ex not_form[3] = {numeric(1, 10), 1, 1};
    cr_expect(!sok3ref::has_elliptic_form(not_form), "pi0 = (1/10, 1, 1) accepted");
    cr_expect(sok3ref::has_elliptic_form(P), "paper_s4 pi0 refused");
    const std::array<cl_F, 3> eq = sok3ref::elliptic_pi(I, G, 2, 0, 5, 40);
    cr_expect(cln::zerop(eq[0]) && eq[1] == cln::cl_float(2, eq[1]) && cln::zerop(eq[2]), "equilibrium (0, 2, 0) moved");

    // A solution that blows up in finite time (b all positive) is an integration failure.
    const ex up_pi[3] = {0, 1, 1};
    bool runtime = false;
    try {
        sok3ref::integrate(I, up, up_pi, Q, v{100}, 40);
    } catch (const std::runtime_error &) {
        runtime = true;
    } catch (...) {
    }
    cr_expect(runtime, "blow-up not reported as std::runtime_error");
}
