// sok3gen: the exact flow of the momentum, classified (MATH.md 2b). From the model's rhs,
// Pi_i' = b_i Pi_j Pi_k, the signs of b decide the case: (a) mixed signs, bounded orbits, the
// Jacobi closed form; (b) one sign, finite-time blow-up off the axes; (c) some b_i = 0. For
// case (a) the odd index o (the sign held once) and the other two p < q; the linear map
// (A, B) -> (H, K) with A = Pi_o^2/|b_o| + Pi_p^2/|b_p|, B = Pi_o^2/|b_o| + Pi_q^2/|b_q|, derived
// from the model's H and K, its inverse, and the closed forms for D = A - B > 0 and < 0. The
// parametric model cannot be classified (its signs depend on I, eps): it carries the case (a)
// data for each o = 1, 2, 3 with sigma = sgn b_o a symbol, and classifies at run time.
#pragma once

#include <ginac/ginac.h>

#include <vector>

namespace sok3 {

struct derivation;

// The symbols of the closed form: A, B, sn, cn, dn of u, lambda (du/dt), the amplitudes delta,
// gamma (only their squares are known), the sign sigma and the coefficients b1, b2, b3 of the
// parametric forms.
struct exact_symbols {
    GiNaC::symbol A, B, sn, cn, dn, lambda, delta, gamma, sigma, b[3];
    static const exact_symbols &get();
};

// Pi_sn = alpha sn(u|m), Pi_cn = gamma cn(u|m), Pi_dn = delta dn(u|m), u = lambda t + u0,
// alpha = alpha_factor delta gamma / lambda; squares and m in A and B.
struct jacobi_form {
    unsigned sn = 0, cn = 0, dn = 0;  // axes, 0-based
    GiNaC::ex gamma2, delta2, lambda2, alpha_factor, m, mc;
};

// Case (a) for one odd index o. A scene's form is in its numbers; the parametric forms are
// written in the symbols sigma and b1, b2, b3 (exact_symbols), the model's H and K in I, eps.
struct exact_form {
    unsigned o = 0, p = 1, q = 2;  // 0-based, p < q
    GiNaC::ex sigma;               // sgn b_o: 1, -1, or exact_symbols::sigma (parametric)
    GiNaC::ex absb[3];             // |b_i| = sigma_i b_i (sigma_o = sigma, sigma_p = sigma_q = -sigma)
    GiNaC::ex absprod;             // |b1 b2 b3|
    GiNaC::ex a_of_pi, b_of_pi;    // A and B as functions of pi
    GiNaC::matrix map{2, 2};       // (H, K)^T = map (A, B)^T, from the model's H and K
    GiNaC::matrix inverse{2, 2};   // (A, B)^T = inverse (H, K)^T
    GiNaC::ex sep_h, sep_k;        // D = A - B = sep_h H + sep_k K (its sign: the orbit's axis)
    jacobi_form pos, neg;          // the closed form for D > 0 (dn on p) and D < 0 (dn on q)
};

struct exact_flow {
    enum kind_t { bounded, blow_up, degenerate, run_time } kind = run_time;  // (a), (b), (c), parametric
    GiNaC::ex b[3];               // from the rhs: rhs_i = b_i pi_j pi_k
    std::vector<unsigned> zero;   // case (c): the i with b_i = 0
    GiNaC::ex sigma;              // case (a): sgn b_o; case (b): the common sign
    GiNaC::ex absb[3], absprod;   // scenes: |b_i|, |b1 b2 b3|
    std::vector<exact_form> forms;  // (a): the scene's one; run_time: o = 1, 2, 3
    GiNaC::exmap b_values;          // run_time: the symbols b_i -> b_i in I, eps (scenes: empty)
};

// The classification of a derivation (its rhs, energy and casimir; parametric when its inertia
// are symbols).
exact_flow derive_exact_flow(const derivation &d);

// A form with sigma replaced by sg (+1 or -1); a scene's form is returned as it is.
exact_form at_sign(const exact_form &f, int sg);

// The closed form Pi(u) of j (in sn, cn, dn, delta, gamma, lambda) and dPi/du by the rules
// sn' = cn dn, cn' = -sn dn, dn' = -m sn cn.
GiNaC::matrix jacobi_pi(const jacobi_form &j);
GiNaC::matrix jacobi_pi_du(const jacobi_form &j);
// e with lambda^2, delta^2, gamma^2, cn^2 and dn^2 replaced by their values in j (lambda2,
// delta2, gamma2, 1 - sn^2, 1 - m sn^2): a remainder of degree < 2 in each.
GiNaC::ex jacobi_reduce(const GiNaC::ex &e, const jacobi_form &j);
// True when jacobi_reduce(e, j), with the symbols b_i replaced by values (exact_flow::b_values),
// vanishes identically: coefficient by coefficient of its monomials in sn, lambda, delta, gamma,
// A, B, pi, each a rational function of the parameters.
bool jacobi_zero(const GiNaC::ex &e, const jacobi_form &j, const GiNaC::exmap &values);
// The same test without the reduction (e free of sn, cn, dn, lambda, delta, gamma).
bool exact_zero(const GiNaC::ex &e, const GiNaC::exmap &values);

const char *exact_case_name(exact_flow::kind_t k);

// The sign (-1, 0, 1) of an exact real constant (a scene's numbers may hold sqrt(2), Pi, cos(3/10)):
// 0 when it normalises to zero, else the sign of its value to 60 digits. False when c is not a
// real constant or its value is too close to zero to decide.
bool exact_sign(const GiNaC::ex &c, int &sign);  // "a", "b", "c", "parametric"

}  // namespace sok3
