// sok3gen: the symbolic derivation of the SO_K(3) machinery (MATH.md sections 0-1).
//
// Everything is derived from definitions: the quadratic form K (7) and its Hessian Kmat,
// the basis E_i = hat(e_i) Kmat, brackets expanded in that basis, the Killing metric from
// traces of ad, the coadjoint action, the Cayley map over its determinant, the Lewis-Simo and
// Munthe-Kaas residuals. derive() is called once with the symbols I_i, eps_i (the parametric
// model) and specialise() substitutes a scene's exact numbers.
#pragma once

#include <ginac/ginac.h>

#include "exact.hpp"

#include <string>
#include <vector>

namespace sok3 {

// The symbols of the derivation, created once so that every derivation shares them.
struct model_symbols {
    GiNaC::symbol inertia[3];  // I_i
    GiNaC::symbol gains[3];    // eps_i
    GiNaC::symbol x[3];        // algebra coordinates of the Cayley argument (X = x^K)
    GiNaC::symbol pi[3];       // body angular momentum (Pi_n in a step)
    GiNaC::symbol dt;          // step size
    GiNaC::symbol s[3];        // modified Rodrigues parameters
    GiNaC::symbol omega[3];    // body angular velocity
    GiNaC::symbol det;         // named intermediate "det" = det(1 - X^K/2), see derivation
    GiNaC::symbol y[4];        // homogeneous coordinates of a Newton iterate: x = (y1, y2, y3) / y4
    static const model_symbols &get();
    GiNaC::lst parameters() const;  // {I1, I2, I3, eps1, eps2, eps3}
};

// Named intermediates of a kernel: (symbol, value) in evaluation order; a value may use the
// symbols of earlier stages. unstaged() substitutes them back (last first).
using stage_list = std::vector<std::pair<GiNaC::ex, GiNaC::ex>>;
GiNaC::ex unstaged(const GiNaC::ex &e, const stage_list &stages);
GiNaC::matrix unstaged(const GiNaC::matrix &m, const stage_list &stages);

// The residuals and Jacobians are written over the named intermediate `det` (the symbol D),
// so that kernels compute the Cayley determinant once, divide once and monitor it for the pole;
// full() substitutes its polynomial in x.
struct derivation {
    GiNaC::ex inertia[3], gains[3];  // symbols (parametric) or the scene's exact numbers
    GiNaC::ex casimir, energy;       // K(pi) (7), H(pi) (8)
    GiNaC::matrix kmat{3, 3};        // Hessian of K
    GiNaC::matrix smat{3, 3};        // S = diag(I_i eb_i), the Legendre map (6)
    GiNaC::matrix sinv{3, 3};        // S^-1
    GiNaC::matrix basis[3];          // E_i = hat(e_i) Kmat
    GiNaC::ex structure[3][3][3];    // C^k_ij, stored [k][i][j]: [E_i, E_j] = C^k_ij E_k
    GiNaC::matrix killing{3, 3};     // g_ab = -1/2 Tr(ad_a ad_b)
    GiNaC::matrix rhs{3, 1};         // ad*_{S^-1 pi} pi  (12),(15) corrected
    GiNaC::matrix euler_rhs{3, 1};   // (2) + (4) written out, for the certificate
    GiNaC::ex cayley_det;            // det(1 - X^K/2) = det(1 + X^K/2), a polynomial in x
    GiNaC::matrix cayley_num{3, 3};  // cay(X^K)  = cayley_num / cayley_det   (21)
    GiNaC::matrix cminus_num{3, 3};  // C(X) = cay(-X^K) = cminus_num / cayley_det   (MATH 1a)
    GiNaC::matrix plus_adj{3, 3};    // adj(1 + X^K/2): (1 + X^K/2)^-1 = plus_adj / cayley_det
    GiNaC::matrix midpoint{3, 1};    // w = (1 + X^K/2)^-1 pi = (pi + C(X) pi)/2, over det
    GiNaC::matrix coadjoint{3, 1};   // C(X) pi = 2 w - pi
    GiNaC::matrix ls_f{3, 1};        // F(X; pi, dt) = S x - dt/2 (pi + C(X) pi)        (31)
    GiNaC::matrix ls_df{3, 3};       // DF = S - dt/4 (1 + X^K/2)^-1 hat(Kmat (pi + C pi)), written over w
    // One Lewis-Simo Newton iteration x_new = x - DF^-1 F, solved in the scaled form G x_new = r
    // with G = D (1 + X^K/2) DF and r = G x - D (1 + X^K/2) F (the same iterate; both polynomial
    // in x and D, no division). newton_g and newton_r are the full forms (for the certificates);
    // the kernel computes them through named stages (u = x^K pi, v = x^K u, D w, q, G, r), each
    // a temporary, in the order of newton_stages, and newton_y = (adj(G) r, det G) by Cramer's
    // rule in the stage symbols: x_new = y / y4.
    GiNaC::matrix newton_g{3, 3};
    GiNaC::matrix newton_r{3, 1};
    stage_list newton_stages;
    GiNaC::matrix newton_y{4, 1};
    // The momentum update C(X) pi at x = y / y4 over one division, in the symbols y:
    // update = pi + (v/2 - y4 u) / den with the stages u = hat(y) Kmat pi, v = hat(y) Kmat u, and
    // den = y4^2 det(1 - X^K/2) = y4^2 + y^T g y / 4 (the pole monitor of x_new).
    stage_list update_stages;
    GiNaC::matrix homog_update{3, 1};
    GiNaC::ex homog_den;
    GiNaC::matrix mk_f{3, 1};        // (50) with the mean-value discrete gradient (48)
    GiNaC::matrix mk_df{3, 3};       // dF_MK/dx
    GiNaC::matrix mk_df0{3, 3};      // DF_MK(0), (52) corrected
    GiNaC::matrix omega{3, 1};       // I^-1 pi
    GiNaC::matrix omega_dot{3, 1};   // I^-1 rhs(pi)
    GiNaC::matrix mrp_rate{3, 1};    // s_dot for s = q/(1 - q4), MATH 1c
    exact_flow flow;                 // the exact flow classified, MATH 2b (exact.hpp)

    GiNaC::ex full(const GiNaC::ex &e) const;  // e with D replaced by cayley_det
};

// The derivation in the parameter symbols.
derivation derive();
// The parametric derivation with I, eps replaced by exact numbers (normalised entry by entry).
derivation specialise(const derivation &d, const GiNaC::ex inertia[3], const GiNaC::ex gains[3]);

struct certificate {
    std::string name;       // snake_case identifier
    std::string statement;  // what is checked, in words and formulas
    std::string source;     // MATH.md / paper reference
    bool passed;
    std::string note = {};  // a scene's check that does not apply ("case b: ..."), for the audit
};

// Checks every identity symbolically; never throws for a failed identity (passed = false).
std::vector<certificate> certify(const derivation &d);

// True when e simplifies to zero (rational-function normal form).
bool is_zero_identity(const GiNaC::ex &e);

// Small helpers shared with the emitter and the tests.
GiNaC::matrix hat(const GiNaC::ex &a, const GiNaC::ex &b, const GiNaC::ex &c);
GiNaC::matrix column(const GiNaC::ex &a, const GiNaC::ex &b, const GiNaC::ex &c);
// Cramer's rule for a 3x3 system a z = b, unexpanded (the emitter shares the cofactors):
// returns (adj(a) b, det a), so z = (first three) / (fourth) when det a != 0.
GiNaC::matrix cramer(const GiNaC::matrix &a, const GiNaC::matrix &b);

}  // namespace sok3
