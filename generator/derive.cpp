// sok3gen: the derivation (see derive.hpp). Equation numbers: (n) the paper, "MATH x" MATH.md.
#include "derive.hpp"

#include <map>
#include <stdexcept>
#include <string>

using namespace GiNaC;

namespace sok3 {

const model_symbols &model_symbols::get()
{
    static const model_symbols s = [] {
        model_symbols m;
        const char *in[3] = {"I1", "I2", "I3"}, *ep[3] = {"eps1", "eps2", "eps3"};
        for (int i = 0; i < 3; ++i) {
            m.inertia[i] = symbol(in[i]);
            m.gains[i] = symbol(ep[i]);
            m.x[i] = symbol("x" + std::to_string(i + 1));
            m.pi[i] = symbol("pi" + std::to_string(i + 1));
            m.s[i] = symbol("s" + std::to_string(i + 1));
            m.omega[i] = symbol("omega" + std::to_string(i + 1));
        }
        for (int i = 0; i < 4; ++i) m.y[i] = symbol("y" + std::to_string(i + 1));
        m.dt = symbol("dt");
        m.det = symbol("D");
        return m;
    }();
    return s;
}

lst model_symbols::parameters() const
{
    return lst{inertia[0], inertia[1], inertia[2], gains[0], gains[1], gains[2]};
}

matrix hat(const ex &a, const ex &b, const ex &c)
{
    // hat(v) w = v x w
    return matrix{{0, -c, b}, {c, 0, -a}, {-b, a, 0}};
}

matrix column(const ex &a, const ex &b, const ex &c) { return matrix{{a}, {b}, {c}}; }

bool is_zero_identity(const ex &e) { return normal(expand(e)).is_zero(); }

ex unstaged(const ex &e, const stage_list &stages)
{
    ex r = e;
    for (auto it = stages.rbegin(); it != stages.rend(); ++it) r = r.subs(it->first == it->second);
    return r;
}

matrix unstaged(const matrix &m, const stage_list &stages)
{
    matrix r(m.rows(), m.cols());
    for (unsigned i = 0; i < m.rows(); ++i)
        for (unsigned j = 0; j < m.cols(); ++j) r(i, j) = unstaged(m(i, j), stages);
    return r;
}

matrix cramer(const matrix &a, const matrix &b)
{
    // cof(i, j) = (-1)^(i+j) minor_ij; adj = cof^T; det by the first row.
    matrix cof(3, 3);
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) {
            const unsigned r0 = (i + 1) % 3, r1 = (i + 2) % 3, c0 = (j + 1) % 3, c1 = (j + 2) % 3;
            cof(i, j) = a(r0, c0) * a(r1, c1) - a(r0, c1) * a(r1, c0);
        }
    matrix out(4, 1);
    for (unsigned i = 0; i < 3; ++i) out(i, 0) = cof(0, i) * b(0, 0) + cof(1, i) * b(1, 0) + cof(2, i) * b(2, 0);
    out(3, 0) = a(0, 0) * cof(0, 0) + a(0, 1) * cof(0, 1) + a(0, 2) * cof(0, 2);
    return out;
}

namespace {

// The symbol of a kernel stage (derive.hpp), one per name and index for the whole run.
ex stage_symbol(const std::string &name, unsigned i)
{
    static std::map<std::string, symbol> table;
    const std::string key = name + std::to_string(i + 1);
    auto it = table.find(key);
    if (it == table.end()) it = table.emplace(key, symbol(key)).first;
    return it->second;
}

matrix identity3() { return ex_to<matrix>(unit_matrix(3)); }

// vee(M) for skew M: the v with hat(v) = M.
matrix vee(const matrix &m) { return column(m(2, 1), m(0, 2), m(1, 0)); }

matrix adjugate(const matrix &m)
{
    // adj(M)_ij = (-1)^(i+j) minor_ji; exact and free of divisions, so adj(M) M = det(M) 1.
    matrix a(3, 3);
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) {
            unsigned r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            a(i, j) = expand(m(r0, c0) * m(r1, c1) - m(r0, c1) * m(r1, c0));
        }
    return a;
}

// An entry in the normal form the emitter starts from: expanded, collected as a polynomial in
// the kernel variables with parameter-only coefficients (so that the parametric emitter can
// hoist each coefficient into the bound parameter block).
ex tidy(const ex &e)
{
    const model_symbols &s = model_symbols::get();
    lst vars;
    for (int i = 0; i < 3; ++i) vars.append(s.x[i]);
    for (int i = 0; i < 3; ++i) vars.append(s.pi[i]);
    for (int i = 0; i < 3; ++i) vars.append(s.s[i]);
    for (int i = 0; i < 3; ++i) vars.append(s.omega[i]);
    vars.append(s.dt);
    return collect(expand(e), vars, true);
}

matrix tidy(const matrix &m)
{
    matrix r(m.rows(), m.cols());
    for (unsigned i = 0; i < m.rows(); ++i)
        for (unsigned j = 0; j < m.cols(); ++j) r(i, j) = tidy(m(i, j));
    return r;
}

matrix scaled(const matrix &m, const ex &c) { return m.mul_scalar(c); }

// Build the composite quantities (residuals, Jacobians, rates) from the base quantities. Used by
// derive() and, on the specialised base quantities, by specialise(), so both share one
// structure.
void assemble(derivation &d)
{
    const model_symbols &s = model_symbols::get();
    const matrix pi = column(s.pi[0], s.pi[1], s.pi[2]);
    const matrix x = column(s.x[0], s.x[1], s.x[2]);
    const ex inv_det = pow(s.det, -1);

    // C(X) = (1 + Y/2)^-1 (1 - Y/2) = 2 (1 + Y/2)^-1 - 1, so with w = (1 + Y/2)^-1 pi =
    // plus_adj pi / det: C(X) pi = 2 w - pi and pi + C(X) pi = 2 w (certified against the
    // definition). The kernels are written over w: fewer operations and roundings than
    // cminus_num pi / det.
    const matrix w = scaled(d.plus_adj.mul(pi), inv_det);
    d.midpoint = w;
    // The update as pi + increment: (plus_adj - det 1) has no constant term, so the increment
    // 2 (w - pi) = 2 (plus_adj - det 1) pi / det is O(x) and carries round-off relative to itself,
    // not to |pi|; only the final addition rounds at the size of pi (long runs drift less).
    const matrix incr = tidy(d.plus_adj.sub(ex_to<matrix>(unit_matrix(3)).mul_scalar(d.cayley_det)));
    const matrix c_pi = pi.add(scaled(incr.mul(pi), 2 * inv_det));
    d.coadjoint = c_pi;
    // Lewis-Simo, MATH 1a: F(X) = S x - dt/2 (pi + C(X) pi) = S x - dt w.
    d.ls_f = d.smat.mul(x).sub(scaled(w, s.dt));
    // DF = S - dt/4 (1 + X^K/2)^-1 hat(Kmat (pi + C(X) pi)) = S - dt/2 (1 + X^K/2)^-1 hat(Kmat w)
    const matrix v = d.kmat.mul(w);
    d.ls_df = d.smat.sub(scaled(d.plus_adj.mul(hat(v(0, 0), v(1, 0), v(2, 0))), s.dt / 2 * inv_det));

    // One Newton iteration of Lewis-Simo in the scaled form (see derive.hpp). With A = X^K =
    // hat(x) Kmat, Cayley-Hamilton (A^3 = -(x^T g x) A) gives adj(1 + A/2) = D - A/2 + A^2/4
    // (certified), so D w = adj(1 + A/2) pi = D pi - u/2 + v/4 with u = A pi, v = A u, and with
    // q = dt/2 Kmat D w:
    //   G = D (1 + A/2) DF = D S + D/2 A S - hat(q),
    //   r = G x - D (1 + A/2) F = dt D pi + x cross q   (the A S x and hat(q) x terms cancel).
    {
        const ex dsym = s.det;
        const matrix a = hat(s.x[0], s.x[1], s.x[2]).mul(d.kmat);  // A = X^K
        stage_list &st = d.newton_stages;
        st.clear();
        auto stage = [&](const char *name, unsigned i, const ex &value) {
            const ex sym = stage_symbol(name, i);
            st.push_back({sym, value});
            return sym;
        };
        // Kmat is diagonal: Kmat v is a stage of its own, so that x^K v = x cross (Kmat v) costs a
        // cross product (and Kmat pi is shared with the update below).
        const matrix hx = hat(s.x[0], s.x[1], s.x[2]);
        matrix kp(3, 1), u(3, 1), ku(3, 1), v(3, 1), dw(3, 1), hk(3, 1), q(3, 1), g(3, 3), r(3, 1);
        for (unsigned i = 0; i < 3; ++i) kp(i, 0) = stage("kp", i, d.kmat(i, i) * s.pi[i]);
        const matrix au = hx.mul(kp);
        for (unsigned i = 0; i < 3; ++i) u(i, 0) = stage("u", i, au(i, 0));
        for (unsigned i = 0; i < 3; ++i) ku(i, 0) = stage("ku", i, d.kmat(i, i) * u(i, 0));
        const matrix av = hx.mul(ku);
        for (unsigned i = 0; i < 3; ++i) v(i, 0) = stage("v", i, av(i, 0));
        for (unsigned i = 0; i < 3; ++i) dw(i, 0) = stage("dw", i, dsym * s.pi[i] - u(i, 0) / 2 + v(i, 0) / 4);
        for (unsigned i = 0; i < 3; ++i) hk(i, 0) = stage("hk", i, s.dt / 2 * d.kmat(i, i));
        for (unsigned i = 0; i < 3; ++i) q(i, 0) = stage("q", i, hk(i, 0) * dw(i, 0));
        const matrix gv = d.smat.mul_scalar(dsym).add(a.mul(d.smat).mul_scalar(dsym / 2)).sub(hat(q(0, 0), q(1, 0), q(2, 0)));
        for (unsigned i = 0; i < 3; ++i)
            for (unsigned j = 0; j < 3; ++j) g(i, j) = stage("g", 3 * i + j, gv(i, j));
        const matrix rv = pi.mul_scalar(dsym * s.dt).add(hat(s.x[0], s.x[1], s.x[2]).mul(q));
        for (unsigned i = 0; i < 3; ++i) r(i, 0) = stage("r", i, rv(i, 0));
        d.newton_y = cramer(g, r);
        d.newton_g = unstaged(g, st);
        d.newton_r = unstaged(r, st);
        // C(X) pi = pi + 2 (adj(1 + A/2) - D) pi / D = pi - (u - v/2) / D at x = y / y4, times y4^2.
        stage_list &us = d.update_stages;
        us.clear();
        const matrix yv = column(s.y[0], s.y[1], s.y[2]);
        const matrix hy = hat(s.y[0], s.y[1], s.y[2]);
        matrix uy(3, 1), kuy(3, 1), vy(3, 1);
        const matrix auy = hy.mul(kp);  // Kmat pi: the Newton stage kp
        for (unsigned i = 0; i < 3; ++i) {
            uy(i, 0) = stage_symbol("uy", i);
            us.push_back({uy(i, 0), auy(i, 0)});
        }
        for (unsigned i = 0; i < 3; ++i) {
            kuy(i, 0) = stage_symbol("kuy", i);
            us.push_back({kuy(i, 0), d.kmat(i, i) * uy(i, 0)});
        }
        const matrix avy = hy.mul(kuy);
        for (unsigned i = 0; i < 3; ++i) {
            vy(i, 0) = stage_symbol("vy", i);
            us.push_back({vy(i, 0), avy(i, 0)});
        }
        d.homog_den = tidy(s.y[3] * s.y[3] + (yv.transpose().mul(d.killing).mul(yv))(0, 0) / 4);
        const ex inv = pow(d.homog_den, -1);
        d.homog_update = pi.add(vy.mul_scalar(numeric(1, 2)).sub(uy.mul_scalar(s.y[3])).mul_scalar(inv));
    }

    // Munthe-Kaas (46)-(50): sigma_1 = dt * mean-value discrete gradient (48) of h(P) = 1/2 P S^-1 P,
    // grad h(P) = S^-1 P, integrated in the placeholder momenta p0 (= P0) and p1 (= P1(sigma)).
    symbol t("t"), p0[3] = {symbol("p01"), symbol("p02"), symbol("p03")},
                   p1[3] = {symbol("p11"), symbol("p12"), symbol("p13")};
    matrix path(3, 1);
    for (unsigned i = 0; i < 3; ++i) path(i, 0) = (1 - t) * p1[i] + t * p0[i];
    const matrix grad = d.sinv.mul(path);
    exmap to_state;
    for (unsigned i = 0; i < 3; ++i) {
        to_state[p0[i]] = s.pi[i];
        to_state[p1[i]] = c_pi(i, 0);
    }
    matrix f(3, 1);
    for (unsigned i = 0; i < 3; ++i) {
        ex mean = integral(t, 0, 1, grad(i, 0)).eval_integ();
        if (is_a<integral>(mean)) throw std::logic_error("discrete gradient: integral not evaluated");
        f(i, 0) = s.x[i] - s.dt * expand(mean).subs(to_state);
    }
    d.mk_f = f;
    d.mk_df = d.sinv.mul(d.ls_df);  // certified below to be dF_MK/dx
    // DF_MK(0) is the derivative of F_MK at sigma = 0, taken here from its definition.
    exmap at0{{s.x[0], 0}, {s.x[1], 0}, {s.x[2], 0}};
    matrix df0(3, 3);
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) df0(i, j) = tidy(normal(d.full(d.mk_f(i, 0)).diff(s.x[j]).subs(at0)));
    d.mk_df0 = df0;

    // Attitude, MATH 1c. Omega = I^-1 pi; its rate through the dynamics; MRP rate (corrected (58)).
    for (unsigned i = 0; i < 3; ++i) {
        d.omega(i, 0) = s.pi[i] / d.inertia[i];
        d.omega_dot(i, 0) = tidy(d.rhs(i, 0) / d.inertia[i]);
    }
    const matrix sv = column(s.s[0], s.s[1], s.s[2]);
    const matrix om = column(s.omega[0], s.omega[1], s.omega[2]);
    const ex ss = s.s[0] * s.s[0] + s.s[1] * s.s[1] + s.s[2] * s.s[2];
    const matrix b = scaled(identity3(), (1 - ss) / 2).sub(hat(s.s[0], s.s[1], s.s[2])).add(sv.mul(sv.transpose()));
    d.mrp_rate = tidy(scaled(b.mul(om), numeric(-1, 2)));
}

}  // namespace

ex derivation::full(const ex &e) const { return e.subs(model_symbols::get().det == cayley_det); }

derivation derive()
{
    const model_symbols &s = model_symbols::get();
    derivation d;
    ex eb[3];
    for (int i = 0; i < 3; ++i) {
        d.inertia[i] = s.inertia[i];
        d.gains[i] = s.gains[i];
        eb[i] = 1 - s.gains[i];  // MATH 0: eb_i = 1 - eps_i
    }
    const ex p1 = s.pi[0], p2 = s.pi[1], p3 = s.pi[2];
    // (7): the Casimir; Kmat is its Hessian.
    d.casimir = (eb[1] * eb[2] * p1 * p1 + eb[0] * eb[2] * p2 * p2 + eb[0] * eb[1] * p3 * p3) / 2;
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) d.kmat(i, j) = expand(d.casimir.diff(s.pi[i]).diff(s.pi[j]));
    // (6) corrected: the Legendre map S = diag(I_i eb_i); (8): H = 1/2 pi^T S^-1 pi.
    for (unsigned i = 0; i < 3; ++i) {
        d.smat(i, i) = expand(s.inertia[i] * eb[i]);
        d.sinv(i, i) = 1 / d.smat(i, i);
    }
    const matrix pi = column(p1, p2, p3);
    d.energy = expand((pi.transpose().mul(d.sinv).mul(pi))(0, 0) / 2);

    // (10): basis E_i = hat(e_i) Kmat of so_K(3).
    for (unsigned i = 0; i < 3; ++i) {
        matrix e(3, 1);
        e(i, 0) = 1;
        d.basis[i] = hat(e(0, 0), e(1, 0), e(2, 0)).mul(d.kmat);
    }
    // Structure constants: expand [E_i, E_j] in the basis. x -> hat(x) Kmat is injective when
    // Kmat is invertible, so the coordinates are vee([E_i, E_j] Kmat^-1); certify() checks the
    // expansion reproduces the bracket.
    const matrix kinv = d.kmat.inverse();
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) {
            matrix br = d.basis[i].mul(d.basis[j]).sub(d.basis[j].mul(d.basis[i]));
            matrix y = vee(br.mul(kinv));
            for (unsigned k = 0; k < 3; ++k) d.structure[k][i][j] = normal(y(k, 0));
        }
    // Killing metric g_ab = -1/2 Tr(ad_a ad_b) with (ad_a)_kj = C^k_aj.
    matrix ad[3];
    for (unsigned a = 0; a < 3; ++a) {
        ad[a] = matrix(3, 3);
        for (unsigned k = 0; k < 3; ++k)
            for (unsigned j = 0; j < 3; ++j) ad[a](k, j) = d.structure[k][a][j];
    }
    for (unsigned a = 0; a < 3; ++a)
        for (unsigned b = 0; b < 3; ++b) d.killing(a, b) = expand(-ad[a].mul(ad[b]).trace() / 2);

    // (12),(15) corrected (MATH 1, row (13)): pi_dot = ad*_xi pi with xi = grad H = S^-1 pi and
    // (ad*_X pi)_b = C^c_ab X_a pi_c.
    const matrix xi = d.sinv.mul(pi);
    for (unsigned b = 0; b < 3; ++b) {
        ex acc = 0;
        for (unsigned a = 0; a < 3; ++a)
            for (unsigned c = 0; c < 3; ++c) acc += d.structure[c][a][b] * xi(a, 0) * pi(c, 0);
        d.rhs(b, 0) = tidy(acc);
    }
    // (2)+(4) written out independently: a (3), torque N_i = -eps_i a_i pi_j pi_k.
    const ex a[3] = {1 / s.inertia[2] - 1 / s.inertia[1], 1 / s.inertia[0] - 1 / s.inertia[2],
                     1 / s.inertia[1] - 1 / s.inertia[0]};
    for (unsigned i = 0; i < 3; ++i) {
        const ex pj = pi((i + 1) % 3, 0), pk = pi((i + 2) % 3, 0);
        d.euler_rhs(i, 0) = a[i] * pj * pk - s.gains[i] * a[i] * pj * pk;
    }

    // Cayley map (21) on so_K(3) over its determinant: Y = x^K = hat(x) Kmat,
    // cay(Y) = (1 + Y/2)(1 - Y/2)^-1 = (1 + Y/2) adj(1 - Y/2) / det(1 - Y/2),
    // C(X) = cay(-Y) = (1 + Y/2)^-1 (1 - Y/2) = adj(1 + Y/2)(1 - Y/2) / det(1 + Y/2).
    const matrix y = hat(s.x[0], s.x[1], s.x[2]).mul(d.kmat);
    const matrix minus = identity3().sub(scaled(y, numeric(1, 2)));
    const matrix plus = identity3().add(scaled(y, numeric(1, 2)));
    d.cayley_det = tidy(minus.determinant());
    d.cayley_num = tidy(plus.mul(adjugate(minus)));
    d.plus_adj = tidy(adjugate(plus));
    d.cminus_num = tidy(d.plus_adj.mul(minus));
    assemble(d);
    d.flow = derive_exact_flow(d);
    return d;
}

derivation specialise(const derivation &p, const ex inertia[3], const ex gains[3])
{
    const model_symbols &s = model_symbols::get();
    exmap m;
    for (int i = 0; i < 3; ++i) {
        m[s.inertia[i]] = inertia[i];
        m[s.gains[i]] = gains[i];
    }
    auto sub = [&](const ex &e) { return tidy(normal(e.subs(m))); };
    auto subm = [&](const matrix &a) {
        matrix r(a.rows(), a.cols());
        for (unsigned i = 0; i < a.rows(); ++i)
            for (unsigned j = 0; j < a.cols(); ++j) r(i, j) = sub(a(i, j));
        return r;
    };
    derivation d;
    for (int i = 0; i < 3; ++i) {
        d.inertia[i] = inertia[i];
        d.gains[i] = gains[i];
    }
    d.casimir = sub(p.casimir);
    d.energy = sub(p.energy);
    d.kmat = subm(p.kmat);
    d.smat = subm(p.smat);
    d.sinv = subm(p.sinv);
    for (int i = 0; i < 3; ++i) d.basis[i] = subm(p.basis[i]);
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) d.structure[k][i][j] = sub(p.structure[k][i][j]);
    d.killing = subm(p.killing);
    d.rhs = subm(p.rhs);
    d.euler_rhs = subm(p.euler_rhs);
    d.cayley_det = sub(p.cayley_det);
    d.cayley_num = subm(p.cayley_num);
    d.cminus_num = subm(p.cminus_num);
    d.plus_adj = subm(p.plus_adj);
    assemble(d);
    d.flow = derive_exact_flow(d);
    return d;
}

}  // namespace sok3
