// sok3ref: Jacobi elliptic functions and the closed-form Pi(t) (see elliptic.hpp).
#include "digits.hpp"
#include "elliptic.hpp"

#include "taylor.hpp"

#include <cln/integer.h>
#include <cln/lfloat.h>
#include <cln/real.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace sok3ref {

namespace {

using cln::cl_F;
using cln::cl_I;
using cln::cl_RA;

using sok3::digits_guard;

cl_F one_like(const cl_F &x) { return cln::cl_float(1, x); }

// arcsin x for |x| < 1.
cl_F arcsin(const cl_F &x)
{
    const cl_F c = cln::sqrt(one_like(x) - x * x);
    return cln::atan(cln::cl_R(c), x);
}

struct agm_table {
    std::vector<cl_F> a, c;  // a_0 = 1, c_0 = sqrt(m); a_n, c_n of the descending Landen sequence
};

// 0 < m < 1, m1 = 1 - m (passed separately: it is computed without cancellation by the callers
// when m is near 1): iterate until c_n <= eps a_n (at least once).
agm_table agm(const cl_F &m, const cl_F &m1)
{
    const cl_F one = one_like(m);
    const cl_F eps = cln::float_epsilon(cln::float_format(m));
    agm_table t;
    t.a.push_back(one);
    t.c.push_back(cln::sqrt(m));
    cl_F b = cln::sqrt(m1);
    for (int n = 0; n < 64; ++n) {
        const cl_F &an = t.a.back();
        const cl_F a1 = cln::scale_float(an + b, -1);
        const cl_F c1 = t.c.back() * t.c.back() / cln::scale_float(a1, 2);
        b = cln::sqrt(an * b);
        t.a.push_back(a1);
        t.c.push_back(c1);
        if (c1 <= eps * a1) return t;
    }
    throw std::runtime_error("sok3ref: the AGM did not converge");
}

cl_F k01(const cl_F &m, const cl_F &m1)  // 0 <= m < 1, m1 = 1 - m
{
    if (cln::zerop(m)) return cln::scale_float(cln::pi(m), -1);
    return cln::pi(m) / cln::scale_float(agm(m, m1).a.back(), 1);
}

// 0 <= m < 1, m1 = 1 - m.
std::array<cl_F, 3> sncndn01(const cl_F &u, const cl_F &m, const cl_F &m1)
{
    if (cln::zerop(m)) return {cln::sin(u), cln::cos(u), one_like(u)};
    const agm_table t = agm(m, m1);
    const std::size_t n = t.a.size() - 1;  // >= 1
    const cl_F k = cln::pi(m) / cln::scale_float(t.a[n], 1);
    // Reduce modulo the real period 4K: sn, cn, dn are all 4K-periodic.
    const cl_F p = cln::scale_float(k, 2);
    const cl_F ur = u - cln::cl_float(cln::round1(u / p), u) * p;
    cl_F phi = cln::scale_float(t.a[n] * ur, static_cast<sintC>(n));  // 2^N a_N u
    for (std::size_t j = n; j >= 1; --j)
        phi = cln::scale_float(phi + arcsin(t.c[j] / t.a[j] * cln::sin(phi)), -1);
    const cl_F s = cln::sin(phi), c = cln::cos(phi);
    // dn = sqrt(cn^2 + (1 - m) sn^2): a sum of squares, no cancellation even for m near 1, and
    // unlike A&S 16.4.4's cos(phi0)/cos(phi1 - phi0) no 0/0 at the odd multiples of K.
    return {s, c, cln::sqrt(c * c + m1 * s * s)};
}

// sign of x (exactly for rationals), 0 when |x| <= 10^-digits * scale.
int sign_of(const GiNaC::ex &x, const GiNaC::ex &scale, long digits)
{
    const cl_F v = to_float(x, digits, "value");
    if (GiNaC::is_a<GiNaC::numeric>(x) && GiNaC::ex_to<GiNaC::numeric>(x).is_rational())
        return cln::zerop(v) ? 0 : (cln::minusp(v) ? -1 : 1);
    const cl_F s = cln::abs(to_float(scale, digits, "scale"));
    const cl_F tol = s * cln::cl_float(cl_RA(1) / cln::expt_pos(cl_I(10), static_cast<unsigned long>(digits)), v);
    if (cln::abs(v) <= tol) return 0;
    return cln::minusp(v) ? -1 : 1;
}

void check_digits(long digits)
{
    if (digits < min_digits || digits > max_digits)
        throw std::invalid_argument("sok3ref: digits must be in [" + std::to_string(min_digits) +
                                    ", " + std::to_string(max_digits) + "], got " +
                                    std::to_string(digits));
}

std::array<cl_F, 3> evaluate(const elliptic_orbit &o, const cl_RA &t, long digits)
{
    const cln::float_format_t out = cln::float_format(static_cast<uintE>(digits));
    if (o.axis == 0) {
        const cl_F z = cln::cl_float(0, o.d);
        return {cln::cl_float(z, out), cln::cl_float(o.d, out), cln::cl_float(o.g, out)};
    }
    const cl_F u = o.lam * cln::cl_float(t, o.lam);
    const std::array<cl_F, 3> j = jacobi_sncndn(u, o.m);
    const cl_F p1 = o.al * j[0];
    const cl_F p2 = o.axis == 2 ? o.d * j[2] : o.d * j[1];
    const cl_F p3 = o.axis == 2 ? o.g * j[1] : o.g * j[2];
    return {cln::cl_float(p1, out), cln::cl_float(p2, out), cln::cl_float(p3, out)};
}

}  // namespace

std::array<cl_F, 3> jacobi_sncndn(const cl_F &u0, const cl_F &m0)
{
    // Work at the lower precision of the two.
    const cl_F u = cln::cl_float(u0, cln::float_format(u0) < cln::float_format(m0) ? u0 : m0);
    const cl_F m = cln::cl_float(m0, u);
    const cl_F one = one_like(m);
    if (cln::minusp(m)) {
        const cl_F s1 = cln::sqrt(one - m);
        const cl_F mu = -m / (one - m);
        const std::array<cl_F, 3> r = sncndn01(u * s1, mu, one / (one - m));
        return {r[0] / (r[2] * s1), r[1] / r[2], one / r[2]};
    }
    if (m < one) return sncndn01(u, m, one - m);
    if (m == one) {
        const cl_F e = cln::exp(u), ei = one / e;
        const cl_F sech = cln::scale_float(one / (e + ei), 1);
        return {(e - ei) / (e + ei), sech, sech};
    }
    const cl_F k = cln::sqrt(m);
    const std::array<cl_F, 3> r = sncndn01(u * k, one / m, (m - one) / m);
    return {r[0] / k, r[2], r[1]};
}

cl_F elliptic_k(const cl_F &m)
{
    const cl_F one = one_like(m);
    if (cln::minusp(m)) return k01(-m / (one - m), one / (one - m)) / cln::sqrt(one - m);
    if (m < one) return k01(m, one - m);
    throw std::invalid_argument("sok3ref: K(m) needs m < 1");
}

elliptic_orbit elliptic_orbit_of(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                                 const GiNaC::ex &d, const GiNaC::ex &g, long digits)
{
    check_digits(digits);
    const long wd = digits + guard_digits;
    static const char *const in[3] = {"I1", "I2", "I3"};
    for (int i = 0; i < 3; ++i) {
        if (!cln::plusp(to_float(inertia[i], wd, in[i])))
            throw std::invalid_argument(std::string("sok3ref: ") + in[i] + " must be > 0");
        (void)to_float(gains[i], wd, "gain");
    }
    GiNaC::ex b[3];
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        b[i] = (1 - gains[i]) * (1 / inertia[k] - 1 / inertia[j]);
    }
    elliptic_orbit o;
    o.d = to_float(d, wd, "d");
    o.g = to_float(g, wd, "g");
    const int sd = sign_of(d, 1, wd), sg = sign_of(g, 1, wd);
    int sb[3];
    for (int i = 0; i < 3; ++i) {
        const GiNaC::ex scale = (1 - gains[i]) * (1 / inertia[0] + 1 / inertia[1] + 1 / inertia[2]);
        sb[i] = sign_of(b[i], scale, wd);
    }
    if (sd == 0 || sg == 0 || sb[0] == 0) {
        o.axis = 0;  // Pi_dot(0) = 0: an equilibrium
        return o;
    }
    const bool about2 = sb[0] * sb[2] < 0;  // lam = d sqrt(-b1 b3) is real
    const bool about3 = sb[0] * sb[1] < 0;  // lam = g sqrt(-b1 b2) is real
    if (about2 && about3) {
        // m2 = b2 g^2 / (b3 d^2) > 0 and m3 = 1 / m2: decide m2 < 1, = 1, > 1.
        const GiNaC::ex diff = b[1] * g * g - b[2] * d * d;
        const GiNaC::ex scale = GiNaC::abs(b[1]) * g * g + GiNaC::abs(b[2]) * d * d;
        const int s = sign_of(diff, scale, wd);
        if (s == 0)
            throw std::invalid_argument(
                "sok3ref: Pi0 lies on the separatrix (m = 1): the orbit is heteroclinic, not periodic");
        o.axis = s * sb[2] < 0 ? 2 : 3;
    } else if (about2) {
        o.axis = 2;  // m2 <= 0
    } else if (about3) {
        o.axis = 3;  // m3 <= 0
    } else {
        throw std::invalid_argument(
            "sok3ref: the orbit through Pi0 is unbounded (b1 b2 >= 0 and b1 b3 >= 0): no real "
            "Jacobi-elliptic form");
    }
    cl_F bf[3];
    for (int i = 0; i < 3; ++i) bf[i] = to_float(b[i], wd, "b");
    if (o.axis == 2) {
        o.lam = o.d * cln::sqrt(-bf[0] * bf[2]);
        o.m = bf[1] * o.g * o.g / (bf[2] * o.d * o.d);
    } else {
        o.lam = o.g * cln::sqrt(-bf[0] * bf[1]);
        o.m = bf[2] * o.d * o.d / (bf[1] * o.g * o.g);
    }
    o.al = bf[0] * o.d * o.g / o.lam;
    return o;
}

std::array<cl_F, 3> elliptic_pi(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                                const GiNaC::ex &d, const GiNaC::ex &g, const cl_RA &t,
                                long digits)
{
    return evaluate(elliptic_orbit_of(inertia, gains, d, g, digits), t, digits);
}

std::vector<std::array<cl_F, 3>> elliptic_pi(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                                             const GiNaC::ex &d, const GiNaC::ex &g,
                                             const std::vector<cl_RA> &times, long digits)
{
    const elliptic_orbit o = elliptic_orbit_of(inertia, gains, d, g, digits);
    std::vector<std::array<cl_F, 3>> out;
    out.reserve(times.size());
    for (const cl_RA &t : times) out.push_back(evaluate(o, t, digits));
    return out;
}

cl_F elliptic_period(const GiNaC::ex inertia[3], const GiNaC::ex gains[3], const GiNaC::ex &d,
                     const GiNaC::ex &g, long digits)
{
    const elliptic_orbit o = elliptic_orbit_of(inertia, gains, d, g, digits);
    if (o.axis == 0) throw std::invalid_argument("sok3ref: Pi0 is an equilibrium: no period");
    const cl_F t = cln::scale_float(elliptic_k(o.m), 2) / cln::abs(o.lam);
    return cln::cl_float(t, cln::float_format(static_cast<uintE>(digits)));
}

bool has_elliptic_form(const GiNaC::ex pi0[3], long digits)
{
    check_digits(digits);
    return sign_of(pi0[0], 1, digits + guard_digits) == 0;
}

}  // namespace sok3ref
