// sok3gen: the exact flow classified (see exact.hpp; MATH.md 2b).
#include "exact.hpp"

#include "derive.hpp"

#include <stdexcept>
#include <string>

using namespace GiNaC;

namespace sok3 {

const exact_symbols &exact_symbols::get()
{
    static const exact_symbols s{symbol("A"),      symbol("B"),     symbol("sn"),    symbol("cn"),
                                 symbol("dn"),     symbol("lambda"), symbol("delta"), symbol("gamma"),
                                 symbol("sigma"),  {symbol("b1"), symbol("b2"), symbol("b3")}};
    return s;
}

const char *exact_case_name(exact_flow::kind_t k)
{
    switch (k) {
    case exact_flow::bounded: return "a";
    case exact_flow::blow_up: return "b";
    case exact_flow::degenerate: return "c";
    case exact_flow::run_time: break;
    }
    return "parametric";
}

bool exact_sign(const ex &c, int &sign)
{
    if (normal(c).is_zero()) {
        sign = 0;
        return true;
    }
    const long digits = Digits;
    Digits = 60;
    const ex v = c.evalf();
    Digits = digits;
    if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real()) return false;
    const numeric &n = ex_to<numeric>(v);
    if (abs(n) < numeric(1, 10).power(40)) return false;
    sign = n.csgn();
    return true;
}

namespace {

// The closed form with dn on axis p, cn on q (MATH 2b): at u = 0, Pi = gamma e_q + delta e_p,
// so the definitions of A and B (here x and y: (A, B) for D > 0, (B, A) for D < 0) give the
// squared amplitudes; the three components of Pi' = b_i Pi_j Pi_k under sn' = cn dn,
// cn' = -sn dn, dn' = -m sn cn then require lambda alpha = b_o gamma delta,
// -lambda gamma = b_q alpha delta and -lambda delta m = b_p alpha gamma.
jacobi_form jacobi(const ex b[3], const ex absb[3], unsigned o, unsigned p, unsigned q, const ex &x, const ex &y)
{
    jacobi_form j;
    j.sn = o;
    j.cn = q;
    j.dn = p;
    j.delta2 = normal(absb[p] * x);
    j.gamma2 = normal(absb[q] * y);
    j.alpha_factor = b[o];
    j.lambda2 = normal(-b[o] * b[q] * j.delta2);
    j.m = normal(-b[o] * b[p] * j.gamma2 / j.lambda2);
    j.mc = normal(1 - j.m);
    return j;
}

exact_form make_form(const derivation &d, const ex b[3], unsigned o, const ex &sigma, const exmap &values)
{
    const model_symbols &s = model_symbols::get();
    const exact_symbols &e = exact_symbols::get();
    exact_form f;
    f.o = o;
    f.p = o == 0 ? 1 : 0;
    f.q = o == 2 ? 1 : 2;
    f.sigma = sigma;
    ex sg[3], inv_abs[3];
    for (unsigned i = 0; i < 3; ++i) {
        sg[i] = i == o ? sigma : -sigma;
        f.absb[i] = expand(sg[i] * b[i]);
        inv_abs[i] = sg[i] / b[i];  // 1/|b_i| (sigma^2 = 1)
    }
    f.absprod = normal(sigma * b[0] * b[1] * b[2]);  // sigma^3 = sigma
    const ex po = s.pi[o], pp = s.pi[f.p], pq = s.pi[f.q];
    f.a_of_pi = po * po * inv_abs[o] + pp * pp * inv_abs[f.p];
    f.b_of_pi = po * po * inv_abs[o] + pq * pq * inv_abs[f.q];
    // H and K are sums of squares: write Pi_o^2 = |b_o| w, Pi_p^2 = |b_p| (A - w),
    // Pi_q^2 = |b_q| (B - w) (w = Pi_o^2/|b_o|) and read off the coefficients of A and B; that
    // w drops out is the certificate exact_flow_map_is_h_k.
    const symbol w("w");
    ex sq[3];
    sq[o] = f.absb[o] * w;
    sq[f.p] = f.absb[f.p] * (e.A - w);
    sq[f.q] = f.absb[f.q] * (e.B - w);
    const ex quad[2] = {expand(d.energy), expand(d.casimir)};
    for (unsigned r = 0; r < 2; ++r) {
        ex in_ab = 0;
        for (unsigned i = 0; i < 3; ++i) in_ab += quad[r].coeff(s.pi[i], 2) * sq[i];
        in_ab = expand(in_ab);
        f.map(r, 0) = normal(in_ab.coeff(e.A, 1));
        f.map(r, 1) = normal(in_ab.coeff(e.B, 1));
    }
    // The map is sigma times a map free of sigma; (sigma M)^-1 = sigma M^-1.
    if (is_a<symbol>(sigma))
        f.inverse = ex_to<matrix>(ex(f.map).subs(sigma == 1)).inverse().mul_scalar(sigma);
    else
        f.inverse = f.map.inverse();
    // Parametric: the inverse and D in I, eps (the symbols b_i replaced), factored.
    auto tidy = [&](const ex &v) { return values.empty() ? normal(v) : factor(normal(v.subs(values))); };
    for (unsigned i = 0; i < 2; ++i)
        for (unsigned k = 0; k < 2; ++k) f.inverse(i, k) = tidy(f.inverse(i, k));
    f.sep_h = tidy(f.inverse(0, 0) - f.inverse(1, 0));
    f.sep_k = tidy(f.inverse(0, 1) - f.inverse(1, 1));
    f.pos = jacobi(b, f.absb, o, f.p, f.q, e.A, e.B);
    f.neg = jacobi(b, f.absb, o, f.q, f.p, e.B, e.A);
    return f;
}

ex reduce_square(const ex &e, const symbol &x, const ex &x2)
{
    const ex ee = expand(e);
    if (!ee.has(x)) return ee;
    const int lo = ee.ldegree(x), hi = ee.degree(x);
    ex r = 0;
    for (int k = lo; k <= hi; ++k) {
        const ex c = ee.coeff(x, k);
        if (c.is_zero()) continue;
        const int half = k >= 0 ? k / 2 : -((1 - k) / 2);  // floor(k/2)
        r += c * pow(x2, half) * pow(x, k - 2 * half);
    }
    return expand(r);
}

jacobi_form jacobi_at(const jacobi_form &j, const exmap &m)
{
    jacobi_form r = j;
    for (ex *v : {&r.gamma2, &r.delta2, &r.lambda2, &r.alpha_factor, &r.m, &r.mc}) *v = normal(v->subs(m));
    return r;
}

}  // namespace

exact_flow derive_exact_flow(const derivation &d)
{
    const model_symbols &s = model_symbols::get();
    exact_flow f;
    for (unsigned i = 0; i < 3; ++i) {
        const ex pj = s.pi[(i + 1) % 3], pk = s.pi[(i + 2) % 3];
        f.b[i] = normal(expand(d.rhs(i, 0)).coeff(pj, 1).coeff(pk, 1));
    }
    if (is_a<symbol>(d.inertia[0])) {
        // In the symbols b_i: the forms stay short, and their identities are checked in b before
        // b is replaced by its value in I, eps.
        const exact_symbols &e = exact_symbols::get();
        f.kind = exact_flow::run_time;
        for (unsigned i = 0; i < 3; ++i) f.b_values[e.b[i]] = f.b[i];
        const ex bs[3] = {e.b[0], e.b[1], e.b[2]};
        for (unsigned o = 0; o < 3; ++o) f.forms.push_back(make_form(d, bs, o, e.sigma, f.b_values));
        return f;
    }
    int sign[3];
    for (unsigned i = 0; i < 3; ++i) {
        if (!exact_sign(f.b[i], sign[i])) throw std::logic_error("exact flow: cannot decide the sign of b" + std::to_string(i + 1));
        f.absb[i] = normal(sign[i] * f.b[i]);
        if (sign[i] == 0) f.zero.push_back(i);
    }
    f.absprod = normal(f.absb[0] * f.absb[1] * f.absb[2]);
    if (!f.zero.empty()) {
        f.kind = exact_flow::degenerate;
        f.sigma = 0;
    } else if (sign[0] == sign[1] && sign[1] == sign[2]) {
        f.kind = exact_flow::blow_up;
        f.sigma = sign[0];
    } else {
        f.kind = exact_flow::bounded;
        const unsigned o = sign[0] == sign[1] ? 2 : sign[0] == sign[2] ? 1 : 0;
        f.sigma = sign[o];
        f.forms.push_back(make_form(d, f.b, o, f.sigma, {}));
    }
    return f;
}

exact_form at_sign(const exact_form &f, int sg)
{
    const symbol &sigma = exact_symbols::get().sigma;
    if (!f.sigma.has(sigma)) return f;
    const exmap m{{sigma, sg}};
    exact_form r = f;
    r.sigma = sg;
    for (unsigned i = 0; i < 3; ++i) r.absb[i] = normal(f.absb[i].subs(m));
    for (ex *v : {&r.absprod, &r.a_of_pi, &r.b_of_pi, &r.sep_h, &r.sep_k}) *v = normal(v->subs(m));
    for (unsigned i = 0; i < 2; ++i)
        for (unsigned k = 0; k < 2; ++k) {
            r.map(i, k) = normal(f.map(i, k).subs(m));
            r.inverse(i, k) = normal(f.inverse(i, k).subs(m));
        }
    r.pos = jacobi_at(f.pos, m);
    r.neg = jacobi_at(f.neg, m);
    return r;
}

matrix jacobi_pi(const jacobi_form &j)
{
    const exact_symbols &e = exact_symbols::get();
    matrix pi(3, 1);
    pi(j.sn, 0) = j.alpha_factor * e.delta * e.gamma / e.lambda * e.sn;
    pi(j.cn, 0) = e.gamma * e.cn;
    pi(j.dn, 0) = e.delta * e.dn;
    return pi;
}

matrix jacobi_pi_du(const jacobi_form &j)
{
    const exact_symbols &e = exact_symbols::get();
    const matrix pi = jacobi_pi(j);
    matrix r(3, 1);
    for (unsigned i = 0; i < 3; ++i)
        r(i, 0) = pi(i, 0).diff(e.sn) * e.cn * e.dn - pi(i, 0).diff(e.cn) * e.sn * e.dn - pi(i, 0).diff(e.dn) * j.m * e.sn * e.cn;
    return r;
}

namespace {
// e expanded, sum_n coeff_n vars[k]^n: every coefficient vanishes, as it is (an identity in the
// symbols b_i) or with the values substituted, only in the coefficients of the last variable
// (short sums of rational functions).
bool zero_coefficients(const ex &e, const std::vector<symbol> &vars, size_t k, const exmap &values)
{
    if (k == vars.size()) return e.is_zero() || normal(e).is_zero() || (!values.empty() && normal(e.subs(values)).is_zero());
    if (!e.has(vars[k])) return zero_coefficients(e, vars, k + 1, values);
    const int lo = e.ldegree(vars[k]), hi = e.degree(vars[k]);
    for (int n = lo; n <= hi; ++n)
        if (!zero_coefficients(e.coeff(vars[k], n), vars, k + 1, values)) return false;
    return true;
}
}  // namespace

bool jacobi_zero(const ex &e, const jacobi_form &j, const exmap &values)
{
    return exact_zero(jacobi_reduce(e, j), values);
}

bool exact_zero(const ex &e, const exmap &values)
{
    const exact_symbols &s = exact_symbols::get();
    const model_symbols &m = model_symbols::get();
    const std::vector<symbol> vars{s.sn, s.lambda, s.delta, s.gamma, s.A, s.B, m.pi[0], m.pi[1], m.pi[2]};
    return zero_coefficients(expand(e), vars, 0, values);
}

ex jacobi_reduce(const ex &e, const jacobi_form &j)
{
    const exact_symbols &s = exact_symbols::get();
    ex r = reduce_square(e, s.lambda, j.lambda2);
    r = reduce_square(r, s.delta, j.delta2);
    r = reduce_square(r, s.gamma, j.gamma2);
    r = reduce_square(r, s.cn, 1 - s.sn * s.sn);
    return reduce_square(r, s.dn, 1 - j.m * s.sn * s.sn);
}

}  // namespace sok3
