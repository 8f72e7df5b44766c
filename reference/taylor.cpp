// sok3ref: Taylor series integration of the forced Euler equations and the quaternion kinematics
// in CLN floating point (see taylor.hpp).
//
// With x(t + h) = sum_n x_n h^n, the system
//   Pi_i' = b_i Pi_j Pi_k,   qv' = 1/2 (q4 W + qv x W),   q4' = -1/2 qv.W,   W = I^-1 Pi
// gives the recurrences (n + 1) Pi_i,n+1 = b_i sum_k Pi_j,k Pi_k,n-k and the like for q: every
// product of two series is a Cauchy product, so order n + 1 costs O(n) per product and a step of
// order N costs O(N^2). Coefficients are computed one order at a time; the step ends at the next
// output time as soon as the last two terms |x_n| h^n there are below the tolerance, and
// otherwise at the largest h that keeps the last two terms of the highest order below it (the
// estimate of Jorba and Zou; the series converges geometrically inside its radius).
#include "digits.hpp"
#include "taylor.hpp"

#include <cln/integer.h>
#include <cln/lfloat.h>
#include <cln/real.h>
#include <cln/rational_io.h>
#include <cln/integer_io.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sok3ref {

namespace {

using cln::cl_F;
using cln::cl_I;
using cln::cl_RA;
using cln::float_format_t;

thread_local taylor_stats g_stats;

// Steps before the integration is declared failed (a blow-up shows up much earlier, as a
// collapse of the step size).
constexpr long k_max_steps = 1000000;

using sok3::digits_guard;

void check_digits(long digits)
{
    if (digits < min_digits || digits > max_digits)
        throw std::invalid_argument("sok3ref: digits must be in [" + std::to_string(min_digits) +
                                    ", " + std::to_string(max_digits) + "], got " +
                                    std::to_string(digits));
}

cl_F convert(const GiNaC::ex &x, float_format_t fmt, long digits, const std::string &what)
{
    GiNaC::ex v = x;
    if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_rational()) {
        try {
            digits_guard guard(digits + 10);
            v = x.evalf();
        } catch (const std::exception &e) {
            throw std::invalid_argument("sok3ref: " + what + ": cannot evaluate: " + e.what());
        }
    }
    if (!GiNaC::is_a<GiNaC::numeric>(v))
        throw std::invalid_argument("sok3ref: " + what + ": not a number");
    const GiNaC::numeric &n = GiNaC::ex_to<GiNaC::numeric>(v);
    if (!n.is_real()) throw std::invalid_argument("sok3ref: " + what + ": not a real number");
    return cln::cl_float(cln::the<cln::cl_R>(n.to_cl_N()), fmt);
}

// ln |x| as a double (-inf for 0), without overflow for any CLN exponent.
double log_abs(const cl_F &x)
{
    if (cln::zerop(x)) return -std::numeric_limits<double>::infinity();
    const sintE e = cln::float_exponent(x);
    const cl_F m = cln::scale_float(x, static_cast<sintC>(-e));  // 1/2 <= |m| < 1
    return std::log(std::fabs(cln::double_approx(m))) + static_cast<double>(e) * std::log(2.0);
}

cl_F max_abs(const cl_F *v, int n)
{
    cl_F m = cln::abs(v[0]);
    for (int i = 1; i < n; ++i) m = cln::max(m, cln::abs(v[i]));
    return m;
}

std::string show(const cl_RA &t)
{
    std::ostringstream os;
    os << t;
    return os.str();
}

class taylor_integrator {
public:
    taylor_integrator(const cl_F b[3], const cl_F inv_inertia[3], float_format_t fmt, long digits)
        : fmt_(fmt), digits_(digits)
    {
        for (int i = 0; i < 3; ++i) {
            b_[i] = b[i];
            inv_i_[i] = inv_inertia[i];
        }
        const double ln10 = std::log(10.0);
        // Per-step tolerance on the last two terms, a factor 4 below 10^-(digits+5).
        ltol_ = -static_cast<double>(digits + 5) * ln10 - std::log(4.0);
        // Highest order: about 0.6 ln(1/tol) (the cost-optimal order is 0.5 ln(1/tol); a little
        // more lets steps limited by the output spacing end there in one go).
        max_order_ = std::max(20L, static_cast<long>(std::ceil(0.6 * -ltol_)) + 5);
        const std::size_t n = static_cast<std::size_t>(max_order_) + 1;
        for (auto &v : p_) v.assign(n, zero());
        for (auto &v : w_) v.assign(n, zero());
        for (auto &v : q_) v.assign(n, zero());
        lnorm_.assign(n, 0.0);
        inv_.resize(n);
        half_inv_.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            inv_[k] = cln::cl_float(cl_RA(1) / cl_I(static_cast<long>(k) + 1), fmt_);
            half_inv_[k] = cln::cl_float(cl_RA(1) / cl_I(2 * (static_cast<long>(k) + 1)), fmt_);
        }
    }

    // Advance (x, t) to exactly t = target >= t.
    void advance(state &x, cl_RA &t, const cl_RA &target)
    {
        while (t < target) {
            if (++g_stats.steps > k_max_steps)
                throw std::runtime_error("sok3ref: more than " + std::to_string(k_max_steps) +
                                         " Taylor steps before t = " + show(target));
            const cl_RA rem = target - t;
            const cl_F hmax = cln::cl_float(rem, fmt_);
            const double lhmax = log_abs(hmax);
            const long order = coefficients(x, lhmax);
            cl_RA h_rat = rem;
            if (order < 0) {
                const long n = max_order_;
                double lh = std::numeric_limits<double>::infinity();
                for (long k = n - 1; k <= n; ++k)
                    if (std::isfinite(lnorm_[k])) lh = std::min(lh, (ltol_ - lnorm_[k]) / static_cast<double>(k));
                // The step has collapsed when it no longer moves t by 10^-digits relative.
                const double lt = std::log(std::max(1.0, cln::double_approx(t)));
                if (!(lh > lt - static_cast<double>(digits_) * std::log(10.0)))
                    throw std::runtime_error("sok3ref: the Taylor step size collapsed at t = " +
                                             std::to_string(cln::double_approx(t)) +
                                             " (the solution blows up?)");
                h_rat = dyadic_below(lh);
                if (h_rat > rem) h_rat = rem;
            }
            const long n = order < 0 ? max_order_ : order;
            g_stats.max_order = std::max(g_stats.max_order, n);
            g_stats.order_sum += n;
            const cl_F h = cln::cl_float(h_rat, fmt_);
            for (int i = 0; i < 3; ++i) x.pi[i] = horner(p_[i], n, h);
            for (int j = 0; j < 4; ++j) x.q[j] = horner(q_[j], n, h);
            t = t + h_rat;
        }
    }

private:
    cl_F zero() const { return cln::cl_float(0, fmt_); }

    static cl_F horner(const std::vector<cl_F> &c, long n, const cl_F &h)
    {
        cl_F s = c[static_cast<std::size_t>(n)];
        for (long k = n - 1; k >= 0; --k) s = s * h + c[static_cast<std::size_t>(k)];
        return s;
    }

    // The largest dyadic rational with 24 significant bits that is <= exp(lh).
    static cl_RA dyadic_below(double lh)
    {
        const double ln2 = std::log(2.0);
        long e = static_cast<long>(std::floor(lh / ln2));
        double mant = std::exp(lh - static_cast<double>(e) * ln2);  // in [1, 2) up to rounding
        while (mant >= 2.0) {
            mant /= 2.0;
            ++e;
        }
        while (mant < 1.0) {
            mant *= 2.0;
            --e;
        }
        const long m = static_cast<long>(std::floor(mant * 8388608.0));  // 2^23
        return cl_RA(cl_I(m)) * cln::expt(cl_RA(2), static_cast<sintL>(e - 23));
    }

    // Taylor coefficients of the solution through x, one order at a time. Returns the order N
    // at which the last two terms at h = exp(lhmax) are below the tolerance, or -1 when that did
    // not happen up to max_order_ (then lnorm_ holds the scaled coefficient norms).
    long coefficients(const state &x, double lhmax)
    {
        for (int i = 0; i < 3; ++i) {
            p_[i][0] = x.pi[i];
            w_[i][0] = x.pi[i] * inv_i_[i];
        }
        for (int j = 0; j < 4; ++j) q_[j][0] = x.q[j];
        // Scales: the error of Pi is measured relative to |Pi|, that of q relative to |q|.
        const double lps = cln::zerop(max_abs(x.pi, 3)) ? 0.0 : log_abs(max_abs(x.pi, 3));
        const double lqs = log_abs(max_abs(x.q, 4));
        const double ln2 = std::log(2.0);
        double prev_term = std::numeric_limits<double>::infinity();
        lnorm_[0] = 0.0;
        const std::vector<cl_F> &p1 = p_[0], &p2 = p_[1], &p3 = p_[2];
        const std::vector<cl_F> &w1 = w_[0], &w2 = w_[1], &w3 = w_[2];
        const std::vector<cl_F> &q1 = q_[0], &q2 = q_[1], &q3 = q_[2], &q4 = q_[3];
        for (long n = 0; n < max_order_; ++n) {
            const std::size_t un = static_cast<std::size_t>(n), up = un + 1;
            cl_F s23 = zero(), s31 = zero(), s12 = zero();
            cl_F r1 = zero(), r2 = zero(), r3 = zero(), r4 = zero();
            for (std::size_t k = 0; k <= un; ++k) {
                const std::size_t l = un - k;
                s23 = s23 + p2[k] * p3[l];
                s31 = s31 + p3[k] * p1[l];
                s12 = s12 + p1[k] * p2[l];
                // qv x W and q4 W, -qv.W
                r1 = r1 + q4[k] * w1[l] + q2[k] * w3[l] - q3[k] * w2[l];
                r2 = r2 + q4[k] * w2[l] + q3[k] * w1[l] - q1[k] * w3[l];
                r3 = r3 + q4[k] * w3[l] + q1[k] * w2[l] - q2[k] * w1[l];
                r4 = r4 + q1[k] * w1[l] + q2[k] * w2[l] + q3[k] * w3[l];
            }
            p_[0][up] = b_[0] * s23 * inv_[un];
            p_[1][up] = b_[1] * s31 * inv_[un];
            p_[2][up] = b_[2] * s12 * inv_[un];
            for (int i = 0; i < 3; ++i) w_[i][up] = p_[i][up] * inv_i_[i];
            q_[0][up] = r1 * half_inv_[un];
            q_[1][up] = r2 * half_inv_[un];
            q_[2][up] = r3 * half_inv_[un];
            q_[3][up] = -(r4 * half_inv_[un]);

            const cl_F cp[3] = {p_[0][up], p_[1][up], p_[2][up]};
            const cl_F cq[4] = {q_[0][up], q_[1][up], q_[2][up], q_[3][up]};
            // log(|Pi_n|/|Pi| + |q_n|/|q|), bounded above by the max of the two plus ln 2
            const double lnorm = std::max(log_abs(max_abs(cp, 3)) - lps, log_abs(max_abs(cq, 4)) - lqs) + ln2;
            lnorm_[up] = lnorm;
            const double term = lnorm + static_cast<double>(n + 1) * lhmax;
            if (n + 1 >= 2 && term <= ltol_ && prev_term <= ltol_) return n + 1;
            prev_term = term;
        }
        return -1;
    }

    float_format_t fmt_;
    long digits_;
    cl_F b_[3], inv_i_[3];
    double ltol_;
    long max_order_;
    std::vector<cl_F> p_[3], w_[3], q_[4], inv_, half_inv_;
    std::vector<double> lnorm_;
};

}  // namespace

cln::cl_F to_float(const GiNaC::ex &x, long digits, const char *what)
{
    if (digits < min_digits || digits > max_digits + guard_digits)
        throw std::invalid_argument("sok3ref: to_float: digits out of range: " + std::to_string(digits));
    return convert(x, cln::float_format(static_cast<uintE>(digits)), digits, what);
}

taylor_stats last_stats() { return g_stats; }

std::vector<state> integrate(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                             const GiNaC::ex pi0[3], const GiNaC::ex q0[4],
                             const std::vector<cln::cl_RA> &times, long digits)
{
    g_stats = taylor_stats{};
    check_digits(digits);
    for (std::size_t k = 0; k < times.size(); ++k) {
        if (k == 0 && cln::minusp(times[0]))
            throw std::invalid_argument("sok3ref: times must be >= 0, got " + show(times[0]));
        if (k > 0 && !(times[k] > times[k - 1]))
            throw std::invalid_argument("sok3ref: times must be strictly increasing, got " +
                                        show(times[k - 1]) + " then " + show(times[k]));
    }
    const long wd = digits + guard_digits;
    const float_format_t fmt = cln::float_format(static_cast<uintE>(wd));
    const float_format_t out_fmt = cln::float_format(static_cast<uintE>(digits));

    static const char *const in[3] = {"I1", "I2", "I3"};
    cl_F inv_i[3], b[3];
    for (int i = 0; i < 3; ++i) {
        const cl_F v = convert(inertia[i], fmt, wd, in[i]);
        if (!cln::plusp(v))
            throw std::invalid_argument(std::string("sok3ref: ") + in[i] + " must be > 0");
        (void)convert(gains[i], fmt, wd, "eps" + std::to_string(i + 1));
    }
    // b_i = (1 - eps_i)(1/I_k - 1/I_j), exactly when the inputs are rational.
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const GiNaC::ex bi = (1 - gains[i]) * (1 / inertia[k] - 1 / inertia[j]);
        b[i] = convert(bi, fmt, wd, "b" + std::to_string(i + 1));
        inv_i[i] = convert(1 / inertia[i], fmt, wd, std::string("1/") + in[i]);
    }
    state x;
    for (int i = 0; i < 3; ++i) x.pi[i] = convert(pi0[i], fmt, wd, "pi0[" + std::to_string(i) + "]");
    cl_F norm2 = cln::cl_float(0, fmt);
    for (int j = 0; j < 4; ++j) {
        x.q[j] = convert(q0[j], fmt, wd, "q0[" + std::to_string(j) + "]");
        norm2 = norm2 + x.q[j] * x.q[j];
    }
    if (!(cln::abs(norm2 - cln::cl_float(1, fmt)) <= cln::cl_float(cl_RA(1) / cln::expt_pos(cl_I(10), 12), fmt)))
        throw std::invalid_argument("sok3ref: q0 must be a unit quaternion, got |q0|^2 = " +
                                    std::to_string(cln::double_approx(norm2)));

    taylor_integrator ti(b, inv_i, fmt, digits);
    std::vector<state> out;
    out.reserve(times.size());
    cl_RA t = 0;
    for (const cl_RA &target : times) {
        ti.advance(x, t, target);
        state r;
        for (int i = 0; i < 3; ++i) r.pi[i] = cln::cl_float(x.pi[i], out_fmt);
        for (int j = 0; j < 4; ++j) r.q[j] = cln::cl_float(x.q[j], out_fmt);
        out.push_back(r);
    }
    return out;
}

}  // namespace sok3ref
