// Every generated kernel against its symbolic expression evaluated by GiNaC.
//
// For each compiled-in scene, the test re-derives the scene's expressions with the generator's
// own derivation (generator/derive.cpp, kernels_for in emit.cpp), evaluates them at seeded
// random points exactly in rational arithmetic and rounds the result to 40 digits (the
// reference), and compares the compiled C kernels of every real type the scene was generated
// for, and the parametric kernels bound to the scene's I and eps. The error of a kernel output
// is normwise: max_j |c_j - ref_j| / max_j |ref_j| over the entries of one output array.
#include <criterion/criterion.h>

#include <cln/float.h>
#include <cln/rational.h>
#include <cln/real.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "derive.hpp"
#include "digits.hpp"
#include "emit.hpp"
#include "scene.hpp"

extern "C" {
#include "sok3/sok3.h"
#include "scenes.h"
#include "sok3_parametric.h"
#include "sok3_stabilized_s7.h"
}

using namespace GiNaC;

namespace {

const int kPoints = 1000;

// splitmix64: a fixed, portable stream of test points.
struct rng {
    uint64_t s;
    double uniform(double lo, double hi)
    {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
    }
};

numeric exact(double v) { return numeric(cln::rational(cln::cl_R(cln::cl_DF(v)))); }

// A value of any of the kit's real types, exactly, as a sum of doubles.
template <class R>
numeric exact_r(R v)
{
    numeric n = 0;
    for (int i = 0; i < 5 && v != 0; ++i) {
        const double h = static_cast<double>(v);
        n += exact(h);
        v -= static_cast<R>(h);
    }
    return n;
}

double as_double(const numeric &n) { return n.to_double(); }

struct point {
    double x[3], pi[3], dt, s[3], omega[3];
};

struct reference {
    // kernel name -> output index -> entries (40-digit rounded, as numerics)
    std::map<std::string, std::vector<std::vector<numeric>>> outputs;
    // the same, evaluated in absolute values (the scale of the round-off of each entry)
    std::map<std::string, std::vector<std::vector<numeric>>> magnitudes;
    numeric det;
};

// e with every coefficient replaced by its absolute value: evaluated at |inputs| it bounds the
// terms whose rounding errors a straight-line evaluation of e accumulates, so error/magnitude
// is the error relative to what the arithmetic can resolve (cancellation in an indefinite H or
// K is then not charged to the code).
ex absolute_form(const ex &e)
{
    if (is_a<numeric>(e)) return abs(ex_to<numeric>(e));
    if (is_a<symbol>(e)) return e;
    if (is_a<add>(e)) {
        ex r = 0;
        for (size_t i = 0; i < e.nops(); ++i) r += absolute_form(e.op(i));
        return r;
    }
    if (is_a<mul>(e)) {
        ex r = 1;
        for (size_t i = 0; i < e.nops(); ++i) r *= absolute_form(e.op(i));
        return r;
    }
    if (is_a<power>(e)) return pow(absolute_form(e.op(0)), e.op(1));
    cr_assert_fail("absolute_form: unexpected expression");
    return e;
}

const sok3::model_symbols &sym() { return sok3::model_symbols::get(); }

exmap substitution(const point &p)
{
    const sok3::model_symbols &s = sym();
    exmap m;
    for (int i = 0; i < 3; ++i) {
        m[s.x[i]] = exact(p.x[i]);
        m[s.pi[i]] = exact(p.pi[i]);
        m[s.s[i]] = exact(p.s[i]);
        m[s.omega[i]] = exact(p.omega[i]);
    }
    m[s.dt] = exact(p.dt);
    return m;
}

reference evaluate(const sok3::derivation &d, const std::vector<sok3::kernel> &ks, const point &p)
{
    reference r;
    exmap m = substitution(p);
    const ex det = d.cayley_det.subs(m);
    r.det = ex_to<numeric>(det);
    m[sym().det] = det;
    exmap mabs;
    for (const auto &kv : m) mabs[kv.first] = abs(ex_to<numeric>(kv.second));
    const sok3::digits_guard guard(40);
    for (const sok3::kernel &k : ks) {
        std::vector<std::vector<numeric>> outs, mags;
        exmap mk = m, mkabs = mabs;  // plus the kernel's stages and bound outputs
        for (const sok3::kernel_output &o : k.outputs) {
            // Stages (named intermediates) exactly; their magnitudes from their own absolute
            // forms, so that each stage's arithmetic is charged at the size it works at.
            for (const auto &st : o.stages) {
                const ex sv = st.second.subs(mk), sa = absolute_form(expand(st.second)).subs(mkabs).evalf();
                if (!is_a<numeric>(sv) || !is_a<numeric>(sa)) cr_assert_fail("kernel %s: a stage did not evaluate", k.name.c_str());
                mk[st.first] = sv;
                mkabs[st.first] = sa;
            }
            std::vector<numeric> v, a;
            std::vector<ex> exact_vals;
            for (const ex &e : o.exprs) {
                a.push_back(ex_to<numeric>(absolute_form(expand(e)).subs(mkabs).evalf()));
                ex val = e.subs(mk);
                if (!is_a<numeric>(val)) cr_assert_fail("kernel %s did not evaluate to a number", k.name.c_str());
                // exact rational; rounded to 40 digits as the reference
                numeric n = ex_to<numeric>(val);
                exact_vals.push_back(n);
                v.push_back(ex_to<numeric>(n.evalf()));
            }
            for (size_t i = 0; i < o.binds.size(); ++i) {
                mk[o.binds[i]] = exact_vals[i];
                mkabs[o.binds[i]] = abs(ex_to<numeric>(exact_vals[i]));
            }
            outs.push_back(v);
            mags.push_back(a);
        }
        r.outputs[k.name] = outs;
        r.magnitudes[k.name] = mags;
    }
    return r;
}

// Calls the C kernel `name` of a descriptor of any real type; returns its outputs.
template <class M, class R>
std::vector<std::vector<R>> call(const M *m, const std::string &name, const point &p)
{
    R x[3], pi[3], s[3], w[3], dt = static_cast<R>(p.dt);
    for (int i = 0; i < 3; ++i) {
        x[i] = static_cast<R>(p.x[i]);
        pi[i] = static_cast<R>(p.pi[i]);
        s[i] = static_cast<R>(p.s[i]);
        w[i] = static_cast<R>(p.omega[i]);
    }
    R a[9], b[9];
    const R *par = m->par;
    if (name == "rhs") return m->rhs(par, pi, a), std::vector<std::vector<R>>{{a, a + 3}};
    if (name == "energy") return {{m->energy(par, pi)}};
    if (name == "casimir") return {{m->casimir(par, pi)}};
    if (name == "omega") return m->omega(par, pi, a), std::vector<std::vector<R>>{{a, a + 3}};
    if (name == "cayley") return m->cayley(par, x, a), std::vector<std::vector<R>>{{a, a + 9}};
    if (name == "coadjoint_cayley") return m->coadjoint_cayley(par, x, pi, a), std::vector<std::vector<R>>{{a, a + 3}};
    if (name == "ls_residual") return m->ls_residual(par, x, pi, dt, a, b), std::vector<std::vector<R>>{{a, a + 3}, {b, b + 9}};
    if (name == "ls_newton") return m->ls_newton(par, x, pi, dt, a, b), std::vector<std::vector<R>>{{a, a + 4}, {b, b + 4}};
    if (name == "mk_residual") return m->mk_residual(par, x, pi, dt, a), std::vector<std::vector<R>>{{a, a + 3}};
    if (name == "mk_jacobian") return m->mk_jacobian(par, x, pi, dt, a), std::vector<std::vector<R>>{{a, a + 9}};
    if (name == "mk_jacobian0") return m->mk_jacobian0(par, pi, dt, a), std::vector<std::vector<R>>{{a, a + 9}};
    if (name == "omega_dot") return m->omega_dot(par, pi, a), std::vector<std::vector<R>>{{a, a + 3}};
    if (name == "mrp_rate") return m->mrp_rate(par, s, w, a), std::vector<std::vector<R>>{{a, a + 3}};
    cr_assert_fail("no adapter for kernel %s", name.c_str());
    return {};
}

template <class M>
bool has_kernel(const M *m, const std::string &name)
{
    if (name == "rhs") return m->rhs;
    if (name == "energy") return m->energy;
    if (name == "casimir") return m->casimir;
    if (name == "omega") return m->omega;
    if (name == "cayley") return m->cayley;
    if (name == "coadjoint_cayley") return m->coadjoint_cayley;
    if (name == "ls_residual") return m->ls_residual;
    if (name == "ls_newton") return m->ls_newton;
    if (name == "mk_residual") return m->mk_residual;
    if (name == "mk_jacobian") return m->mk_jacobian;
    if (name == "mk_jacobian0") return m->mk_jacobian0;
    if (name == "omega_dot") return m->omega_dot;
    if (name == "mrp_rate") return m->mrp_rate;
    return false;
}

// Normwise error of one output array relative to its magnitude (see absolute_form), exactly.
template <class R>
double error_of(const std::vector<R> &c, const std::vector<numeric> &ref, const std::vector<numeric> &mag)
{
    numeric num = 0, den = 0;
    for (size_t j = 0; j < ref.size(); ++j) {
        if (!std::isfinite(static_cast<double>(c[j]))) return INFINITY;
        numeric e = abs(exact_r(c[j]) - ref[j]);
        if (e > num) num = e;
        if (mag[j] > den) den = mag[j];
    }
    return den.is_zero() ? as_double(num) : as_double(num / den);
}

struct scene_case {
    sok3::scene sc;
    sok3::derivation d;
    std::vector<sok3::kernel> ks;
    std::vector<point> points;
    std::vector<reference> refs;
};

const sok3::derivation &symbolic()
{
    static const sok3::derivation d = sok3::derive();
    return d;
}

scene_case prepare(const std::string &name)
{
    scene_case c;
    c.sc = sok3::load_scene(std::string(SOK3_SOURCE_DIR) + "/scenes/" + name + ".toml");
    c.d = sok3::specialise(symbolic(), c.sc.inertia, c.sc.gains);
    c.ks = sok3::kernels_for(c.d, c.sc.dynamics, c.sc.attitude);
    rng g{0x5eed0000u + name.size()};
    while (static_cast<int>(c.points.size()) < kPoints) {
        point p;
        for (int i = 0; i < 3; ++i) {
            p.x[i] = g.uniform(-1, 1);
            p.pi[i] = g.uniform(-2, 2);
            p.s[i] = g.uniform(-1, 1);
            p.omega[i] = g.uniform(-3, 3);
        }
        p.dt = g.uniform(1.0 / 64, 1.0 / 4);
        // Stay off the Cayley pole (indefinite K): near det = 0 the kernels are ill-conditioned
        // and a relative bound would measure the conditioning, not the code.
        double det = 1;
        for (int i = 0; i < 3; ++i) det += 0.25 * as_double(ex_to<numeric>(evalf(c.d.killing(i, i)))) * p.x[i] * p.x[i];
        if (std::fabs(det) < 0.1) continue;
        c.points.push_back(p);
    }
    for (const point &p : c.points) c.refs.push_back(evaluate(c.d, c.ks, p));
    return c;
}

const scene_case &cached(const std::string &name)
{
    static std::map<std::string, scene_case> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, prepare(name)).first;
    return it->second;
}

// Bounds on the error relative to the magnitude: each kernel output is at most ~100 roundings
// deep, so 100 unit roundoffs of the type (a kernel printed with a wrong or truncated constant
// is off by far more). Measured worst cases are printed by the test.
template <class R>
double bound();
template <>
double bound<double>() { return 100 * 0x1p-53; }
template <>
double bound<long double>() { return 100 * 0x1p-64; }
#ifdef SOK3_HAVE_FLOAT128
template <>
double bound<sok3_float128>() { return 100 * 0x1p-113; }
#endif

// A kernel output that later outputs are written in (kernel_output::binds, e.g. the Newton
// iterate y of ls_newton): the later outputs are referenced at the values the kernel computed,
// so that each part is charged for its own arithmetic (the update at y / y4 is ill-conditioned
// near the Cayley pole of the new iterate, which is not the code's error).
template <class R>
void rebind(const scene_case &c, const sok3::kernel &k, const point &p, const std::vector<std::vector<R>> &out,
            std::vector<std::vector<numeric>> &ref, std::vector<std::vector<numeric>> &mag)
{
    bool bound = false;
    exmap mk = substitution(p);
    const ex det = c.d.cayley_det.subs(mk);
    mk[sym().det] = det;
    exmap mkabs;
    for (const auto &kv : mk) mkabs[kv.first] = abs(ex_to<numeric>(kv.second));
    const sok3::digits_guard guard(40);
    for (size_t o = 0; o < k.outputs.size(); ++o) {
        const sok3::kernel_output &ko = k.outputs[o];
        for (const auto &st : ko.stages) { /* later outputs may use any earlier stage */
            mk[st.first] = st.second.subs(mk);
            mkabs[st.first] = absolute_form(expand(st.second)).subs(mkabs).evalf();
        }
        if (bound) {
            for (size_t j = 0; j < ko.exprs.size(); ++j) {
                ref[o][j] = ex_to<numeric>(ex_to<numeric>(ko.exprs[j].subs(mk)).evalf());
                mag[o][j] = ex_to<numeric>(absolute_form(expand(ko.exprs[j])).subs(mkabs).evalf());
            }
        }
        if (!ko.binds.empty()) {
            bound = true;
            for (size_t j = 0; j < ko.binds.size(); ++j) {
                mk[ko.binds[j]] = exact_r(out[o][j]);
                mkabs[ko.binds[j]] = abs(exact_r(out[o][j]));
            }
        }
    }
}

// The new iterate y / y4 of ls_newton is near the Cayley pole (indefinite K): as for the sampled
// x (prepare), |det(1 - X^K/2)| below a tenth of its magnitude 1 + sum |g_i| x_i^2 / 4.
template <class M, class R>
bool near_pole(const M *m, const std::vector<R> &y)
{
    double den = static_cast<double>(y[3]) * static_cast<double>(y[3]), mag = den;
    for (int i = 0; i < 3; ++i) {
        const double t = static_cast<double>(m->gdiag[i]) / 4 * static_cast<double>(y[i]) * static_cast<double>(y[i]);
        den += t;
        mag += std::fabs(t);
    }
    return std::fabs(den) < 0.1 * mag;
}

template <class M, class R>
void check_model(const scene_case &c, const M *m, const char *label)
{
    cr_assert(m != nullptr);
    int kernels = 0;
    for (const sok3::kernel &k : c.ks) {
        cr_assert(has_kernel(m, k.name), "%s: kernel %s missing from the descriptor", label, k.name.c_str());
        double worst = 0;
        int skipped = 0;
        for (size_t i = 0; i < c.points.size(); ++i) {
            std::vector<std::vector<R>> out = call<M, R>(m, k.name, c.points[i]);
            std::vector<std::vector<numeric>> ref = c.refs[i].outputs.at(k.name);
            std::vector<std::vector<numeric>> mag = c.refs[i].magnitudes.at(k.name);
            rebind(c, k, c.points[i], out, ref, mag);
            if (k.name == "ls_newton" && near_pole(m, out[0])) {
                out.resize(1); /* the update at a new iterate on the Cayley pole: its conditioning */
                ref.resize(1);
                mag.resize(1);
                ++skipped;
            }
            cr_assert_eq(out.size(), ref.size());
            for (size_t o = 0; o < out.size(); ++o) {
                const double e = error_of(out[o], ref[o], mag[o]);
                if (!(e <= worst)) worst = e;
            }
        }
        std::fprintf(stderr, "  %-28s %-22s worst relative error %.3g over %d points%s\n", label, k.name.c_str(), worst,
                     static_cast<int>(c.points.size()), skipped ? " (the update: off the new iterate's pole)" : "");
        cr_expect(skipped * 10 < static_cast<int>(c.points.size()), "%s: %s: %d of the points near the pole", label,
                  k.name.c_str(), skipped);
        cr_expect(worst <= bound<R>(), "%s: kernel %s: relative error %.3g exceeds %.1g", label, k.name.c_str(), worst,
                  bound<R>());
        ++kernels;
    }
    cr_assert_gt(kernels, 3);
}

void check_scene(const std::string &name)
{
    const scene_case &c = cached(name);
    const sok3_model *m = sok3_scene_find(name.c_str());
    cr_assert(m, "scene %s not compiled in", name.c_str());
    check_model<sok3_model, double>(c, m, (name + " double").c_str());
}

void check_parametric(const std::string &name)
{
    const scene_case &c = cached(name);
    const sok3_model *spec = sok3_scene_find(name.c_str());
    cr_assert(spec);
    sok3_model m;
    std::vector<double> par(sok3_parametric.npar);
    cr_assert_eq(sok3_model_bind(&m, spec->inertia, spec->gains, par.data(), par.size()), SOK3_OK);
    // The parametric model computes what the scene asked for, and more.
    check_model<sok3_model, double>(c, &m, (name + " parametric").c_str());
}

}  // namespace

TestSuite(kernels, .timeout = 600);

Test(kernels, paper_s4_matches_exact_evaluation) { check_scene("paper_s4"); }
Test(kernels, free_body_matches_exact_evaluation) { check_scene("free_body"); }
Test(kernels, stabilized_s7_matches_exact_evaluation) { check_scene("stabilized_s7"); }
Test(kernels, three_gains_matches_exact_evaluation) { check_scene("three_gains"); }
Test(kernels, definite_k_matches_exact_evaluation) { check_scene("definite_k"); }

Test(kernels, parametric_bound_to_paper_s4_matches_exact_evaluation) { check_parametric("paper_s4"); }
Test(kernels, parametric_bound_to_three_gains_matches_exact_evaluation) { check_parametric("three_gains"); }
Test(kernels, parametric_bound_to_definite_k_matches_exact_evaluation) { check_parametric("definite_k"); }

Test(kernels, long_double_kernels_match_exact_evaluation)
{
    const scene_case &c = cached("stabilized_s7");
    check_model<sok3_model_l, long double>(c, &sok3_stabilized_s7_l, "stabilized_s7 long double");
}

#ifdef SOK3_HAVE_FLOAT128
Test(kernels, float128_kernels_match_exact_evaluation)
{
    const scene_case &c = cached("stabilized_s7");
    check_model<sok3_model_q, sok3_float128>(c, &sok3_stabilized_s7_q, "stabilized_s7 float128");
}
#endif
