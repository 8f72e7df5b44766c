// sok3gen: symbolic certificates of a derivation. Each is an exact identity in the kernel
// variables (and, for the parametric derivation, in I_i and eps_i); a failure is a generator
// error (main.cpp refuses to write anything).
#include "derive.hpp"
#include <chrono>
#include <cstdio>
#include <cstdlib>

using namespace GiNaC;

namespace sok3 {

namespace {

bool zero_matrix(const matrix &m)
{
    for (unsigned i = 0; i < m.rows(); ++i)
        for (unsigned j = 0; j < m.cols(); ++j)
            if (!is_zero_identity(m(i, j))) return false;
    return true;
}

matrix gradient(const ex &f, const symbol v[3])
{
    return column(f.diff(v[0]), f.diff(v[1]), f.diff(v[2]));
}

ex dot(const matrix &a, const matrix &b) { return (a.transpose().mul(b))(0, 0); }

// e, written over the symbol D of the kernels, vanishes at D = det: times D^power it is a
// polynomial, expanded to zero after the substitution (much faster than rational normalisation
// in six parameters; is_zero_identity when parameters stay in denominators).
bool vanishes_at_det(const ex &e, const ex &det, int power)
{
    const ex dsym = model_symbols::get().det;
    const ex poly = expand(expand(e * pow(dsym, power)).subs(dsym == det));
    return poly.is_zero() || is_zero_identity(poly);
}

}  // namespace

std::vector<certificate> certify(const derivation &d)
{
    const model_symbols &s = model_symbols::get();
    std::vector<certificate> out;
    auto last = std::chrono::steady_clock::now();
    auto add = [&](const char *name, const char *statement, const char *source, bool ok, const std::string &note = "") {
        out.push_back({name, statement, source, ok, note});
        auto now = std::chrono::steady_clock::now();
        if (getenv("SOK3_CERT_TIMES")) fprintf(stderr, "%s %.3f\n", name, std::chrono::duration<double>(now - last).count());
        last = now;
    };
    const matrix pi = column(s.pi[0], s.pi[1], s.pi[2]);
    const matrix x = column(s.x[0], s.x[1], s.x[2]);
    const matrix one = ex_to<matrix>(unit_matrix(3));
    const ex det = d.cayley_det;

    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = ok && zero_matrix(d.basis[i].transpose().mul(d.kmat).add(d.kmat.mul(d.basis[i])));
    add("basis_in_so_k", "E_i^T Kmat + Kmat E_i = 0 for i = 1, 2, 3", "(10), MATH 1", ok);

    ok = true;
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) {
            matrix br = d.basis[i].mul(d.basis[j]).sub(d.basis[j].mul(d.basis[i]));
            for (unsigned k = 0; k < 3; ++k) br = br.sub(d.basis[k].mul_scalar(d.structure[k][i][j]));
            ok = ok && zero_matrix(br);
        }
    add("brackets_expand_in_basis", "[E_i, E_j] = C^k_ij E_k for all i, j", "MATH 1, bracket", ok);

    ok = true;
    for (unsigned k = 0; k < 3; ++k)
        for (unsigned i = 0; i < 3; ++i)
            for (unsigned j = 0; j < 3; ++j) {
                int eps = (i == j || j == k || i == k) ? 0 : ((j + 3 - i) % 3 == 1 ? 1 : -1);
                ok = ok && is_zero_identity(d.structure[k][i][j] - eps * d.kmat(k, k));
            }
    add("structure_constants_are_eps_ijk_k_k", "C^k_ij = eps_ijk k_k", "(14), MATH 1", ok);

    ok = true;
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j)
            for (unsigned k = 0; k < 3; ++k)
                for (unsigned m = 0; m < 3; ++m) {
                    ex acc = 0;
                    for (unsigned l = 0; l < 3; ++l)
                        acc += d.structure[l][i][j] * d.structure[m][l][k] + d.structure[l][j][k] * d.structure[m][l][i] +
                               d.structure[l][k][i] * d.structure[m][l][j];
                    ok = ok && is_zero_identity(acc);
                }
    add("jacobi_identity", "C^l_ij C^m_lk + C^l_jk C^m_li + C^l_ki C^m_lj = 0", "MATH 1", ok);

    {
        matrix g(3, 3);
        const ex dk = d.kmat.determinant();
        const matrix kinv = d.kmat.inverse();
        ok = zero_matrix(d.killing.sub(kinv.mul_scalar(dk)));
    }
    add("killing_metric_is_det_k_kinv", "g = -1/2 Tr(ad ad) = det(Kmat) Kmat^-1 = diag(k2 k3, k1 k3, k1 k2)",
        "MATH 1, Killing", ok);

    {
        // K is a Casimir: grad K . ad*_y pi = 0 for every y (here y = x, free symbols).
        const matrix gk = gradient(d.casimir, s.pi);
        matrix adstar(3, 1);
        for (unsigned b = 0; b < 3; ++b) {
            ex acc = 0;
            for (unsigned a = 0; a < 3; ++a)
                for (unsigned c = 0; c < 3; ++c) acc += d.structure[c][a][b] * x(a, 0) * pi(c, 0);
            adstar(b, 0) = acc;
        }
        add("casimir_is_a_casimir", "grad K . ad*_y pi = 0 for all y, pi", "(7), MATH 1 (12)", is_zero_identity(dot(gk, adstar)));
        matrix cross = d.kmat.mul(pi);
        add("coadjoint_is_kpi_cross_y", "ad*_y pi = (Kmat pi) x y", "MATH 1 (13)",
            zero_matrix(adstar.sub(hat(cross(0, 0), cross(1, 0), cross(2, 0)).mul(x))));
    }

    add("rhs_is_forced_euler", "ad*_{S^-1 pi} pi = (a_i pi_j pi_k + N_i)_i with N of (4)", "(2), (4), MATH 1 (5)",
        zero_matrix(d.rhs.sub(d.euler_rhs)));
    add("energy_is_conserved", "dH/dt = grad H . rhs = 0", "(8), MATH 0",
        is_zero_identity(dot(gradient(d.energy, s.pi), d.rhs)));
    add("casimir_is_conserved", "dK/dt = grad K . rhs = 0", "(7), MATH 0",
        is_zero_identity(dot(gradient(d.casimir, s.pi), d.rhs)));

    {
        const matrix y = hat(s.x[0], s.x[1], s.x[2]).mul(d.kmat);
        const ex quad = (x.transpose().mul(d.killing).mul(x))(0, 0);
        const ex dplus = one.add(y.mul_scalar(numeric(1, 2))).determinant();
        add("cayley_det_is_one_plus_quarter_xgx", "det(1 - X^K/2) = det(1 + X^K/2) = 1 + x^T g x / 4",
            "MATH 1, Cayley pole", is_zero_identity(det - 1 - quad / 4) && is_zero_identity(dplus - det));
    }
    add("cayley_is_in_so_k_group", "cay(X^K)^T Kmat cay(X^K) = Kmat (as num^T Kmat num = det^2 Kmat)", "(21), MATH 1",
        zero_matrix(d.cayley_num.transpose().mul(d.kmat).mul(d.cayley_num).sub(d.kmat.mul_scalar(det * det))));
    add("c_is_inverse_of_cayley", "C(X) cay(X^K) = 1, i.e. C(X) = cay(-X^K)", "MATH 1a",
        zero_matrix(d.cminus_num.mul(d.cayley_num).sub(one.mul_scalar(det * det))));
    add("c_is_in_so_k_group", "C(X)^T Kmat C(X) = Kmat", "MATH 1a (K conserved)",
        zero_matrix(d.cminus_num.transpose().mul(d.kmat).mul(d.cminus_num).sub(d.kmat.mul_scalar(det * det))));
    add("fixed_point", "C(X)^T x = x", "(30), MATH 1a (H conserved)",
        zero_matrix(d.cminus_num.transpose().mul(x).sub(x.mul_scalar(det))));
    {
        // C(X) pi - pi = (Kmat pb) x x with pb = (pi + C(X) pi)/2, for every x: at a root of F,
        // x = dt S^-1 pb and the step is the implicit midpoint rule.
        const matrix cpi = d.cminus_num.mul(pi).mul_scalar(pow(det, -1));  // C(X) pi
        const matrix kpb = d.kmat.mul(pi.add(cpi)).mul_scalar(numeric(1, 2));
        add("cayley_step_is_midpoint_form", "C(X) pi - pi = (Kmat pb) x x, pb = (pi + C(X) pi)/2", "MATH 1a, equivalence",
            zero_matrix(cpi.sub(pi).sub(hat(kpb(0, 0), kpb(1, 0), kpb(2, 0)).mul(x))));
    }

    // F and DF are written over the symbol D = det(x): dF/dx_j = dF/dx_j|_D + dF/dD ddet/dx_j.
    // Times D^2 the difference is a polynomial, which must expand to zero at D = det; this
    // polynomial proof is much faster than rational normalisation in six parameters.
    {
        // The kernels' forms against the definitions: C(X) pi = 2 w - pi and F of (31).
        const matrix cpi = d.cminus_num.mul(pi).mul_scalar(pow(det, -1));
        add("coadjoint_is_two_w_minus_pi", "C(X) pi = 2 (1 + X^K/2)^-1 pi - pi", "MATH 1a",
            zero_matrix(ex_to<matrix>(d.full(d.coadjoint)).sub(cpi)));
        const matrix f31 = d.smat.mul(x).sub(pi.add(cpi).mul_scalar(s.dt / 2));
        add("ls_residual_is_31", "F(X) = S x - dt/2 (pi + C(X) pi)", "(31), MATH 1a",
            zero_matrix(ex_to<matrix>(d.full(d.ls_f)).sub(f31)));
    }
    auto jacobian_matches = [&](const matrix &f, const matrix &df) {
        const symbol &dsym = s.det;
        for (unsigned i = 0; i < 3; ++i)
            for (unsigned j = 0; j < 3; ++j) {
                const ex total = f(i, 0).diff(s.x[j]) + f(i, 0).diff(dsym) * det.diff(s.x[j]);
                if (!vanishes_at_det(df(i, j) - total, det, 2)) return false;
            }
        return true;
    };
    add("ls_jacobian_is_derivative", "DF = S - dt/4 (1 + X^K/2)^-1 hat(Kmat (pi + C pi)) equals dF/dx", "MATH 1a",
        jacobian_matches(d.ls_f, d.ls_df));
    {
        // The Newton kernel (derive.hpp): Cayley-Hamilton for adj(1 + X^K/2), the scaled system,
        // Cramer's rule, and the momentum update at a homogeneous iterate.
        const matrix a = hat(s.x[0], s.x[1], s.x[2]).mul(d.kmat);
        const matrix mplus = one.add(a.mul_scalar(numeric(1, 2)));
        add("plus_adjugate_by_cayley_hamilton", "adj(1 + X^K/2) = D - X^K/2 + (X^K)^2/4, D = det(1 - X^K/2)", "MATH 1, Cayley pole",
            zero_matrix(d.plus_adj.sub(one.mul_scalar(det)).add(a.mul_scalar(numeric(1, 2))).sub(a.mul(a).mul_scalar(numeric(1, 4)))));
        // Over the symbol D (as the kernels compute them): times D both differences are
        // polynomials that must vanish at D = det.
        const ex dsym = s.det;
        auto all_vanish = [&](const matrix &m) {
            for (unsigned i = 0; i < m.rows(); ++i)
                for (unsigned j = 0; j < m.cols(); ++j)
                    if (!vanishes_at_det(m(i, j), det, 1)) return false;
            return true;
        };
        const matrix g_scaled = mplus.mul(d.ls_df).mul_scalar(dsym);
        const matrix r_scaled = d.newton_g.mul(x).sub(mplus.mul(d.ls_f).mul_scalar(dsym));
        add("newton_system_is_scaled_ls_jacobian",
            "G = D (1 + X^K/2) DF and r = G x - D (1 + X^K/2) F, so G x_new = r is x_new = x - DF^-1 F", "MATH 1a",
            all_vanish(d.newton_g.sub(g_scaled)) && all_vanish(d.newton_r.sub(r_scaled)));
        matrix ga(3, 3), gb(3, 1);
        for (unsigned i = 0; i < 3; ++i) {
            gb(i, 0) = symbol("b" + std::to_string(i));
            for (unsigned j = 0; j < 3; ++j) ga(i, j) = symbol("a" + std::to_string(i) + std::to_string(j));
        }
        const matrix z = cramer(ga, gb);
        const matrix az = ga.mul(column(z(0, 0), z(1, 0), z(2, 0)));
        add("cramer_solves_3x3", "a adj(a) b = det(a) b and the first-row expansion is det(a), for a generic 3x3 a", "linear algebra",
            zero_matrix(az.sub(gb.mul_scalar(z(3, 0)))) && is_zero_identity(z(3, 0) - ga.determinant()));
        exmap to_x;
        for (int i = 0; i < 3; ++i) to_x[s.y[i]] = s.y[3] * s.x[i];
        const matrix cpi = d.cminus_num.mul(pi).mul_scalar(pow(det, -1));
        add("homogeneous_update_is_coadjoint_cayley",
            "at y = y4 x: pi + (-y4 u + v/2)/den = C(X) pi and den = y4^2 det(1 - X^K/2)", "MATH 1a",
            zero_matrix(ex_to<matrix>(unstaged(unstaged(d.homog_update, d.update_stages), d.newton_stages).subs(to_x)).sub(cpi)) &&
                is_zero_identity(d.homog_den.subs(to_x) - s.y[3] * s.y[3] * det));
    }
    add("mk_residual_is_sinv_ls_residual", "F_MK = S^-1 F_LS", "(50), MATH 1b", zero_matrix(ex_to<matrix>(d.full(d.mk_f.sub(d.sinv.mul(d.ls_f))))));
    add("mk_jacobian_is_derivative", "S^-1 DF_LS equals dF_MK/dx", "MATH 1b", jacobian_matches(d.mk_f, d.mk_df));
    {
        const matrix kpi = d.kmat.mul(pi);
        const matrix closed = one.sub(d.sinv.mul(hat(kpi(0, 0), kpi(1, 0), kpi(2, 0))).mul_scalar(s.dt / 2));
        add("mk_jacobian0_is_corrected_52", "dF_MK/dx at x = 0 equals 1 - dt/2 S^-1 hat(Kmat pi) (the sign of (52) flipped)",
            "(52), MATH 1", zero_matrix(d.mk_df0.sub(closed)));
    }
    {
        // s = q/(1 - q4), q_dot = 1/2 q (x) (omega, 0) (scalar last), then q expressed through s:
        // q = 2 s/(1 + |s|^2), q4 = (|s|^2 - 1)/(|s|^2 + 1).
        symbol q[4] = {symbol("q1"), symbol("q2"), symbol("q3"), symbol("q4")};
        const ex w[3] = {s.omega[0], s.omega[1], s.omega[2]};
        // (u, u4) (x) (w, 0) = (u4 w + u x w, -u . w)
        ex qdot[4];
        qdot[0] = (q[3] * w[0] + q[1] * w[2] - q[2] * w[1]) / 2;
        qdot[1] = (q[3] * w[1] + q[2] * w[0] - q[0] * w[2]) / 2;
        qdot[2] = (q[3] * w[2] + q[0] * w[1] - q[1] * w[0]) / 2;
        qdot[3] = -(q[0] * w[0] + q[1] * w[1] + q[2] * w[2]) / 2;
        const ex ss = s.s[0] * s.s[0] + s.s[1] * s.s[1] + s.s[2] * s.s[2];
        exmap of_s{{q[3], (ss - 1) / (ss + 1)}};
        for (int i = 0; i < 3; ++i) of_s[q[i]] = 2 * s.s[i] / (ss + 1);
        ok = true;
        for (int i = 0; i < 3; ++i) {
            const ex si = q[i] / (1 - q[3]);
            ex rate = 0;
            for (int k = 0; k < 4; ++k) rate += si.diff(q[k]) * qdot[k];
            ok = ok && is_zero_identity(rate.subs(of_s) - d.mrp_rate(i, 0));
        }
        add("mrp_rate_from_quaternion_kinematics",
            "d/dt q/(1 - q4) under q_dot = 1/2 q (x) (omega, 0) equals -1/2 (1/2 (1 - s.s) 1 - hat(s) + s s^T) omega",
            "(57), (58) negated, MATH 1c", ok);
    }

    {
        // The exact flow, MATH 2b (exact.hpp). A scene is checked in its own case; the parametric
        // model for every odd index o and both signs sigma = sgn b_o (|b_i| = sigma_i b_i), the
        // identities it needs at run time whatever the case.
        const exact_flow &f = d.flow;
        const exact_symbols &e = exact_symbols::get();
        const bool run_time = f.kind == exact_flow::run_time;
        auto Z = [&](const ex &v) { return exact_zero(v, f.b_values); };
        std::vector<exact_form> forms;
        for (const exact_form &fm : f.forms) {
            forms.push_back(at_sign(fm, 1));
            if (run_time) forms.push_back(at_sign(fm, -1));
        }
        const std::string na = f.kind == exact_flow::blow_up || f.kind == exact_flow::degenerate
                                   ? std::string("not applicable to this scene, case ") + exact_case_name(f.kind) +
                                         ": the symbolic model's check stands"
                                   : "";
        const ex a[3] = {1 / d.inertia[2] - 1 / d.inertia[1], 1 / d.inertia[0] - 1 / d.inertia[2], 1 / d.inertia[1] - 1 / d.inertia[0]};
        const ex eb[3] = {1 - d.gains[0], 1 - d.gains[1], 1 - d.gains[2]};

        ok = true;
        for (unsigned i = 0; i < 3; ++i)
            ok = ok && Z(d.rhs(i, 0) - f.b[i] * pi((i + 1) % 3, 0) * pi((i + 2) % 3, 0)) && Z(f.b[i] - eb[i] * a[i]);
        add("exact_flow_rhs_is_b_pi_pi", "rhs_i = b_i pi_j pi_k (i, j, k cyclic) with b_i = eb_i a_i", "MATH 0, MATH 2b", ok);

        // The classification: the sign pattern, |b_i| and the definitions of A and B.
        ok = true;
        auto form_is_defined = [&](const exact_form &fm) {
            const unsigned o = fm.o, p = fm.p, q = fm.q;
            bool r = o < 3 && p < q && q < 3 && o != p && o != q && (fm.sigma.is_equal(1) || fm.sigma.is_equal(-1));
            if (!r) return false;
            for (unsigned i = 0; i < 3; ++i) r = r && Z(fm.absb[i] - (i == o ? fm.sigma : -fm.sigma) * f.b[i]);
            r = r && Z(fm.absprod - fm.absb[0] * fm.absb[1] * fm.absb[2]);
            const ex vo = pi(o, 0) * pi(o, 0) / fm.absb[o];
            return r && Z(fm.a_of_pi - vo - pi(p, 0) * pi(p, 0) / fm.absb[p]) &&
                   Z(fm.b_of_pi - vo - pi(q, 0) * pi(q, 0) / fm.absb[q]);
        };
        for (const exact_form &fm : forms) ok = ok && form_is_defined(fm);
        if (run_time) {
            ok = ok && forms.size() == 6;
            for (unsigned k = 0; k < forms.size(); ++k) ok = ok && forms[k].o == k / 2;
        } else {
            int sg[3] = {0, 0, 0};
            std::vector<unsigned> zero;
            for (unsigned i = 0; i < 3; ++i) {
                if (!exact_sign(f.b[i], sg[i])) {
                    ok = false;
                    break;
                }
                ok = ok && Z(f.absb[i] - sg[i] * f.b[i]);
                if (sg[i] == 0) zero.push_back(i);
            }
            ok = ok && Z(f.absprod - f.absb[0] * f.absb[1] * f.absb[2]);
            if (f.kind == exact_flow::bounded) {
                ok = ok && forms.size() == 1 && zero.empty() && f.sigma.is_equal(forms[0].sigma);
                if (ok)
                    ok = f.sigma.is_equal(sg[forms[0].o]) && sg[forms[0].p] == -sg[forms[0].o] && sg[forms[0].q] == -sg[forms[0].o];
            } else if (f.kind == exact_flow::blow_up) {
                ok = ok && forms.empty() && zero.empty() && sg[0] == sg[1] && sg[1] == sg[2] && f.sigma.is_equal(sg[0]);
            } else {
                ok = ok && forms.empty() && !zero.empty() && zero == f.zero;
            }
        }
        add("exact_flow_case_is_sign_pattern",
            "the case is the sign pattern of b: (a) mixed, o the index whose sign is held once, p < q the other two, sigma = sgn b_o; "
            "(b) one sign; (c) some b_i = 0; abs(b_i) = sigma_i b_i, A = pi_o^2/abs(b_o) + pi_p^2/abs(b_p), B = pi_o^2/abs(b_o) + pi_q^2/abs(b_q)",
            "MATH 2b", ok, run_time ? "parametric: o = 1, 2, 3 and sigma = +-1; the case is chosen at run time from I and eps" : "");

        ok = true;
        for (const exact_form &fm : forms)
            ok = ok && Z(d.energy - fm.map(0, 0) * fm.a_of_pi - fm.map(0, 1) * fm.b_of_pi) &&
                 Z(d.casimir - fm.map(1, 0) * fm.a_of_pi - fm.map(1, 1) * fm.b_of_pi);
        add("exact_flow_map_is_h_k", "H(pi) = h_A A(pi) + h_B B(pi) and K(pi) = k_A A(pi) + k_B B(pi) for every pi: the map (A, B) -> (H, K)",
            "MATH 2b", ok, na);

        ok = true;
        for (const exact_form &fm : forms) {
            const unsigned p = fm.p, q = fm.q;
            const ex e123 = eb[0] * eb[1] * eb[2];
            ok = ok && Z(2 * fm.map(0, 0) + fm.sigma * f.b[p] / d.smat(p, p)) &&
                 Z(2 * fm.map(0, 1) + fm.sigma * f.b[q] / d.smat(q, q)) &&
                 Z(2 * fm.map(1, 0) + fm.sigma * e123 * a[p]) && Z(2 * fm.map(1, 1) + fm.sigma * e123 * a[q]);
        }
        add("exact_flow_map_is_formula", "2H = -sigma (b_p/S_p A + b_q/S_q B), 2K = -sigma eb1 eb2 eb3 (a_p A + a_q B)", "MATH 2b", ok, na);

        ok = true;
        for (const exact_form &fm : forms) {
            const matrix id2 = ex_to<matrix>(unit_matrix(2));
            const matrix r = fm.inverse.mul(fm.map).sub(id2);
            for (unsigned i = 0; i < 4; ++i) ok = ok && Z(r(i / 2, i % 2));
            const ex dp = pi(fm.p, 0) * pi(fm.p, 0) / fm.absb[fm.p] - pi(fm.q, 0) * pi(fm.q, 0) / fm.absb[fm.q];
            ok = ok && Z(fm.sep_h * d.energy + fm.sep_k * d.casimir - fm.a_of_pi + fm.b_of_pi) && Z(fm.a_of_pi - fm.b_of_pi - dp);
        }
        add("exact_flow_map_inverse",
            "the inverse map (H, K) -> (A, B) inverts it, and D = A - B = pi_p^2/abs(b_p) - pi_q^2/abs(b_q) = d_H H + d_K K", "MATH 2b", ok, na);

        ok = true;
        for (const exact_form &fm : forms) {
            // (-1)^o (o counted from 1) = a_o / (1/I_p - 1/I_q)
            const unsigned o = fm.o, p = fm.p, q = fm.q;
            const ex e123 = eb[0] * eb[1] * eb[2], c = 2 * fm.sigma * (o % 2 ? 1 : -1);
            ok = ok && Z(a[o] - (o % 2 ? 1 : -1) * (1 / d.inertia[p] - 1 / d.inertia[q])) && Z(fm.inverse(0, 0) + c / (a[o] * a[p])) &&
                 Z(fm.inverse(0, 1) - c / (e123 * a[o] * a[p] * d.inertia[q])) && Z(fm.inverse(1, 0) - c / (a[o] * a[q])) &&
                 Z(fm.inverse(1, 1) + c / (e123 * a[o] * a[q] * d.inertia[p])) &&
                 Z(fm.sep_h - c * e123 / (eb[o] * f.b[p] * f.b[q])) && Z(fm.sep_k + c / (eb[o] * f.b[p] * f.b[q] * d.inertia[o]));
        }
        add("exact_flow_inverse_is_formula",
            "A = 2 sigma (-1)^o (K/I_q - E H)/(E a_o a_p), B = 2 sigma (-1)^o (E H - K/I_p)/(E a_o a_q), "
            "D = 2 sigma (-1)^o (E I_o H - K)/(eb_o b_p b_q I_o), E = eb1 eb2 eb3, (-1)^o a_o = 1/I_p - 1/I_q",
            "MATH 2b", ok, na);

        ok = true;
        for (const exact_form &fm : forms) {
            const jacobi_form &jp = fm.pos, &jn = fm.neg;
            const ex A = e.A, B = e.B;
            ok = ok && jp.sn == fm.o && jp.cn == fm.q && jp.dn == fm.p && jn.sn == fm.o && jn.cn == fm.p && jn.dn == fm.q;
            for (int k = 0; k < 2 && ok; ++k) {
                const jacobi_form &j = k ? jn : jp;
                const ex x = k ? B : A, y = k ? A : B;  // (A, B) for D > 0, swapped for D < 0
                ok = Z(j.m - y / x) && Z(j.mc - (x - y) / x) && Z(j.m + j.mc - 1) &&
                     Z(j.lambda2 - fm.absprod * x) && Z(j.delta2 - fm.absb[j.dn] * x) &&
                     Z(j.gamma2 - fm.absb[j.cn] * y) && Z(j.alpha_factor - f.b[fm.o]) &&
                     Z(j.alpha_factor * j.alpha_factor * j.delta2 * j.gamma2 / j.lambda2 - fm.absb[fm.o] * y);
            }
        }
        add("exact_flow_modulus",
            "D > 0: m = B/A, mc = D/A, lambda^2 = abs(b1 b2 b3) A, delta^2 = abs(b_p) A, gamma^2 = abs(b_q) B, alpha = b_o delta gamma / lambda, "
            "alpha^2 = abs(b_o) B; D < 0: the same with p <-> q and A <-> B (m = A/B, mc = -D/B)",
            "MATH 2b", ok, na);

        // The closed form against the model's rhs, in the symbols sn, cn, dn and delta, gamma,
        // lambda of known squares (jacobi_reduce), d/dt = lambda d/du.
        auto solves = [&](const jacobi_form &j) {
            const matrix P = jacobi_pi(j), dP = jacobi_pi_du(j);
            exmap at;
            for (unsigned i = 0; i < 3; ++i) at[s.pi[i]] = P(i, 0);
            for (unsigned i = 0; i < 3; ++i)
                if (!jacobi_zero(e.lambda * dP(i, 0) - d.rhs(i, 0).subs(at), j, f.b_values)) return false;
            return true;
        };
        ok = true;
        for (const exact_form &fm : forms) ok = ok && solves(fm.pos);
        add("exact_flow_solves_ode",
            "D > 0: Pi = (alpha sn, gamma cn, delta dn) on the axes (o, q, p), u = lambda t + u0, solves Pi_dot = rhs(Pi) "
            "(sn' = cn dn, cn' = -sn dn, dn' = -m sn cn)",
            "MATH 2b", ok, na);
        ok = true;
        for (const exact_form &fm : forms) ok = ok && solves(fm.neg);
        add("exact_flow_swapped_solves_ode", "D < 0: Pi = (alpha sn, gamma cn, delta dn) on the axes (o, p, q), A <-> B, solves Pi_dot = rhs(Pi)",
            "MATH 2b", ok, na);

        auto conserves = [&](const exact_form &fm, const jacobi_form &j) {
            const matrix P = jacobi_pi(j), dP = jacobi_pi_du(j);
            exmap at;
            for (unsigned i = 0; i < 3; ++i) at[s.pi[i]] = P(i, 0);
            const matrix gh = ex_to<matrix>(gradient(d.energy, s.pi).subs(at)), gk = ex_to<matrix>(gradient(d.casimir, s.pi).subs(at));
            auto zero = [&](const ex &v) { return jacobi_zero(v, j, f.b_values); };
            return zero(dot(gh, dP)) && zero(dot(gk, dP)) && zero(fm.a_of_pi.subs(at) - e.A) && zero(fm.b_of_pi.subs(at) - e.B) &&
                   zero(d.energy.subs(at) - fm.map(0, 0) * e.A - fm.map(0, 1) * e.B) &&
                   zero(d.casimir.subs(at) - fm.map(1, 0) * e.A - fm.map(1, 1) * e.B);
        };
        ok = true;
        for (const exact_form &fm : forms) ok = ok && conserves(fm, fm.pos) && conserves(fm, fm.neg);
        add("exact_flow_conserves_h_k",
            "on both closed forms dH/du = dK/du = 0, A(Pi(u)) = A, B(Pi(u)) = B, and H, K equal the map's values "
            "(with sn^2 + cn^2 = 1, dn^2 + m sn^2 = 1)",
            "MATH 2b", ok, na);
    }
    return out;
}

}  // namespace sok3
