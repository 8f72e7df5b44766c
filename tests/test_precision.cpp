// The public API in long double and binary128 (sok3/stepper.h, attitude.h, trajectory.h, the _l
// and _q names) against the independent 40-digit Taylor reference (reference/taylor.hpp):
// trajectories with attitude of the parametric model bound to the paper's body, by Lewis-Simo and
// every attitude method of sok3/methods.def whose kernels the model has, through
// sok3_trajectory_attitude[_l|_q]. In every type each method shows its order (the table's, or
// Lewis-Simo's second order when that is lower), the same method in every type (the long double
// and binary128 results agree with double's to double's round-off), and the extra precision is
// real: H, K and |q| are conserved to the type's epsilon, and for the symmetric methods (the
// table's column) Romberg extrapolation of the even error expansion goes below double's
// round-off floor to the type's. Also the descriptors, the CSV sink's digits and failed steps.
#include <criterion/criterion.h>

#include <cln/real.h>
#include <cln/real_io.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <map>
#include <type_traits>
#include <sstream>
#include <string>
#include <vector>

#include "from_cln.hpp"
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
        typedef sok3_system##S system;                                                                  \
        typedef sok3_attitude_method##S method;                                                         \
        typedef sok3_workspace##S workspace;                                                            \
        typedef sok3_attitude_workspace##S attitude_workspace;                                          \
        typedef sok3_attitude_state##S attitude_state;                                                  \
        typedef sok3_row##S row;                                                                        \
        typedef sok3_sink##S sink;                                                                      \
        typedef sok3_memory_sink##S memory_sink;                                                        \
        typedef sok3_csv_sink##S csv_sink;                                                              \
        static R eps() { return EPS; }                                                                  \
        static const model &parametric() { return sok3_parametric##S; }                                 \
        static int bind(system *sys, const R i[3], const R g[3], R *par, size_t n)                      \
        {                                                                                               \
            return sok3_system_bind##S(sys, &sok3_parametric##S, i, g, par, n);                         \
        }                                                                                               \
        static void init(workspace *w) { sok3_workspace_init##S(w); }                                   \
        static void init(attitude_workspace *w) { sok3_attitude_workspace_init##S(w); }                 \
        static int init(attitude_state *st, const R q0[4]) { return sok3_attitude_init##S(st, q0); }    \
        static const sok3_stepper##S *lewis_simo() { return &sok3_lewis_simo##S; }                      \
        static const sok3_attitude_method##S *const *methods() { return sok3_attitude_methods##S; }     \
        static sink memory(memory_sink *s, row *rows, size_t n) { return sok3_memory_sink_make##S(s, rows, n); } \
        static sink csv(csv_sink *s, FILE *f) { return sok3_csv_sink_make##S(s, f); }                   \
        static int run(const system *sys, const method *am, workspace *w, attitude_workspace *aw, R dt, long n, \
                       long every, R pi[3], attitude_state *att, const sink *k)                         \
        {                                                                                               \
            return sok3_trajectory_attitude##S(sys, &sok3_lewis_simo##S, w, am, aw, dt, n, every, pi, att, k, \
                                               nullptr);                                                \
        }                                                                                               \
    };
SOK3_TEST_API(double, , DBL_EPSILON)
SOK3_TEST_API(long double, _l, LDBL_EPSILON)
SOK3_TEST_API(quad, _q, (quad)std::ldexp(1.0, -112))

template <class R> R absr(R x) { return x < 0 ? -x : x; }

// The methods under test, as indices into sok3_attitude_methods[] (the same in every type):
// every attitude method whose kernels the parametric model has, in every type.
const std::vector<size_t> &methods_tested()
{
    static std::vector<size_t> ks;
    if (!ks.empty()) return ks;
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const unsigned need = sok3_attitude_methods[k]->kernels;
        const bool d = (sok3_model_kernels(&sok3_parametric) & need) == need,
                   l = (sok3_model_kernels_l(&sok3_parametric_l) & need) == need,
                   q = (sok3_model_kernels_q(&sok3_parametric_q) & need) == need;
        cr_assert(d == l && d == q, "%s: the parametric model's kernels differ between the types",
                  sok3_attitude_methods[k]->name);
        if (d) ks.push_back(k);
    }
    cr_assert(!ks.empty(), "the parametric model has the kernels of no attitude method");
    return ks;
}

// The order a method shows driven by Lewis-Simo: its own, or the stepper's when that is lower.
int expected_order(size_t k) { return std::min(sok3_attitude_methods[k]->order, sok3_lewis_simo.order); }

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

// The parametric model bound to the paper's body and gains (par outlives the system: static).
template <class R> struct bound {
    typename api<R>::system sys;
    std::vector<R> par;
    bound() : par(api<R>::parametric().npar)
    {
        const R inertia[3] = {1, (R)7 / 10, (R)2 / 5}, gains[3] = {0, 0, 5};
        cr_assert_eq(api<R>::bind(&sys, inertia, gains, par.data(), par.size()), SOK3_OK);
    }
    bound(const bound &) = delete;
};

// sok3_trajectory_attitude in R with attitude method k (sok3_attitude_methods[k]) at dt = 2^-e to
// t_end (Newton solved to the type's round-off); rows every `every` steps into *rows when not NULL.
template <class R> result<R> run(size_t k, int e, std::vector<typename api<R>::row> *rows = nullptr, long every = 1)
{
    typedef api<R> A;
    static bound<R> b;
    const typename A::method *am = A::methods()[k];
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
        const typename A::sink sk = A::memory(&ms, rows->data(), rows->size());
        rc = A::run(&b.sys, am, &w, &aw, dt, n, every, pi, &st, &sk);
        rows->resize(ms.count);
    } else {
        rc = A::run(&b.sys, am, &w, &aw, dt, n, n, pi, &st, nullptr);
    }
    cr_assert_eq(rc, SOK3_OK, "%s, dt = 2^-%d: %s", am->name, e, sok3_strerror(rc));
    result<R> r;
    for (int i = 0; i < 3; ++i) r.y[i] = pi[i];
    for (int i = 0; i < 4; ++i) r.y[3 + i] = st.q[i];
    return r;
}

// max_i |y_i - y_ref,i| in R over i = from .. 6 (0: pi and q, 3: q alone; the attitude q of the
// identity start stays near q4 = 1: no sign ambiguity on [0, 2]).
template <class R> R error(const R y[7], int from = 0)
{
    const ref_state &r = reference();
    R m = 0;
    for (int i = from; i < 7; ++i) {
        const R d = absr(y[i] - from_cln<R>(i < 3 ? r.pi[i] : r.q[i - 3]));
        if (!(d <= m)) m = d;
    }
    return m;
}

constexpr int e_lo = 3, e_hi = 9; // dt = 1/8 .. 1/512

// The errors of method k at every dt, and for a symmetric method of the best Romberg extrapolant
// (even powers of dt) over e_lo..e_hi.
template <class R> struct study {
    double err[e_hi + 1], err_q[e_hi + 1];
    double romberg_best;
    result<R> y[e_hi + 1];
};

template <class R> const study<R> &measure(size_t k)
{
    static std::map<size_t, study<R>> cache;
    const auto it = cache.find(k);
    if (it != cache.end()) return it->second;
    study<R> s;
    const int n = e_hi - e_lo + 1;
    std::vector<std::vector<result<R>>> t(n);
    for (int e = e_lo; e <= e_hi; ++e) {
        s.y[e] = run<R>(k, e);
        s.err[e] = (double)error<R>(s.y[e].y);
        s.err_q[e] = (double)error<R>(s.y[e].y, 3);
        t[e - e_lo].push_back(s.y[e]);
    }
    s.romberg_best = NAN;
    if (sok3_attitude_methods[k]->symmetric) {
        s.romberg_best = s.err[e_hi];
        for (int j = 1; j < n; ++j) {
            const R f = (R)1 / (R)((1L << (2 * j)) - 1);
            for (int i = j; i < n; ++i) {
                result<R> r;
                for (int c = 0; c < 7; ++c) r.y[c] = t[i][j - 1].y[c] + (t[i][j - 1].y[c] - t[i - 1][j - 1].y[c]) * f;
                t[i].push_back(r);
                const double err = (double)error<R>(r.y);
                if (err < s.romberg_best) s.romberg_best = err;
            }
        }
    }
    return cache.emplace(k, s).first->second;
}

template <class R> void report(size_t k, const char *type)
{
    const study<R> &s = measure<R>(k);
    const char *name = sok3_attitude_methods[k]->name;
    for (int e = e_lo; e <= e_hi; ++e) cr_log_info("%s %s dt = 2^-%d: error %.3e", name, type, e, s.err[e]);
    if (s.romberg_best == s.romberg_best) cr_log_info("%s %s best Romberg extrapolant: error %.3e", name, type, s.romberg_best);
}

}  // namespace

// Every method's order in every type (the lower of its order in sok3/methods.def and Lewis-Simo's
// 2): error ratio 2^order per halving of dt, 1/8 .. 1/512, of the error in (pi, q) and of the
// error in q alone (the error in pi is Lewis-Simo's, the same for every method, and may be the
// larger). A method's own order above 2 (RK4's 4) shows only with the exact momentum
// (test_attitude), not through the trajectory driver.
Test(precision, every_methods_order_in_every_type)
{
    for (size_t k : methods_tested()) {
        report<double>(k, "double");
        report<long double>(k, "long double");
        report<quad>(k, "binary128");
        const double p = expected_order(k);
        for (int e = e_lo; e < e_hi; ++e) {
            const double rd = std::log2(measure<double>(k).err[e] / measure<double>(k).err[e + 1]);
            const double rl = std::log2(measure<long double>(k).err[e] / measure<long double>(k).err[e + 1]);
            const double rq = std::log2(measure<quad>(k).err[e] / measure<quad>(k).err[e + 1]);
            cr_log_info("%s orders at dt = 2^-%d: %.4f %.4f %.4f", sok3_attitude_methods[k]->name, e, rd, rl, rq);
            const double qd = std::log2(measure<double>(k).err_q[e] / measure<double>(k).err_q[e + 1]);
            const double ql = std::log2(measure<long double>(k).err_q[e] / measure<long double>(k).err_q[e + 1]);
            const double qq = std::log2(measure<quad>(k).err_q[e] / measure<quad>(k).err_q[e + 1]);
            cr_log_info("%s q alone: orders at dt = 2^-%d: %.4f %.4f %.4f", sok3_attitude_methods[k]->name, e, qd, ql, qq);
            cr_expect(std::fabs(qd - p) < 0.1 && std::fabs(ql - p) < 0.1 && std::fabs(qq - p) < 0.1,
                      "%s (order %g): orders of q alone at dt = 2^-%d: %.3f %.3f %.3f", sok3_attitude_methods[k]->name, p,
                      e, qd, ql, qq);
            cr_expect(std::fabs(rd - p) < 0.1 && std::fabs(rl - p) < 0.1 && std::fabs(rq - p) < 0.1,
                      "%s (order %g): orders at dt = 2^-%d: %.3f %.3f %.3f", sok3_attitude_methods[k]->name, p, e, rd, rl, rq);
        }
    }
}

// The same method in every type: at each dt the long double and binary128 results differ from
// double's by double's round-off (< 1e-13), 10^7 times below the error itself (>= 1e-6).
Test(precision, same_leading_term)
{
    for (size_t k : methods_tested())
        for (int e = e_lo; e <= e_hi; ++e) {
            double dl = 0, dq = 0;
            for (int i = 0; i < 7; ++i) {
                const double d = measure<double>(k).y[e].y[i];
                dl = std::fmax(dl, std::fabs((double)(measure<long double>(k).y[e].y[i] - (long double)d)));
                dq = std::fmax(dq, std::fabs((double)(measure<quad>(k).y[e].y[i] - (quad)d)));
            }
            cr_assert(dl < 1e-13 && dq < 1e-13 && measure<double>(k).err[e] > 1e-6,
                      "%s, dt = 2^-%d: |y_l - y_d| %.3e, |y_q - y_d| %.3e, error %.3e", sok3_attitude_methods[k]->name, e,
                      dl, dq, measure<double>(k).err[e]);
        }
}

// The extra precision is real: for every symmetric method (with Lewis-Simo, itself symmetric, the
// error expansion is even) Romberg extrapolation over dt = 1/8 .. 1/512 stalls at double's
// round-off in double (> 1e-15; measured 1.8e-15 .. 4.2e-15) and goes far below it in long double
// (< 1e-17; 0.9e-18 .. 2.1e-18) and binary128 (< 1e-20; 6.7e-25 .. 1.1e-22, the limit of seven
// levels of Romberg, not round-off).
Test(precision, romberg_below_double_round_off)
{
    int symmetric = 0;
    for (size_t k : methods_tested()) {
        if (!sok3_attitude_methods[k]->symmetric) continue;
        ++symmetric;
        const double d = measure<double>(k).romberg_best, l = measure<long double>(k).romberg_best,
                     q = measure<quad>(k).romberg_best;
        cr_log_info("%s best Romberg errors: double %.3e, long double %.3e, binary128 %.3e",
                    sok3_attitude_methods[k]->name, d, l, q);
        cr_expect(d > 1e-15 && l < 1e-17 && q < 1e-20, "%s: best Romberg errors: double %.3e, long double %.3e, binary128 %.3e",
                  sok3_attitude_methods[k]->name, d, l, q);
    }
    cr_assert_gt(symmetric, 0, "no symmetric method tested");
}

// Conservation to the type's epsilon along the dt = 1/512 trajectory (1024 steps, every row) of
// every method: H, K relative to their initial values and |q| - 1, each within 64 eps of the type;
// the rows carry s exactly for the MRP methods.
template <class R> void conservation(size_t k, const char *type)
{
    const char *name = sok3_attitude_methods[k]->name;
    std::vector<typename api<R>::row> rows;
    run<R>(k, e_hi, &rows);
    cr_assert_eq(rows.size(), ((size_t)t_end << e_hi) + 1);
    R dh = 0, dk = 0, dn = 0;
    for (const auto &r : rows) {
        cr_assert(r.has_attitude && r.has_mrp == sok3_attitude_methods[k]->mrp, "%s", name);
        dh = std::max(dh, absr((r.energy - rows[0].energy) / rows[0].energy));
        dk = std::max(dk, absr((r.casimir - rows[0].casimir) / rows[0].casimir));
        const R n2 = r.q[0] * r.q[0] + r.q[1] * r.q[1] + r.q[2] * r.q[2] + r.q[3] * r.q[3];
        dn = std::max(dn, absr(n2 - 1) / 2);
    }
    const R eps = api<R>::eps();
    cr_log_info("%s %s: |dH/H| %.3g eps, |dK/K| %.3g eps, ||q| - 1| %.3g eps", name, type, (double)(dh / eps),
                (double)(dk / eps), (double)(dn / eps));
    cr_expect(dh <= 64 * eps && dk <= 64 * eps && dn <= 64 * eps, "%s %s: %.3g %.3g %.3g eps", name, type,
              (double)(dh / eps), (double)(dk / eps), (double)(dn / eps));
}

Test(precision, conservation_to_the_types_epsilon)
{
    for (size_t k : methods_tested()) {
        conservation<double>(k, "double");
        conservation<long double>(k, "long double");
        conservation<quad>(k, "binary128");
    }
}

// The CSV sink writes each number with the digits that read back as itself: 21 (long double),
// 36 (binary128); the rows of every method, with s for the MRP methods.
Test(precision, csv_digits_round_trip)
{
    for (size_t k : methods_tested()) {
        const bool mrp = sok3_attitude_methods[k]->mrp;
        std::vector<sok3_row_l> rl;
        std::vector<sok3_row_q> rq;
        run<long double>(k, 4, &rl, 8);
        run<quad>(k, 4, &rq, 8);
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
        const std::string header = std::string("t,pi1,pi2,pi3,H,K,q1,q2,q3,q4") + (mrp ? ",s1,s2,s3" : "") + "\n";
        cr_assert_eq(out.rfind(header, 0), 0u, "%s", out.c_str());
        const char *p = std::strchr(out.c_str(), '\n') + 1;
        const sok3_row_l &bl = rl.back();
        std::vector<const long double *> vl = {&bl.t,    &bl.pi[0], &bl.pi[1], &bl.pi[2], &bl.energy,
                                               &bl.casimir, &bl.q[0], &bl.q[1],  &bl.q[2],  &bl.q[3]};
        if (mrp) vl.insert(vl.end(), {&bl.s[0], &bl.s[1], &bl.s[2]});
        for (const long double *v : vl) {
            char *end;
            cr_assert(std::strtold(p, &end) == *v, "%s: long double field %s", sok3_attitude_methods[k]->name, p);
            p = end + 1;
        }
        p = std::strchr(p, '\n') + 1;
        const sok3_row_q &bq = rq.back();
        std::vector<const quad *> vq = {&bq.t,       &bq.pi[0], &bq.pi[1], &bq.pi[2], &bq.energy,
                                        &bq.casimir, &bq.q[0],  &bq.q[1],  &bq.q[2],  &bq.q[3]};
        if (mrp) vq.insert(vq.end(), {&bq.s[0], &bq.s[1], &bq.s[2]});
        for (const quad *v : vq) {
            char *end;
            cr_assert(strtoflt128(p, &end) == *v, "%s: binary128 field %s", sok3_attitude_methods[k]->name, p);
            p = end + 1;
        }
    }
}

// The descriptors of every type, found by name.
Test(precision, descriptors)
{
    cr_assert_eq(sok3_stepper_find_l("lewis_simo"), &sok3_lewis_simo_l);
    cr_assert_eq(sok3_stepper_find_q("munthe_kaas"), &sok3_munthe_kaas_q);
    cr_assert_eq(sok3_nattitude_methods_l, sok3_nattitude_methods);
    cr_assert_eq(sok3_nattitude_methods_q, sok3_nattitude_methods);
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const char *name = sok3_attitude_methods[k]->name;
        cr_assert_null(sok3_stepper_find_q(name), "%s: an attitude method found as a stepper", name);
        cr_assert_eq(sok3_attitude_methods_l[k]->kernels, sok3_attitude_methods[k]->kernels);
        cr_assert_eq(sok3_attitude_methods_q[k]->symmetric, sok3_attitude_methods[k]->symmetric);
        cr_assert_eq(sok3_attitude_methods_l[k]->mrp, sok3_attitude_methods[k]->mrp);
        cr_assert_eq(sok3_attitude_methods_q[k]->mrp, sok3_attitude_methods[k]->mrp);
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
        cr_assert_eq(am->step(&b.sys, &aw, (R)1 / 8, pi0, bad, &st), SOK3_ENONFINITE, "%s", am->name);
        cr_assert(same(st.q, before.q, 4) && same(st.s, before.s, 3), "%s", am->name);
    }
    cr_assert_eq(aw.failures, sok3_nattitude_methods);
    cr_assert_eq(aw.steps, 0u);
    typename A::workspace w;
    A::init(&w);
    R pi[3] = {pi0[0], pi0[1], pi0[2]};
    const int rc = A::lewis_simo()->step(&b.sys, &w, 100, pi, nullptr);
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
