// The public API in long double and binary128 (sok3/stepper.h, attitude.h, trajectory.h, the _l
// and _q names) against the independent 40-digit Taylor reference (reference/taylor.hpp):
// trajectories with attitude of the parametric model bound to the paper's body, by Lewis-Simo and
// AKW-Cayley through sok3_trajectory_attitude[_l|_q]. Every type shows the same second-order
// method (the long double and binary128 results agree with double's to double's round-off), and
// the extra precision is real: H, K and |q| are conserved to the type's epsilon, and Romberg
// extrapolation of the symmetric method's even error expansion goes below double's round-off
// floor to the type's. Also the descriptors, the CSV sink's digits and failed steps.
#include <criterion/criterion.h>

#include <cln/real.h>
#include <cln/real_io.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <type_traits>
#include <sstream>
#include <string>
#include <vector>

#include "taylor.hpp"

#include <quadmath.h>

extern "C" {
#include "sok3/sok3.h"
#include "sok3_parametric.h"
}

namespace {

typedef sok3_float128 quad;

// The API of one type, for the templates below.
template <class R> struct api;
#define SOK3_TEST_API(R, S, EPS)                                                                        \
    template <> struct api<R> {                                                                         \
        typedef sok3_model##S model;                                                                    \
        typedef sok3_workspace##S workspace;                                                            \
        typedef sok3_attitude_workspace##S attitude_workspace;                                          \
        typedef sok3_attitude_state##S attitude_state;                                                  \
        typedef sok3_row##S row;                                                                        \
        typedef sok3_sink##S sink;                                                                      \
        typedef sok3_memory_sink##S memory_sink;                                                        \
        typedef sok3_csv_sink##S csv_sink;                                                              \
        static R eps() { return EPS; }                                                                  \
        static const model &parametric() { return sok3_parametric##S; }                                 \
        static int bind(model *m, const R i[3], const R g[3], R *par, size_t n)                         \
        {                                                                                               \
            return sok3_model_bind##S(m, i, g, par, n);                                                 \
        }                                                                                               \
        static void init(workspace *w) { sok3_workspace_init##S(w); }                                   \
        static void init(attitude_workspace *w) { sok3_attitude_workspace_init##S(w); }                 \
        static int init(attitude_state *st, const R q0[4]) { return sok3_attitude_init##S(st, q0); }    \
        static const sok3_stepper##S *lewis_simo() { return &sok3_lewis_simo##S; }                      \
        static const sok3_attitude_method##S *const *methods() { return sok3_attitude_methods##S; }     \
        static sink memory(memory_sink *s, row *rows, size_t n) { return sok3_memory_sink_make##S(s, rows, n); } \
        static sink csv(csv_sink *s, FILE *f) { return sok3_csv_sink_make##S(s, f); }                   \
        static int run(const model *m, workspace *w, attitude_workspace *aw, R dt, long n, long every, R pi[3], \
                       attitude_state *att, const sink *k)                                              \
        {                                                                                               \
            return sok3_trajectory_attitude##S(m, &sok3_lewis_simo##S, w, &sok3_attitude_akw_cayley##S, aw, dt, n, \
                                               every, pi, att, k, nullptr);                             \
        }                                                                                               \
    };
SOK3_TEST_API(double, , DBL_EPSILON)
SOK3_TEST_API(long double, _l, LDBL_EPSILON)
SOK3_TEST_API(quad, _q, (quad)std::ldexp(1.0, -112))

template <class R> R absr(R x) { return x < 0 ? -x : x; }

// x in R, correctly rounded from its decimal form (CLN prints 1.25L-3 for a long float).
template <class R> R from_cln(const cln::cl_F &x)
{
    std::ostringstream os;
    os << x;
    std::string s = os.str();
    for (char &c : s)
        if (c == 'L' || c == 'd' || c == 'f' || c == 's') c = 'e';
    if constexpr (std::is_same<R, quad>::value) return strtoflt128(s.c_str(), nullptr);
    else if constexpr (std::is_same<R, long double>::value) return std::strtold(s.c_str(), nullptr);
    else return std::strtod(s.c_str(), nullptr);
}

// The scene: the paper's body and gains (paper_s4: I = (1, 7/10, 2/5), eps = (0, 0, 5)) from
// stabilized_s7's Pi(0) = (0, 8/5, 6/5) and the identity attitude, to t = 2 (exact rationals, so
// every type starts from its own correctly rounded scene).
constexpr int t_end = 2;

struct ref_state {
    cln::cl_F pi[3], q[4];
};

const ref_state &reference()
{
    static ref_state r;
    static bool done = false;
    if (done) return r;
    const GiNaC::ex inertia[3] = {1, GiNaC::numeric(7, 10), GiNaC::numeric(2, 5)};
    const GiNaC::ex gains[3] = {0, 0, 5};
    const GiNaC::ex pi0[3] = {0, GiNaC::numeric(8, 5), GiNaC::numeric(6, 5)};
    const GiNaC::ex q0[4] = {0, 0, 0, 1};
    const sok3ref::state s = sok3ref::integrate(inertia, gains, pi0, q0, {cln::cl_RA(t_end)}, 40)[0];
    for (int i = 0; i < 3; ++i) r.pi[i] = s.pi[i];
    for (int i = 0; i < 4; ++i) r.q[i] = s.q[i];
    done = true;
    return r;
}

// The state at t_end: pi then q (7 numbers).
template <class R> struct result {
    R y[7];
};

template <class R> struct bound {
    typename api<R>::model m;
    std::vector<R> par;
    bound() : par(api<R>::parametric().npar)
    {
        const R inertia[3] = {1, (R)7 / 10, (R)2 / 5}, gains[3] = {0, 0, 5};
        cr_assert_eq(api<R>::bind(&m, inertia, gains, par.data(), par.size()), SOK3_OK);
    }
};

// sok3_trajectory_attitude in R at dt = 2^-e to t_end (Newton solved to the type's round-off);
// rows every `every` steps into *rows when not NULL.
template <class R> result<R> run(int e, std::vector<typename api<R>::row> *rows = nullptr, long every = 1)
{
    typedef api<R> A;
    static bound<R> b;
    typename A::workspace w;
    A::init(&w);
    w.tol = 4 * A::eps();
    typename A::attitude_workspace aw;
    A::init(&aw);
    typename A::attitude_state st;
    const R q0[4] = {0, 0, 0, 1};
    cr_assert_eq(A::init(&st, q0), SOK3_OK);
    R pi[3] = {0, (R)8 / 5, (R)6 / 5};
    const long n = (long)t_end << e;
    const R dt = (R)1 / (R)(1L << e);
    int rc;
    if (rows) {
        rows->assign((size_t)(n / every + 2), typename A::row());
        typename A::memory_sink ms;
        const typename A::sink k = A::memory(&ms, rows->data(), rows->size());
        rc = A::run(&b.m, &w, &aw, dt, n, every, pi, &st, &k);
        rows->resize(ms.count);
    } else {
        rc = A::run(&b.m, &w, &aw, dt, n, n, pi, &st, nullptr);
    }
    cr_assert_eq(rc, SOK3_OK, "dt = 2^-%d: %s", e, sok3_strerror(rc));
    result<R> r;
    for (int i = 0; i < 3; ++i) r.y[i] = pi[i];
    for (int i = 0; i < 4; ++i) r.y[3 + i] = st.q[i];
    return r;
}

// max_i |y_i - y_ref,i| in R (the attitude q of the identity start stays near q4 = 1: no sign
// ambiguity on [0, 2]).
template <class R> R error(const R y[7])
{
    const ref_state &r = reference();
    R m = 0;
    for (int i = 0; i < 7; ++i) {
        const R d = absr(y[i] - from_cln<R>(i < 3 ? r.pi[i] : r.q[i - 3]));
        if (!(d <= m)) m = d;
    }
    return m;
}

constexpr int e_lo = 3, e_hi = 9; // dt = 1/8 .. 1/512

// The errors at every dt, and of the best Romberg extrapolant (even powers of dt: the method is
// symmetric) over e_lo..e_hi.
template <class R> struct study {
    double err[e_hi + 1];
    double romberg_best;
    result<R> y[e_hi + 1];
};

template <class R> const study<R> &measure()
{
    static study<R> s;
    static bool done = false;
    if (done) return s;
    const int n = e_hi - e_lo + 1;
    std::vector<std::vector<result<R>>> t(n);
    for (int e = e_lo; e <= e_hi; ++e) {
        s.y[e] = run<R>(e);
        s.err[e] = (double)error<R>(s.y[e].y);
        t[e - e_lo].push_back(s.y[e]);
    }
    s.romberg_best = s.err[e_hi];
    for (int j = 1; j < n; ++j) {
        const R f = (R)1 / (R)((1L << (2 * j)) - 1);
        for (int k = j; k < n; ++k) {
            result<R> r;
            for (int i = 0; i < 7; ++i) r.y[i] = t[k][j - 1].y[i] + (t[k][j - 1].y[i] - t[k - 1][j - 1].y[i]) * f;
            t[k].push_back(r);
            const double err = (double)error<R>(r.y);
            if (err < s.romberg_best) s.romberg_best = err;
        }
    }
    done = true;
    return s;
}

template <class R> void report(const char *name)
{
    const study<R> &s = measure<R>();
    for (int e = e_lo; e <= e_hi; ++e) cr_log_info("%s dt = 2^-%d: error %.3e", name, e, s.err[e]);
    cr_log_info("%s best Romberg extrapolant: error %.3e", name, s.romberg_best);
}

}  // namespace

// Second order in every type: error ratio 4 per halving of dt, 1/8 .. 1/512.
Test(precision, second_order_in_every_type)
{
    report<double>("double");
    report<long double>("long double");
    report<quad>("binary128");
    for (int e = e_lo; e < e_hi; ++e) {
        const double rd = std::log2(measure<double>().err[e] / measure<double>().err[e + 1]);
        const double rl = std::log2(measure<long double>().err[e] / measure<long double>().err[e + 1]);
        const double rq = std::log2(measure<quad>().err[e] / measure<quad>().err[e + 1]);
        cr_assert(rd > 1.9 && rd < 2.1 && rl > 1.9 && rl < 2.1 && rq > 1.9 && rq < 2.1,
                  "orders at dt = 2^-%d: %.3f %.3f %.3f", e, rd, rl, rq);
    }
}

// The same method in every type: at each dt the long double and binary128 results differ from
// double's by double's round-off (< 1e-13), 10^7 times below the error itself (>= 1e-6).
Test(precision, same_leading_term)
{
    for (int e = e_lo; e <= e_hi; ++e) {
        double dl = 0, dq = 0;
        for (int i = 0; i < 7; ++i) {
            const double d = measure<double>().y[e].y[i];
            dl = std::fmax(dl, std::fabs((double)(measure<long double>().y[e].y[i] - (long double)d)));
            dq = std::fmax(dq, std::fabs((double)(measure<quad>().y[e].y[i] - (quad)d)));
        }
        cr_assert(dl < 1e-13 && dq < 1e-13 && measure<double>().err[e] > 1e-6,
                  "dt = 2^-%d: |y_l - y_d| %.3e, |y_q - y_d| %.3e, error %.3e", e, dl, dq, measure<double>().err[e]);
    }
}

// The extra precision is real: Romberg extrapolation over dt = 1/8 .. 1/512 stalls at double's
// round-off in double (> 1e-15; measured 3.0e-15) and goes far below it in long double (< 1e-17;
// 2.8e-18) and binary128 (< 1e-20; 1.1e-22, the limit of seven levels of Romberg, not round-off).
Test(precision, romberg_below_double_round_off)
{
    const double d = measure<double>().romberg_best, l = measure<long double>().romberg_best,
                 q = measure<quad>().romberg_best;
    cr_assert(d > 1e-15 && l < 1e-17 && q < 1e-20, "best Romberg errors: double %.3e, long double %.3e, binary128 %.3e",
              d, l, q);
}

// Conservation to the type's epsilon along the dt = 1/512 trajectory (1024 steps, every row): H,
// K relative to their initial values and |q| - 1, each within 64 eps of the type.
template <class R> void conservation(const char *name)
{
    std::vector<typename api<R>::row> rows;
    run<R>(e_hi, &rows);
    cr_assert_eq(rows.size(), ((size_t)t_end << e_hi) + 1);
    R dh = 0, dk = 0, dn = 0;
    for (const auto &r : rows) {
        cr_assert(r.has_attitude && !r.has_mrp);
        dh = std::max(dh, absr((r.energy - rows[0].energy) / rows[0].energy));
        dk = std::max(dk, absr((r.casimir - rows[0].casimir) / rows[0].casimir));
        const R n2 = r.q[0] * r.q[0] + r.q[1] * r.q[1] + r.q[2] * r.q[2] + r.q[3] * r.q[3];
        dn = std::max(dn, absr(n2 - 1) / 2);
    }
    const R eps = api<R>::eps();
    cr_log_info("%s: |dH/H| %.3g eps, |dK/K| %.3g eps, ||q| - 1| %.3g eps", name, (double)(dh / eps),
                (double)(dk / eps), (double)(dn / eps));
    cr_assert(dh <= 64 * eps && dk <= 64 * eps && dn <= 64 * eps, "%s: %.3g %.3g %.3g eps", name, (double)(dh / eps),
              (double)(dk / eps), (double)(dn / eps));
}

Test(precision, conservation_to_the_types_epsilon)
{
    conservation<double>("double");
    conservation<long double>("long double");
    conservation<quad>("binary128");
}

// The CSV sink writes each number with the digits that read back as itself: 21 (long double),
// 36 (binary128).
Test(precision, csv_digits_round_trip)
{
    std::vector<sok3_row_l> rl;
    std::vector<sok3_row_q> rq;
    run<long double>(4, &rl, 8);
    run<quad>(4, &rq, 8);
    char *buf = nullptr;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    sok3_csv_sink_l cl;
    sok3_csv_sink_q cq;
    const sok3_sink_l kl = sok3_csv_sink_make_l(&cl, f);
    const sok3_sink_q kq = sok3_csv_sink_make_q(&cq, f);
    cr_assert_eq(kl.write(kl.ctx, &rl.back()), SOK3_OK);
    cr_assert_eq(kq.write(kq.ctx, &rq.back()), SOK3_OK);
    std::fclose(f);
    const std::string out(buf, len);
    std::free(buf);
    cr_assert_eq(out.rfind("t,pi1,pi2,pi3,H,K,q1,q2,q3,q4\n", 0), 0u, "%s", out.c_str());
    const char *p = std::strchr(out.c_str(), '\n') + 1;
    const long double *vl[] = {&rl.back().t, &rl.back().pi[0], &rl.back().pi[1], &rl.back().pi[2], &rl.back().energy,
                               &rl.back().casimir, &rl.back().q[0], &rl.back().q[1], &rl.back().q[2], &rl.back().q[3]};
    for (const long double *v : vl) {
        char *end;
        cr_assert(std::strtold(p, &end) == *v, "long double field %s", p);
        p = end + 1;
    }
    p = std::strchr(p, '\n') + 1;
    const quad *vq[] = {&rq.back().t, &rq.back().pi[0], &rq.back().pi[1], &rq.back().pi[2], &rq.back().energy,
                        &rq.back().casimir, &rq.back().q[0], &rq.back().q[1], &rq.back().q[2], &rq.back().q[3]};
    for (const quad *v : vq) {
        char *end;
        cr_assert(strtoflt128(p, &end) == *v, "binary128 field %s", p);
        p = end + 1;
    }
}

// The descriptors of every type, found by name.
Test(precision, descriptors)
{
    cr_assert_eq(sok3_stepper_find_l("lewis_simo"), &sok3_lewis_simo_l);
    cr_assert_eq(sok3_stepper_find_q("munthe_kaas"), &sok3_munthe_kaas_q);
    cr_assert_null(sok3_stepper_find_q("rk4"));
    cr_assert_eq(sok3_nattitude_methods_l, sok3_nattitude_methods);
    cr_assert_eq(sok3_nattitude_methods_q, sok3_nattitude_methods);
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const char *name = sok3_attitude_methods[k]->name;
        cr_assert_eq(sok3_attitude_find_l(name), sok3_attitude_methods_l[k]);
        cr_assert_eq(sok3_attitude_find_q(name), sok3_attitude_methods_q[k]);
        cr_assert_eq(sok3_attitude_methods_q[k]->order, sok3_attitude_methods[k]->order);
        cr_assert_eq(sok3_attitude_methods_l[k]->method, sok3_attitude_methods[k]->method);
    }
}

// Bitwise the same values (long double has padding bytes: no memcmp).
template <class R> bool same(const R *a, const R *b, int n)
{
    for (int i = 0; i < n; ++i)
        if (!(a[i] == b[i]) || std::signbit((double)a[i]) != std::signbit((double)b[i])) return false;
    return true;
}

// A failed step changes nothing: every attitude method in long double and binary128 with a
// non-finite Pi_{n+1}, and a Lewis-Simo step across the Cayley pole (dt = 100).
template <class R> void failed_steps()
{
    typedef api<R> A;
    static bound<R> b;
    const R pi0[3] = {0, (R)8 / 5, (R)6 / 5}, q0[4] = {1, 2, 3, 4};
    R bad[3] = {0, 1, 0};
    bad[1] = bad[1] / bad[0];
    typename A::attitude_workspace aw;
    A::init(&aw);
    typename A::attitude_state st, before;
    cr_assert_eq(A::init(&st, q0), SOK3_OK);
    before = st;
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const auto *am = A::methods()[k];
        cr_assert_eq(am->step(&b.m, &aw, (R)1 / 8, pi0, bad, &st), SOK3_ENONFINITE, "%s", am->name);
        cr_assert(same(st.q, before.q, 4) && same(st.s, before.s, 3), "%s", am->name);
    }
    cr_assert_eq(aw.failures, sok3_nattitude_methods);
    cr_assert_eq(aw.steps, 0u);
    typename A::workspace w;
    A::init(&w);
    R pi[3] = {pi0[0], pi0[1], pi0[2]};
    const int rc = A::lewis_simo()->step(&b.m, &w, 100, pi, nullptr);
    cr_assert(rc == SOK3_ESINGULAR || rc == SOK3_ENOCONV, "%s", sok3_strerror(rc));
    cr_assert(same(pi, pi0, 3));
    cr_assert_eq(w.steps, 0u);
    cr_assert_eq(w.failures, 1u);
}

Test(precision, failed_steps_change_nothing)
{
    failed_steps<long double>();
    failed_steps<quad>();
}
