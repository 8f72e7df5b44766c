// sok3/elliptic.h in double, long double and binary128 against the CLN reference at 70 digits
// (reference/elliptic.hpp: jacobi_sncndn, elliptic_k, which take m: m = 1 - mc is formed exactly
// from the exact mc of each point) and the closed forms of DLMF 19.20 (MATH.md 2a).
//
// Errors are in units of the type's u = eps/2. A Jacobi value f(u) is measured against its own
// size and its sensitivity to the argument:
//   e(f) = |f - f_ref| / (u (|f_ref| + |u_arg f'_ref|)),
// the error of f evaluated at an argument within e u relative of the given one (the reduction
// modulo the computed 4K makes such an error grow with |u_arg|, and nothing better is possible
// without K exact); so dn is measured relative to dn where dn ~ sqrt(mc) is small. One line per
// type on stderr ("[elliptic] ...") gives the worst errors.
#include <criterion/criterion.h>

#include <cln/float.h>
#include <cln/float_io.h>
#include <cln/integer.h>
#include <cln/rational.h>
#include <cln/real.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <quadmath.h>

#include "elliptic.hpp"
#include "from_cln.hpp"
#include "rng.h"

extern "C" {
#include "sok3/sok3.h"
}

namespace {

typedef sok3_float128 quad;
using cln::cl_F;
using cln::cl_I;
using cln::cl_RA;

// The reference's working precision: far beyond binary128, and enough that 1 - m loses nothing at
// mc = 1e-15 (m is exact to 70 digits, so mc = 1 - m to 55).
const cln::float_format_t fmt = cln::float_format(70);

// The API of one type.
template <class R> struct api;
#define SOK3_TEST_API(R, S, NAME, EPS, MAX, TRUE_MIN, SIN, COS, SQRT, TANH, COSH, FMOD)            \
    template <> struct api<R> {                                                                     \
        static const char *name() { return NAME; }                                                  \
        static R u() { return (EPS) / 2; }                                                          \
        static R max() { return MAX; }                                                              \
        static R denorm_min() { return TRUE_MIN; }                                                  \
        static void jacobi(R x, R mc, R *s, R *c, R *d) { sok3_jacobi##S(x, mc, s, c, d); }       \
        typedef sok3_jacobi_par##S par;                                                             \
        static void par_init(par *jp, R mc) { sok3_jacobi_par_init##S(jp, mc); }                    \
        static void jacobi_at(R x, const par *jp, R *s, R *c, R *d) { sok3_jacobi_at##S(x, jp, s, c, d); } \
        static R k(R mc) { return sok3_ellipk##S(mc); }                                             \
        static R f(R phi, R mc) { return sok3_ellipf##S(phi, mc); }                                 \
        static R rf(R x, R y, R z) { return sok3_carlson_rf##S(x, y, z); }                          \
        static R sin(R x) { return SIN(x); }                                                        \
        static R cos(R x) { return COS(x); }                                                        \
        static R sqrt(R x) { return SQRT(x); }                                                      \
        static R tanh(R x) { return TANH(x); }                                                      \
        static R cosh(R x) { return COSH(x); }                                                      \
        static R fmod(R x, R y) { return FMOD(x, y); }                                              \
    };
SOK3_TEST_API(double, , "double", DBL_EPSILON, DBL_MAX, DBL_TRUE_MIN, std::sin, std::cos, std::sqrt, std::tanh, std::cosh, std::fmod)
SOK3_TEST_API(long double, _l, "long double", LDBL_EPSILON, LDBL_MAX, LDBL_TRUE_MIN, sinl, cosl, sqrtl, tanhl, coshl, fmodl)
SOK3_TEST_API(quad, _q, "binary128", (quad)std::ldexp(1.0, -112), ldexpq(2 - ldexpq(1, -112), 16383), ldexpq(1, -16494), sinq, cosq, sqrtq, tanhq, coshq, fmodq)

template <class R> bool isnan_(R x) { return x != x; }
template <class R> bool isinf_(R x) { return x - x != 0 && x == x; }

// x exactly, from its hexadecimal form ("%a": exact in every type).
template <class R> cl_RA exact(R x)
{
    char buf[128];
    if constexpr (std::is_same<R, quad>::value) quadmath_snprintf(buf, sizeof buf, "%Qa", x);
    else if constexpr (std::is_same<R, long double>::value) std::snprintf(buf, sizeof buf, "%La", x);
    else std::snprintf(buf, sizeof buf, "%a", x);
    const char *p = buf;
    const bool neg = *p == '-';
    if (neg || *p == '+') ++p;
    cr_assert(p[0] == '0' && (p[1] == 'x' || p[1] == 'X'), "exact: unexpected %s", buf);
    p += 2;
    cl_I mant = 0;
    long frac = 0;
    bool point = false;
    for (; *p && *p != 'p' && *p != 'P'; ++p) {
        if (*p == '.') {
            point = true;
            continue;
        }
        const int d = *p <= '9' ? *p - '0' : (*p | 0x20) - 'a' + 10;
        mant = mant * 16 + d;
        if (point) ++frac;
    }
    const long e2 = (*p ? std::strtol(p + 1, nullptr, 10) : 0) - 4 * frac;
    cl_RA v = e2 >= 0 ? cl_RA(cln::ash(mant, e2)) : cl_RA(mant) / cl_RA(cln::ash(cl_I(1), -e2));
    return neg ? -v : v;
}

template <class R> cl_F big(R x) { return cln::cl_float(exact(x), fmt); }
cl_F big(const cl_RA &x) { return cln::cl_float(x, fmt); }

double dbl(const cl_F &x) { return cln::double_approx(x); }

// |value - ref| / (u scale), in units of u; infinite for a NaN value.
template <class R> double err_u(R value, const cl_F &ref, const cl_F &scale)
{
    if (isnan_(value)) return INFINITY;
    const cl_F d = cln::abs(big(value) - ref);
    if (cln::zerop(scale)) return cln::zerop(d) ? 0 : INFINITY; /* sn(0) = 0 */
    return dbl(d / scale) / (double)api<R>::u();
}

// 10^-e (expt_pos needs e > 0)
cl_F pow10(int e) { return e == 0 ? big(cl_RA(1)) : big(cl_RA(1) / cl_RA(cln::expt_pos(cl_I(10), (unsigned long)e))); }

// The worst errors of one type.
struct worst {
    double sn = 0, cn = 0, dn = 0;  // e(f), |u| <= 8K (mc = 0: |u| <= 20)
    double far = 0;                 // max e(f) over sn, cn, dn at |u| ~ 1e3 K .. 1e6 K
    double dn_rel = 0;              // |dn - dn_ref| / (u dn_ref), |u| <= K
    double squares = 0;             // |sn^2 + cn^2 - 1|, |dn^2 + m sn^2 - 1| / u (exact in CLN)
    double dn_squares = 0;          // |dn^2 - cn^2 - mc sn^2| / (u dn^2)
    double k = 0;                   // |K - K_ref| / (u K_ref)
    double sep_dn = 0;              // e(dn) at mc = 1e-12 near K, 3K, -K
    double sep_dn_rel = 0;          // |dn - dn_ref| / (u dn_ref) there
    double naive = 0;               // e(dn) of sqrt(1 - m sn^2) with m = 1 - mc rounded, there
    double f_sn = 0;                // e(sn(F(phi))) against sin(phi), cos(phi) (see f_inverts)
    double f_k = 0;                 // |F(pi/2) - K - (phi - pi/2)/k'| / (u K)
    double rf = 0;                  // R_F against DLMF 19.20
};

// The bounds asserted (in u): the worst measured, with margin (MATH.md 2a lists the measured).
// F(pi/2) = 2K - F(pi - phi) for phi just above pi/2: twice K's error.
constexpr double jacobi_bound = 16, identity_bound = 8, dn_identity_bound = 16, k_bound = 8, f_bound = 16,
                 fk_bound = 24, rf_bound = 8;

// One Jacobi point: e(sn), e(cn), e(dn) and the identities, into w.
template <class R> void jacobi_point(R x, R mc, const cl_F &m, bool far, worst &w, double dn_rel_up_to_k = -1)
{
    R s, c, d;
    api<R>::jacobi(x, mc, &s, &c, &d);
    const cl_F xu = big(x);
    const std::array<cl_F, 3> r = sok3ref::jacobi_sncndn(xu, m);
    const cl_F ax = cln::abs(xu);
    const double es = err_u(s, r[0], cln::abs(r[0]) + ax * cln::abs(r[1] * r[2]));
    const double ec = err_u(c, r[1], cln::abs(r[1]) + ax * cln::abs(r[0] * r[2]));
    const double ed = err_u(d, r[2], cln::abs(r[2]) + ax * cln::abs(m * r[0] * r[1]));
    cr_expect(es <= jacobi_bound && ec <= jacobi_bound && ed <= jacobi_bound,
              "%s: jacobi(u = %.17g, mc = %.6g): errors sn %.3g, cn %.3g, dn %.3g u", api<R>::name(), (double)x,
              (double)mc, es, ec, ed);
    if (far) {
        w.far = std::max(w.far, std::max(es, std::max(ec, ed)));
    } else {
        w.sn = std::max(w.sn, es);
        w.cn = std::max(w.cn, ec);
        w.dn = std::max(w.dn, ed);
    }
    if (dn_rel_up_to_k >= 0 && ax <= big(dn_rel_up_to_k))
        w.dn_rel = std::max(w.dn_rel, err_u(d, r[2], cln::abs(r[2])));
    // the identities, exactly in CLN from the values returned
    const cl_F bs = big(s), bc = big(c), bd = big(d), one = big(cl_RA(1));
    const cl_F mcb = big(mc);
    const double i1 = dbl(cln::abs(bs * bs + bc * bc - one)) / (double)api<R>::u();
    const double i2 = dbl(cln::abs(bd * bd + m * bs * bs - one)) / (double)api<R>::u();
    const double i3 = dbl(cln::abs(bd * bd - bc * bc - mcb * bs * bs) / (bd * bd)) / (double)api<R>::u();
    cr_expect(i1 <= identity_bound && i2 <= identity_bound && i3 <= dn_identity_bound,
              "%s: jacobi(u = %.17g, mc = %.6g): identities off by %.3g, %.3g, %.3g u", api<R>::name(), (double)x,
              (double)mc, i1, i2, i3);
    w.squares = std::max(w.squares, std::max(i1, i2));
    w.dn_squares = std::max(w.dn_squares, i3);
}

// sn, cn, dn over mc = 1, 10^-1, ..., 10^-15, seeded log-uniform mc in [1e-15, 1] and mc = 0;
// u = w K for seeded w in [-4, 8], the quarter periods, and a few |u| of 1e3 K to 1e6 K.
template <class R> void jacobi_sweep(worst &w, uint64_t seed)
{
    std::vector<cl_F> targets;
    for (int e = 0; e <= 15; ++e) targets.push_back(pow10(e));
    for (int i = 0; i < 12; ++i) targets.push_back(big(std::pow(10.0, -15 * sok3_rng_uniform(&seed, 0, 1))));
    for (const cl_F &target : targets) {
        const R mc = from_cln<R>(target);
        const cl_F m = big(cl_RA(1) - exact(mc));
        const cl_F kref = sok3ref::elliptic_k(m);
        const double kerr = err_u(api<R>::k(mc), kref, kref);
        cr_expect(kerr <= k_bound, "%s: K(mc = %.6g) off by %.3g u", api<R>::name(), (double)mc, kerr);
        w.k = std::max(w.k, kerr);
        std::vector<double> ws = {0, 0.25, 0.5, 0.75, 1, 1.25, 1.5, 2, 2.5, 3, 3.5, 4, 5, 7, 8, -0.5, -1, -2, -3, -4};
        for (int i = 0; i < 24; ++i) ws.push_back(sok3_rng_uniform(&seed, -4, 8));
        for (double x : ws) jacobi_point<R>(from_cln<R>(big(x) * kref), mc, m, false, w, dbl(kref));
        for (double x : {1e3, -1e4, 1e6, -1e6})
            jacobi_point<R>(from_cln<R>(big(x + sok3_rng_uniform(&seed, 0, 4)) * kref), mc, m, true, w);
    }
    // mc = 0: tanh, sech, sech
    const cl_F one = big(cl_RA(1));
    for (int i = 0; i < 24; ++i) jacobi_point<R>((R)sok3_rng_uniform(&seed, -20, 20), (R)0, one, false, w);
}

// The cancellation-free claim: at mc = 1e-12, near u = K, 3K and -K where dn ~ sqrt(mc) = 1e-6,
// dn keeps its relative accuracy. The naive dn = sqrt(1 - m sn^2) with m = 1 - mc rounded in the
// type (even with this sn) is off by ~1e11 u in every type (measured 2.1e11, 7.2e10, 9.5e10 u in
// double, long double, binary128): its 1 - m carries the rounding of m, ~u, against mc = 1e-12.
template <class R> void separatrix(worst &w)
{
    const R mc = from_cln<R>(pow10(12));
    const cl_F m = big(cl_RA(1) - exact(mc));
    const cl_F kref = sok3ref::elliptic_k(m);
    const R mr = 1 - mc;
    for (double base : {1.0, 3.0, -1.0})
        for (int j = -8; j <= 8; ++j) {
            const R x = from_cln<R>(kref * big(base + j / 64.0));
            R s, c, d;
            api<R>::jacobi(x, mc, &s, &c, &d);
            const cl_F xu = big(x);
            const std::array<cl_F, 3> r = sok3ref::jacobi_sncndn(xu, m);
            const cl_F scale = cln::abs(r[2]) + cln::abs(xu) * cln::abs(m * r[0] * r[1]);
            const double ed = err_u(d, r[2], scale);
            const R naive = api<R>::sqrt(1 - mr * s * s);
            const double en = err_u(naive, r[2], scale);
            cr_expect(ed <= jacobi_bound, "%s: dn(u = %.17g, mc = 1e-12) off by %.3g u", api<R>::name(), (double)x, ed);
            w.sep_dn = std::max(w.sep_dn, ed);
            w.sep_dn_rel = std::max(w.sep_dn_rel, err_u(d, r[2], cln::abs(r[2])));
            w.naive = std::max(w.naive, en);
        }
    cr_expect(w.naive > 1e6 * jacobi_bound, "%s: the naive dn at mc = 1e-12 is only %.3g u off: the test does not "
              "tell the two apart", api<R>::name(), w.naive);
}

// F inverts sn: sn(F(phi|m)|m) = sin(phi), cn = cos(phi) for phi over several periods, measured
// like a Jacobi value at u = F (scale |sin phi| + |F| |cn dn|, plus u for the type's sin);
// F(pi/2) = K up to the rounding of pi/2 (dF/dphi = 1/k' there).
template <class R> void f_inverts(worst &w, uint64_t seed)
{
    const cl_F pi = cln::pi(fmt);
    for (double target : {1.0, 0.5, 1e-2, 1e-6, 1e-12, 1e-15, 0.0}) {
        const R mc = target == 0 ? (R)0 : from_cln<R>(big(target));
        const cl_F m = big(cl_RA(1) - exact(mc));
        for (int i = 0; i < 24; ++i) {
            const double lo = mc == 0 ? -1.5 : -3 * M_PI, hi = mc == 0 ? 1.5 : 5 * M_PI;
            const R phi = (R)sok3_rng_uniform(&seed, lo, hi);
            const R f = api<R>::f(phi, mc);
            R s, c, d;
            api<R>::jacobi(f, mc, &s, &c, &d);
            const R sp = api<R>::sin(phi), cp = api<R>::cos(phi);
            const cl_F af = cln::abs(big(f)), one = big(cl_RA(1));
            const double es = err_u(s, big(sp), cln::abs(big(sp)) + af * cln::abs(big(c) * big(d)) + one);
            const double ec = err_u(c, big(cp), cln::abs(big(cp)) + af * cln::abs(big(s) * big(d)) + one);
            cr_expect(es <= f_bound && ec <= f_bound, "%s: sn, cn(F(phi = %.17g | mc = %.6g)) off by %.3g, %.3g u",
                      api<R>::name(), (double)phi, (double)mc, es, ec);
            w.f_sn = std::max(w.f_sn, std::max(es, ec));
        }
        if (mc == 0) continue;
        const R half_pi = from_cln<R>(pi / 2);
        const cl_F kref = sok3ref::elliptic_k(m);
        const cl_F expect = kref + (big(half_pi) - pi / 2) / cln::sqrt(big(mc));
        const double ek = err_u(api<R>::f(half_pi, mc), expect, kref);
        cr_expect(ek <= fk_bound, "%s: F(pi/2 | mc = %.6g) - K off by %.3g u", api<R>::name(), (double)mc, ek);
        w.f_k = std::max(w.f_k, ek);
    }
}

// R_F against DLMF 19.20: R_F(x,x,x) = 1/sqrt(x), R_F(0,y,y) = pi/(2 sqrt(y)),
// R_F(0,1,2) = K(1/2)/sqrt(2) (= Gamma(1/4)^2 / (4 sqrt(2 pi))), R_F(x,y,y) = R_C(x,y) (DLMF
// 19.2.17, 19.2.19: arctan(sqrt((y-x)/x))/sqrt(y-x), arccosh(sqrt(x/y))/sqrt(x-y)),
// R_F(0, mc, 1) = K(m) (DLMF 19.25.1); also R_F(4x,4y,4z) = R_F(x,y,z)/2 exactly (homogeneity:
// the duplication scales exactly by powers of 4) and the symmetry in x, y, z.
template <class R> void rf_values(worst &w, uint64_t seed)
{
    auto check = [&](R x, R y, R z, const cl_F &ref) {
        const double e = err_u(api<R>::rf(x, y, z), ref, ref);
        cr_expect(e <= rf_bound, "%s: R_F(%.6g, %.6g, %.6g) off by %.3g u", api<R>::name(), (double)x, (double)y,
                  (double)z, e);
        w.rf = std::max(w.rf, e);
    };
    const cl_F pi = cln::pi(fmt);
    for (double v : {1.0, 0.3, 7.0, 1e-6, 1e6}) {
        const R x = (R)v;
        check(x, x, x, big(cl_RA(1)) / cln::sqrt(big(x)));
        check(0, x, x, pi / (2 * cln::sqrt(big(x))));
    }
    check(0, 1, 2, sok3ref::elliptic_k(big(cl_RA(1) / 2)) / cln::sqrt(big(cl_RA(2))));
    const double rc[][2] = {{0.25, 1}, {1e-4, 3}, {0.9, 1}, {2, 1}, {5, 0.01}, {1.1, 1}};
    for (const auto &p : rc) {
        const R x = (R)p[0], y = (R)p[1];
        const cl_F bx = big(x), by = big(y);
        const cl_F ref = x < y ? cln::atan(cln::sqrt((by - bx) / bx)) / cln::sqrt(by - bx)
                               : cln::ln((cln::sqrt(bx) + cln::sqrt(bx - by)) / cln::sqrt(by)) / cln::sqrt(bx - by);
        check(x, y, y, ref);
        check(y, x, y, ref);
    }
    for (double target : {0.5, 1e-3, 1e-10, 1e-15}) {
        const R mc = from_cln<R>(big(target));
        check(0, mc, 1, sok3ref::elliptic_k(big(cl_RA(1) - exact(mc))));
    }
    for (int i = 0; i < 16; ++i) {
        const R x = (R)sok3_rng_uniform(&seed, 0, 4), y = (R)sok3_rng_uniform(&seed, 0.01, 4),
                z = (R)sok3_rng_uniform(&seed, 0.01, 4);
        const R r = api<R>::rf(x, y, z);
        cr_expect(api<R>::rf(4 * x, 4 * y, 4 * z) == r / 2, "%s: R_F(4x, 4y, 4z) != R_F(x, y, z)/2 at (%.6g, %.6g, %.6g)",
                  api<R>::name(), (double)x, (double)y, (double)z);
        const double e = err_u(api<R>::rf(z, x, y), big(r), big(r));
        cr_expect(e <= 2 * rf_bound, "%s: R_F not symmetric at (%.6g, %.6g, %.6g): %.3g u", api<R>::name(), (double)x,
                  (double)y, (double)z, e);
    }
}

template <class R> void check_type(uint64_t seed)
{
    worst w;
    jacobi_sweep<R>(w, seed);
    separatrix<R>(w);
    f_inverts<R>(w, seed + 1);
    rf_values<R>(w, seed + 2);
    std::fprintf(stderr,
                 "[elliptic] %s: sn/cn/dn %.2f/%.2f/%.2f u (|u| <= 8K), %.2f u (|u| to 1e6 K), dn/dn %.1f u "
                 "(|u| <= K); identities %.2f u, dn^2 relative %.2f u; K %.2f u; mc = 1e-12 near K: dn %.2f u "
                 "(dn/dn %.1f u; naive sqrt(1 - m sn^2) %.2g u); F: sn(F) %.2f u, F(pi/2) %.2f u; R_F %.2f u\n",
                 api<R>::name(), w.sn, w.cn, w.dn, w.far, w.dn_rel, w.squares, w.dn_squares, w.k, w.sep_dn,
                 w.sep_dn_rel, w.naive, w.f_sn, w.f_k, w.rf);
}

// The documented limits and the NaN of an invalid argument, in one type.
template <class R> void limits()
{
    const char *t = api<R>::name();
    const R nan = (R)NAN, inf = (R)INFINITY;
    R s, c, d;
    for (R mc : {nan, (R)-0.25, (R)1.5, -inf, inf})
        for (R x : {(R)0.5, (R)3}) {
            api<R>::jacobi(x, mc, &s, &c, &d);
            cr_expect(isnan_(s) && isnan_(c) && isnan_(d), "%s: jacobi(%g, mc = %g) is not NaN", t, (double)x, (double)mc);
        }
    for (R x : {nan, inf, -inf}) {
        api<R>::jacobi(x, (R)0.5, &s, &c, &d);
        cr_expect(isnan_(s) && isnan_(c) && isnan_(d), "%s: jacobi(%g, 0.5) is not NaN", t, (double)x);
    }
    for (R x : {(R)0, (R)0.3, (R)-2, (R)30, (R)800, (R)-12000}) {
        api<R>::jacobi(x, 0, &s, &c, &d);
        cr_expect(s == api<R>::tanh(x) && c == 1 / api<R>::cosh(x) && d == c, "%s: jacobi(%g, mc = 0) is not tanh, sech",
                  t, (double)x);
        api<R>::jacobi(x, 1, &s, &c, &d);
        cr_expect(s == api<R>::sin(x) && c == api<R>::cos(x) && d == 1, "%s: jacobi(%g, mc = 1) is not sin, cos, 1", t,
                  (double)x);
    }
    // Huge and tiny arguments: bounded values that satisfy the identities, no endless loop.
    const R kc_min = (R)1e-3;
    for (R x : {(R)1e30, -api<R>::max() / 4, api<R>::denorm_min()}) {
        api<R>::jacobi(x, (R)1e-6, &s, &c, &d);
        cr_expect(s >= -1 && s <= 1 && c >= -1 && c <= 1 && d >= kc_min * (1 - 8 * api<R>::u()) &&
                      d <= 1 + 8 * api<R>::u(),
                  "%s: jacobi(%g, 1e-6) = %g, %g, %g out of range", t, (double)x, (double)s, (double)c, (double)d);
        const double e = (double)((s * s + c * c - 1) / api<R>::u());
        cr_expect(std::fabs(e) <= identity_bound, "%s: jacobi(%g, 1e-6): sn^2 + cn^2 - 1 = %g u", t, (double)x, e);
    }
    const R tiny = api<R>::denorm_min();
    for (R x : {(R)0.5, (R)37, (R)-1e4}) {
        api<R>::jacobi(x, tiny, &s, &c, &d);
        const double e1 = (double)((s * s + c * c - 1) / api<R>::u());
        cr_expect(std::fabs(e1) <= identity_bound && d > 0 && d <= 1, "%s: jacobi(%g, mc = denorm_min) = %g, %g, %g", t,
                  (double)x, (double)s, (double)c, (double)d);
    }
    cr_expect(api<R>::k(tiny) > 0 && !isinf_(api<R>::k(tiny)), "%s: K(denorm_min) is not finite", t);
    // K
    cr_expect(isinf_(api<R>::k(0)) && api<R>::k(0) > 0, "%s: K(mc = 0) is not +Inf", t);
    cr_expect(api<R>::k(1) == from_cln<R>(cln::pi(fmt)) / 2, "%s: K(mc = 1) is not pi/2", t);
    for (R mc : {nan, (R)-0.25, (R)1.5, -inf, inf}) cr_expect(isnan_(api<R>::k(mc)), "%s: K(%g) is not NaN", t, (double)mc);
    // F
    for (R mc : {nan, (R)-0.25, (R)1.5}) cr_expect(isnan_(api<R>::f((R)0.5, mc)), "%s: F(0.5 | %g) is not NaN", t, (double)mc);
    for (R phi : {nan, inf, -inf}) cr_expect(isnan_(api<R>::f(phi, (R)0.5)), "%s: F(%g | 0.5) is not NaN", t, (double)phi);
    cr_expect(api<R>::f((R)2.5, 1) == (R)2.5 && api<R>::f(0, (R)0.3) == 0, "%s: F(phi | m = 0) != phi or F(0) != 0", t);
    const R f4 = api<R>::f((R)4, 0), fm4 = api<R>::f((R)-4, 0);
    cr_expect(isinf_(f4) && f4 > 0 && isinf_(fm4) && fm4 < 0, "%s: F(+-4 | m = 1) is not +-Inf", t);
    // R_F
    cr_expect(isinf_(api<R>::rf(0, 0, 1)) && isinf_(api<R>::rf(0, 0, 0)) && isinf_(api<R>::rf(2, 0, 0)),
              "%s: R_F with two zeros is not +Inf", t);
    for (R v : {nan, (R)-1, inf})
        cr_expect(isnan_(api<R>::rf(v, 1, 1)) && isnan_(api<R>::rf(1, v, 1)) && isnan_(api<R>::rf(1, 1, v)),
                  "%s: R_F with %g is not NaN", t, (double)v);
}

// sok3_jacobi_at on sok3_jacobi_par_init(mc) against sok3_jacobi(u, mc): the same values, zeros
// of the same sign (all the bits of a value; long double's padding aside), or both NaN, over parameters from the closed forms through the separatrix to invalid ones, arguments of
// every reduction branch, huge, tiny, negative and non-finite; and its k is sok3_ellipk(mc).
template <class R> void prepared()
{
    const char *t = api<R>::name();
    const R nan = (R)NAN, inf = (R)INFINITY;
    std::vector<R> mcs = {0, 1, api<R>::denorm_min(), (R)1e-300, (R)1e-12, (R)0.5, 1 - api<R>::u(), nan, (R)-0.25, (R)1.5, inf};
    std::vector<R> us = {0, (R)-0.0, api<R>::denorm_min(), (R)0.1, (R)0.78, (R)0.8, (R)1.7, (R)-3.3, (R)7, (R)40, (R)-1e4,
                         (R)1e30, api<R>::max(), nan, inf, -inf};
    uint64_t seed = 0x5e11a0f0;
    for (int i = 0; i < 64; ++i) mcs.push_back((R)std::pow(10.0, sok3_rng_uniform(&seed, -15, 0)));
    for (int i = 0; i < 64; ++i) us.push_back((R)sok3_rng_uniform(&seed, -60, 60));
    int n = 0;
    for (R mc : mcs) {
        typename api<R>::par jp;
        api<R>::par_init(&jp, mc);
        const R k = api<R>::k(mc);
        cr_expect(jp.k == k || (isnan_(jp.k) && isnan_(k)), "%s: sok3_jacobi_par_init(%g).k != K", t, (double)mc);
        for (R u : us) {
            R s0, c0, d0, s1, c1, d1;
            api<R>::jacobi(u, mc, &s0, &c0, &d0);
            api<R>::jacobi_at(u, &jp, &s1, &c1, &d1);
            const R a[3] = {s0, c0, d0}, b[3] = {s1, c1, d1};
            for (int j = 0; j < 3; ++j)
                cr_expect((a[j] == b[j] && (a[j] != 0 || (1 / a[j] > 0) == (1 / b[j] > 0))) || (isnan_(a[j]) && isnan_(b[j])),
                          "%s: sok3_jacobi_at(%g, mc = %g) differs from sok3_jacobi in value %d", t, (double)u, (double)mc, j);
            ++n;
        }
    }
    cr_expect(n == (int)(mcs.size() * us.size()));
    // The reduction modulo 4K is exact, libm's fmod's value: sn, cn, dn at u > 0 are those at
    // fmod(u, 4K) bit for bit (below 4K nothing more is reduced), for u from one period to far
    // beyond the fma's integer quotients.
    int m = 0;
    for (int i = 0; i < 400; ++i) {
        const R mc = (R)std::pow(10.0, sok3_rng_uniform(&seed, -12, -0.01));
        const R u = (R)std::pow(10.0, sok3_rng_uniform(&seed, 0.5, i % 4 == 0 ? 30 : 7));
        R a[3], b[3];
        api<R>::jacobi(u, mc, &a[0], &a[1], &a[2]);
        api<R>::jacobi(api<R>::fmod(u, 4 * api<R>::k(mc)), mc, &b[0], &b[1], &b[2]);
        for (int j = 0; j < 3; ++j)
            cr_expect(a[j] == b[j] && (a[j] != 0 || (1 / a[j] > 0) == (1 / b[j] > 0)),
                      "%s: jacobi(%g, mc = %g) value %d differs from that at fmod(u, 4K)", t, (double)u, (double)mc, j);
        ++m;
    }
    cr_expect(m == 400);
}

}  // namespace

Test(elliptic, jacobi_at_a_prepared_parameter_gives_the_bits_of_jacobi_and_reduces_as_fmod)
{
    prepared<double>();
    prepared<long double>();
    prepared<quad>();
}

Test(elliptic, double_is_within_its_error_bounds) { check_type<double>(0x5e11a001); }

Test(elliptic, long_double_is_within_its_error_bounds) { check_type<long double>(0x5e11a002); }

Test(elliptic, binary128_is_within_its_error_bounds) { check_type<quad>(0x5e11a003); }

Test(elliptic, limits_and_invalid_arguments_give_the_documented_values)
{
    limits<double>();
    limits<long double>();
    limits<quad>();
}
