// sok3gen: the kernel catalogue and the emission of a model (see emit.hpp).
#include "emit.hpp"

#include "audit.hpp"
#include "sok3/model.h"  // SOK3_NEEDS_* of sok3/methods.def

#include <algorithm>
#include <memory>
#include <sstream>
#include <stdexcept>

using namespace GiNaC;

namespace sok3 {

const char *const generator_version = "sok3gen 0.1";

namespace {

std::vector<ex> entries(const matrix &m)
{
    std::vector<ex> v;
    for (unsigned i = 0; i < m.rows(); ++i)
        for (unsigned j = 0; j < m.cols(); ++j) v.push_back(m(i, j));
    return v;
}

kernel_input vec_input(const std::string &name, const symbol *s)
{
    return {name, {s[0], s[1], s[2]}, false};
}

bool contains(const std::vector<std::string> &v, const std::string &s)
{
    return std::find(v.begin(), v.end(), s) != v.end();
}

// ls_newton's second output: next = pi + N / den with the stage den = y4^2 det(1 - X_new^K/2),
// which is also next[3] (the pole monitor of x_new).
kernel_output newton_update(const derivation &d)
{
    const model_symbols &s = model_symbols::get();
    static const symbol den("den");
    kernel_output o{"next", "C(X_new) pi and y4^2 det(1 - X_new^K/2), X_new = y / y4", {}, {}, d.update_stages};
    o.stages.push_back({den, d.homog_den});
    for (unsigned i = 0; i < 3; ++i) {
        const ex n = expand(normal((d.homog_update(i, 0) - s.pi[i]) * d.homog_den));
        const ex next = s.pi[i] + n * pow(den, -1);
        if (!normal(next.subs(den == d.homog_den) - d.homog_update(i, 0)).is_zero())
            throw std::logic_error("ls_newton: the update is not pi + N / den");
        o.exprs.push_back(next);
    }
    o.exprs.push_back(den);
    return o;
}

}  // namespace

std::vector<kernel> kernels_for(const derivation &d, const std::vector<std::string> &dynamics,
                                const std::vector<std::string> &attitude)
{
    const model_symbols &s = model_symbols::get();
    const kernel_input pi = vec_input("pi", s.pi), x = vec_input("x", s.x);
    const kernel_input dt{"dt", {s.dt}, true};
    const matrix inv_det_cayley = d.cayley_num.mul_scalar(pow(s.det, -1));
    const matrix &c_pi = d.coadjoint;
    std::vector<kernel> k;
    k.push_back({"rhs", "Right-hand side pi_dot = ad*_{S^-1 pi} pi = (Kmat pi) x (S^-1 pi): eq. (5) corrected, MATH 1.",
                 {pi}, {{"dpi", "pi_dot", entries(d.rhs)}}, false});
    k.push_back({"energy", "H(pi) = 1/2 pi^T S^-1 pi, eq. (8).", {pi}, {{"", "H", {d.energy}}}, false});
    k.push_back({"casimir", "K(pi) = 1/2 pi^T Kmat pi, eq. (7).", {pi}, {{"", "K", {d.casimir}}}, false});
    k.push_back({"omega", "Body angular velocity Omega = I^-1 pi.", {pi}, {{"omega", "Omega", entries(d.omega)}}, false});
    const bool ls = contains(dynamics, "lewis_simo"), mk = contains(dynamics, "munthe_kaas");
    if (ls || mk) {
        k.push_back({"cayley",
                     "a = cay(X^K) = (1 + X^K/2)(1 - X^K/2)^-1 in SO_K(3), row-major (eq. (21)); the configuration "
                     "update A_{n+1} = A_n cay(X^K). Returns det(1 - X^K/2) = 1 + x^T g x / 4 (zero on the Cayley pole).",
                     {x}, {{"a", "cay(X^K)", entries(inv_det_cayley)}}, true});
        k.push_back({"coadjoint_cayley",
                     "out = C(X) pi with C(X) = cay(-X^K) = (1 + X^K/2)^-1 (1 - X^K/2) = Ad*_{cay(X^K)}, computed as "
                     "2 (1 + X^K/2)^-1 pi - pi: the momentum update pi_{n+1} = C(X) pi_n (MATH 1a). Returns det(1 - X^K/2).",
                     {x, pi}, {{"out", "C(X) pi", entries(c_pi)}}, true});
    }
    if (ls)
        k.push_back({"ls_residual",
                     "Lewis-Simo residual F(X; pi, dt) = S x - dt/2 (pi + C(X) pi) (eq. (31), MATH 1a) and its analytic "
                     "Jacobian DF = S - dt/4 (1 + X^K/2)^-1 hat(Kmat (pi + C(X) pi)), row-major. Returns det(1 - X^K/2).",
                     {x, pi, dt}, {{"f", "F", entries(d.ls_f)}, {"dfdx", "DF", entries(d.ls_df)}}, true});
    if (ls) {
        std::vector<ex> ysyms(s.y, s.y + 4);
        k.push_back({"ls_newton",
                     "One Lewis-Simo Newton iteration from x (MATH 1a): x_new = x - DF^-1 F, solved as G x_new = r with "
                     "G = D (1 + X^K/2) DF and r = G x - D (1 + X^K/2) F (the same iterate, no division) by Cramer's rule; "
                     "y = (adj(G) r, det G) are its homogeneous coordinates, x_new = y[0..2] / y[3]. next = C(X_new) pi over "
                     "one division (the momentum the step commits if x_new is accepted) and next[3] = y[3]^2 det(1 - "
                     "X_new^K/2), the pole monitor of x_new. Returns det(1 - X^K/2) at x. The temporaries named like the "
                     "audit's stages (kp1, u1, ..., g1..g9, r1, y1..y4, uy1, ..., den) are those stages.",
                     {x, pi, dt},
                     {{"y", "y = (adj(G) r, det G)", entries(d.newton_y), ysyms, d.newton_stages}, newton_update(d)},
                     true});
    }
    if (mk) {
        k.push_back({"mk_residual",
                     "Munthe-Kaas residual (50) with the mean-value discrete gradient (48): F_MK(x) = x - dt/2 S^-1 (pi + "
                     "C(X) pi) = S^-1 F (MATH 1b). Returns det(1 - X^K/2).",
                     {x, pi, dt}, {{"f", "F_MK", entries(d.mk_f)}}, true});
        k.push_back({"mk_jacobian", "Munthe-Kaas Jacobian dF_MK/dx = S^-1 DF, row-major (full Newton). Returns det(1 - X^K/2).",
                     {x, pi, dt}, {{"dfdx", "dF_MK/dx", entries(d.mk_df)}}, true});
        k.push_back({"mk_jacobian0",
                     "Munthe-Kaas DF(0) = 1 - dt/2 S^-1 hat(Kmat pi), row-major (simplified Newton; eq. (52) with its sign "
                     "corrected, MATH 1).",
                     {pi, dt}, {{"dfdx", "DF(0)", entries(d.mk_df0)}}, false});
    }
    // The optional kernels the scene's attitude methods need (sok3/methods.def).
    unsigned needs = 0;
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) \
    if (contains(attitude, #name)) needs |= (kernels);
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
    const bool mrp = needs & SOK3_NEEDS_MRP_RATE;
    const bool buss = needs & SOK3_NEEDS_OMEGA_DOT;
    if (buss)
        k.push_back({"omega_dot", "Omega_dot = I^-1 pi_dot along the forced dynamics (Buss, Algorithm 3 line 4 with (64)).",
                     {pi}, {{"domega", "Omega_dot", entries(d.omega_dot)}}, false});
    if (mrp)
        k.push_back({"mrp_rate",
                     "s_dot for the MRP s = q/(1 - q4): -1/2 (1/2 (1 - s.s) 1 - hat(s) + s s^T) Omega, the negative of "
                     "(58) (MATH 1c).",
                     {vec_input("s", s.s), vec_input("omega", s.omega)}, {{"sdot", "s_dot", entries(d.mrp_rate)}}, false});
    return k;
}

namespace {

// ---- templates ----

std::string fill(std::string text, const std::map<std::string, std::string> &values)
{
    for (const auto &kv : values) {
        const std::string key = "@" + kv.first + "@";
        size_t pos;
        while ((pos = text.find(key)) != std::string::npos) text.replace(pos, key.size(), kv.second);
    }
    if (text.find('@') != std::string::npos) {
        size_t p = text.find('@');
        size_t q = text.find('@', p + 1);
        if (q != std::string::npos && q - p < 40 && text.substr(p + 1, q - p - 1).find_first_of(" \n") == std::string::npos)
            throw std::logic_error("template placeholder not filled: " + text.substr(p, q - p + 1));
    }
    return text;
}

const std::string &tmpl(const std::map<std::string, std::string> &t, const std::string &name)
{
    auto it = t.find(name);
    if (it == t.end()) throw std::logic_error("missing template " + name);
    return it->second;
}

// Text safe inside a C comment and a C string literal.
std::string c_string(const std::string &s)
{
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            o += ' ';
        } else {
            o += c;
        }
    }
    return o;
}

std::string c_comment(const std::string &s)
{
    std::string o = c_string(s);
    size_t p;
    while ((p = o.find("*/")) != std::string::npos) o.replace(p, 2, "* /");
    return o;
}

std::string wrap_comment(const std::string &text, const std::string &indent)
{
    std::istringstream words(text);
    std::string w, line, out;
    while (words >> w) {
        if (!line.empty() && line.size() + 1 + w.size() > 92) {
            out += indent + " * " + line + "\n";
            line.clear();
        }
        line += (line.empty() ? "" : " ") + w;
    }
    if (!line.empty()) out += indent + " * " + line + "\n";
    return out;
}

std::string upper(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), ::toupper);
    return s;
}

// The quantities MATH 0 names, in the order a constant equal to several of them is named by:
// b_i = eb_i a_i, the diagonals k_i, s_i, g_i of Kmat, S and the Killing metric, a_i, 1/I_i,
// 1/s_i, I_i, eb_i = 1 - eps_i, eps_i. (g_i is gd<i> in C: g1..g9 are ls_newton's stages.)
std::vector<named_value> named_values(const derivation &d)
{
    std::vector<named_value> v[10];
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const std::string n = std::to_string(i + 1), nj = std::to_string(j + 1), nk = std::to_string(k + 1);
        const ex eb = 1 - d.gains[i], a = 1 / d.inertia[k] - 1 / d.inertia[j];
        v[0].push_back({"b" + n, "b" + n, "b" + n + " = eb" + n + " a" + n, eb * a});
        v[1].push_back({"k" + n, "k" + n, "k" + n + " = eb" + nj + " eb" + nk, d.kmat(i, i)});
        v[2].push_back({"s" + n, "s" + n, "s" + n + " = I" + n + " eb" + n, d.smat(i, i)});
        v[3].push_back({"gd" + n, "g" + n, "g" + n + " = k" + nj + " k" + nk, d.killing(i, i)});
        v[4].push_back({"a" + n, "a" + n, "a" + n + " = 1/I" + nk + " - 1/I" + nj, a});
        v[5].push_back({"inv_I" + n, "1/I" + n, "1/I" + n, 1 / d.inertia[i]});
        v[6].push_back({"inv_s" + n, "1/s" + n, "1/s" + n, 1 / d.smat(i, i)});
        v[7].push_back({"I" + n, "I" + n, "I" + n, d.inertia[i]});
        v[8].push_back({"eb" + n, "eb" + n, "eb" + n + " = 1 - eps" + n, eb});
        v[9].push_back({"eps" + n, "eps" + n, "eps" + n, d.gains[i]});
    }
    std::vector<named_value> all;
    for (const auto &group : v) all.insert(all.end(), group.begin(), group.end());
    return all;
}

// ---- one model ----

class model_emitter {
  public:
    model_emitter(const derivation &d, const model_info &info, const std::map<std::string, std::string> &templates);
    emission run(const derivation &symbolic, const std::vector<certificate> &certs);

  private:
    struct kernel_text {
        std::string decl, def;
        op_count ops;
    };
    kernel_text emit_kernel(const kernel &k, const real_type &t);
    std::string signature(const kernel &k, const real_type &t, cse_writer &w) const;
    std::string slot_index(size_t i) const { return "SOK3_" + upper(info_.name) + "_PAR_" + upper(par_->slots()[i].name); }
    std::string slot_enum();
    std::map<std::string, std::string> descriptor_values(const real_type &t) const;

    const derivation &d_;
    const model_info &info_;
    const std::map<std::string, std::string> &templates_;
    const model_symbols &s_ = model_symbols::get();
    const std::string prefix_;
    canon canon_;
    std::vector<named_value> meanings_;
    std::unique_ptr<par_block> par_;  // parametric only
    std::vector<kernel> kernels_;     // the catalogue's (parametric: over par[])
    kernel diagonals_, bind_;         // parametric only
    ex det_;
};

model_emitter::model_emitter(const derivation &d, const model_info &info, const std::map<std::string, std::string> &templates)
    : d_(d), info_(info), templates_(templates), prefix_("sok3_" + info.name + "_"), meanings_(named_values(d)),
      kernels_(kernels_for(d, info.dynamics, info.attitude)), det_(d.cayley_det)
{
    if (!info.parametric) return;
    // Hoist the parameter-only subexpressions of every kernel into par[].
    par_.reset(new par_block(canon_, s_.parameters(), meanings_));
    par_block &hoist = *par_;
    for (kernel &k : kernels_)
        for (kernel_output &o : k.outputs) {
            for (auto &st : o.stages) st.second = hoist(st.second);
            for (ex &e : o.exprs) e = hoist(e);
        }
    // The diagonals of the parametric model are kernels over par as well.
    std::vector<ex> kd, sd, gd;
    for (unsigned i = 0; i < 3; ++i) {
        kd.push_back(hoist(d.kmat(i, i)));
        sd.push_back(hoist(d.smat(i, i)));
        gd.push_back(hoist(d.killing(i, i)));
    }
    diagonals_ = {"diagonals", "Diagonals of Kmat, S and the Killing metric g for the bound parameters.", {},
                  {{"kdiag", "diag Kmat", kd}, {"sdiag", "diag S", sd}, {"gdiag", "diag g", gd}}, false};
    det_ = hoist(d.cayley_det);
    std::vector<ex> slots;
    for (const par_block::slot &sl : hoist.slots()) slots.push_back(sl.value);
    bind_ = {"bind",
             "Fill the bound parameter block par[] (SOK3_" + upper(info.name) + "_NPAR slots, named in sok3_" + info.name +
                 ".h) from I and eps.",
             {}, {{"par", "the parameter-only subexpressions of the kernels", slots}}, false};
}

// The kernel's parameter list; registers the C names of the symbols it reads with w.
std::string model_emitter::signature(const kernel &k, const real_type &t, cse_writer &w) const
{
    const std::string R = t.c_type;
    std::string params;
    if (&k == &bind_) {
        params = "const " + R + " inertia[3], const " + R + " gains[3]";
        for (int i = 0; i < 3; ++i) {
            w.leaf(s_.inertia[i], "inertia[" + std::to_string(i) + "]");
            w.leaf(s_.gains[i], "gains[" + std::to_string(i) + "]");
        }
    } else {
        params = "const " + R + " *par";
        if (par_)
            for (const par_block::slot &sl : par_->slots()) w.leaf(sl.symbol, sl.name);
    }
    for (const kernel_input &in : k.inputs) {
        if (in.scalar) {
            params += ", " + R + " " + in.name;
            w.leaf(in.symbols[0], in.name);
        } else {
            params += ", const " + R + " " + in.name + "[" + std::to_string(in.symbols.size()) + "]";
            for (size_t i = 0; i < in.symbols.size(); ++i) w.leaf(in.symbols[i], in.name + "[" + std::to_string(i) + "]");
        }
    }
    for (const kernel_output &o : k.outputs)
        if (!o.name.empty())
            params += ", " + R + " " + o.name + "[" +
                      (&k == &bind_ ? "SOK3_" + upper(info_.name) + "_NPAR" : std::to_string(o.exprs.size())) + "]";
    return params;
}

model_emitter::kernel_text model_emitter::emit_kernel(const kernel &k, const real_type &t)
{
    const bool is_bind = &k == &bind_;
    const std::string R = t.c_type;
    static const std::vector<named_value> no_meanings;
    // Parametric constants are plain rationals: the named quantities are par[] slots there.
    cse_writer w(canon_, t, info_.parametric ? no_meanings : meanings_);
    const std::string params = signature(k, t, w);
    const bool scalar_return = k.outputs.size() == 1 && k.outputs[0].name.empty();

    // Names: det, the stages, the values later outputs are written in, the slots bind fills.
    auto name_of = [](const ex &sym) { return ex_to<symbol>(sym).get_name(); };
    if (k.uses_det) w.prefer(canon_.term(det_), "det");
    for (const kernel_output &o : k.outputs) {
        for (const auto &st : o.stages) w.prefer(canon_.term(st.second), name_of(st.first));
        for (size_t i = 0; i < o.binds.size(); ++i) w.prefer(canon_.term(o.exprs[i]), name_of(o.binds[i]));
        if (is_bind)
            for (size_t i = 0; i < o.exprs.size(); ++i) w.prefer(canon_.term(o.exprs[i]), par_->slots()[i].name);
    }

    long tree = 0;
    // det is a named intermediate: computed once, then a leaf of every output (substituting its
    // polynomial would let GiNaC renormalise 1/det per entry); a stage is counted once.
    auto computed = [&](const ex &e) {
        tree += tree_ops(canon_, canon_.term(k.uses_det ? e.subs(s_.det == det_) : e));
        return w.value(canon_.term(e));
    };
    if (k.uses_det) {
        w.line("    /* det = det(1 - X^K/2) = 1 + x^T g x / 4 (MATH 1, Cayley pole) */\n");
        w.leaf(s_.det, computed(det_));
    }
    std::string ret;
    for (const kernel_output &o : k.outputs) {
        for (const auto &st : o.stages) w.leaf(st.first, computed(st.second));
        w.line("    /* " + c_comment(o.doc) + " */\n");
        std::vector<std::string> refs;
        for (const ex &e : o.exprs) refs.push_back(computed(e));
        if (scalar_return)
            ret = refs[0];
        else
            for (size_t i = 0; i < refs.size(); ++i)
                w.line("    " + o.name + "[" + (is_bind ? slot_index(i) : std::to_string(i)) + "] = " + refs[i] + ";\n");
        for (size_t i = 0; i < o.binds.size(); ++i) w.leaf(o.binds[i], refs[i]);
    }
    if (k.uses_det) ret = "det";

    std::string locals;
    if (par_ && !is_bind)
        for (size_t i = 0; i < par_->slots().size(); ++i)
            if (w.read(par_->slots()[i].symbol))
                locals += "    const " + R + " " + par_->slots()[i].name + " = par[" + slot_index(i) + "];\n";
    if (!is_bind && locals.empty())
        locals = info_.parametric ? "    (void)par; /* this kernel reads no parameter */\n"
                                  : "    (void)par; /* specialised: the scene's numbers are in the code */\n";
    locals += w.constants();
    const std::string rtype = (scalar_return || k.uses_det) ? R : "void";
    const std::string fname = prefix_ + k.name + t.suffix;
    kernel_text out;
    out.ops = {tree, w.ops()};
    out.def = fill(tmpl(templates_, "kernel.c.in"), {{"DOC", wrap_comment(k.doc, "")},
                                                     {"TREE_OPS", std::to_string(tree)},
                                                     {"CSE_OPS", std::to_string(w.ops())},
                                                     {"RETURN_TYPE", rtype},
                                                     {"NAME", fname},
                                                     {"PARAMS", params},
                                                     {"LOCALS", locals},
                                                     {"BODY", w.body()},
                                                     {"RETURN", ret.empty() ? "" : "    return " + ret + ";\n"}});
    out.decl = rtype + " " + fname + "(" + params + ");\n";
    return out;
}

// The parametric header's names of the slots of par[].
std::string model_emitter::slot_enum()
{
    if (!par_) return "";
    std::string out = "\n/*\n" +
                      wrap_comment("The slots of par[], filled by " + prefix_ + "bind from I and eps: the quantities MATH 0 "
                                   "names (eb_i = 1 - eps_i), and p<slot> for the others (every slot's value is in " +
                                   info_.name + ".audit.md). A kernel reads the slots it needs into locals of their names.",
                                   "") +
                      " */\nenum {\n";
    for (size_t i = 0; i < par_->slots().size(); ++i) {
        const par_block::slot &sl = par_->slots()[i];
        std::string what = sl.formula;
        if (what.empty()) {
            const std::string v = canon_.text(sl.value);
            what = v.size() <= 60 ? sl.name + " = " + v : sl.name;
        }
        out += "    " + slot_index(i) + " = " + std::to_string(i) + ", /* " + c_comment(what) + " */\n";
    }
    return out + "};\n";
}

std::map<std::string, std::string> model_emitter::descriptor_values(const real_type &t) const
{
    std::map<std::string, std::string> v;
    auto fn = [&](const std::string &k) {
        for (const kernel &kk : kernels_)
            if (kk.name == k) return prefix_ + k + t.suffix;
        return std::string("NULL");
    };
    // Exact rationals print exactly; other values at 50 digits, beyond binary128.
    auto arr = [&](const ex *e, int n) {
        std::string o = "{";
        for (int i = 0; i < n; ++i) o += (i ? ", " : "") + (info_.parametric ? c_literal(0, t) : c_number(e[i], t));
        return o + "}";
    };
    ex kd[3], sd[3], gd[3];
    for (unsigned i = 0; i < 3; ++i) {
        kd[i] = d_.kmat(i, i);
        sd[i] = d_.smat(i, i);
        gd[i] = d_.killing(i, i);
    }
    unsigned methods = 0;
#define SOK3_DYNAMICS_METHOD(name, NAME, bit, order) \
    if (contains(info_.dynamics, #name)) methods |= 1u << (bit);
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) \
    if (contains(info_.attitude, #name)) methods |= 1u << (bit);
#include "sok3/methods.def"
#undef SOK3_DYNAMICS_METHOD
#undef SOK3_ATTITUDE_METHOD
    v["TYPE"] = t.model;
    v["SYMBOL"] = "sok3_" + info_.name + t.suffix;
    v["NAME"] = info_.name;
    v["DESCRIPTION"] = c_string(info_.description);
    v["PARAMETRIC"] = info_.parametric ? "1" : "0";
    v["NPAR"] = "SOK3_" + upper(info_.name) + "_NPAR";
    v["METHODS"] = std::to_string(methods) + "u";
    v["INERTIA"] = arr(d_.inertia, 3);
    v["GAINS"] = arr(d_.gains, 3);
    v["KDIAG"] = arr(kd, 3);
    v["SDIAG"] = arr(sd, 3);
    v["GDIAG"] = arr(gd, 3);
    v["PI0"] = arr(info_.pi0, 3);
    v["ATTITUDE0"] = arr(info_.attitude0, 4);
    v["DT"] = info_.parametric ? c_literal(0, t) : c_number(info_.dt, t);
    v["T_END"] = info_.parametric ? c_literal(0, t) : c_number(info_.t_end, t);
    v["BIND"] = info_.parametric ? prefix_ + "bind" + t.suffix : "NULL";
    v["DIAGONALS"] = info_.parametric ? prefix_ + "diagonals" + t.suffix : "NULL";
    for (const char *k : {"rhs", "energy", "casimir", "omega", "cayley", "coadjoint_cayley", "ls_residual", "ls_newton",
                          "mk_residual", "mk_jacobian", "mk_jacobian0", "omega_dot", "mrp_rate"})
        v["K_" + upper(k)] = fn(k);
    return v;
}

emission model_emitter::run(const derivation &symbolic, const std::vector<certificate> &certs)
{
    emission out;
    std::string cert_lines;
    for (const certificate &c : certs) cert_lines += "\n        \"" + c.name + ": " + (c.passed ? "pass" : "FAIL") + "\\n\"";
    std::vector<const kernel *> all;
    for (const kernel &k : kernels_) all.push_back(&k);
    if (par_) {
        all.push_back(&diagonals_);
        all.push_back(&bind_);
    }
    std::string declarations, definitions, descriptors;
    for (const std::string &pname : info_.precision) {
        const real_type &t = real_type_named(pname);
        std::string decl, def;
        for (const kernel *k : all) {
            const kernel_text kt = emit_kernel(*k, t);
            decl += kt.decl;
            def += kt.def;
            if (t.name == "double") out.ops[k->name] = kt.ops;
        }
        std::map<std::string, std::string> v = descriptor_values(t);
        v["CERTIFICATES"] = cert_lines;
        const std::string guard_open = t.name == "float128" ? "#ifdef SOK3_HAVE_FLOAT128\n" : "";
        const std::string guard_close = t.name == "float128" ? "#endif /* SOK3_HAVE_FLOAT128 */\n" : "";
        decl += "extern const " + t.model + " sok3_" + info_.name + t.suffix + ";\n";
        declarations += "\n/* " + t.name + " */\n" + guard_open + decl + guard_close;
        definitions += guard_open + def + guard_close;
        descriptors += guard_open + fill(tmpl(templates_, "descriptor.c.in"), v) + guard_close;
    }

    const std::string banner = "DO NOT EDIT: generated by " + std::string(generator_version) + " from the scene \"" +
                               info_.name + "\".\n * Command: " + info_.command +
                               "\n * Inputs hash (FNV-1a 64 of the scene file, the templates and the generator version): " +
                               info_.input_hash;
    const std::map<std::string, std::string> v{{"BANNER", banner},
                                               {"NAME", info_.name},
                                               {"NAME_UPPER", upper(info_.name)},
                                               {"GUARD", "SOK3_GENERATED_" + upper(info_.name) + "_H"},
                                               {"NPAR", std::to_string(par_ ? par_->slots().size() : 0)},
                                               {"PAR_SLOTS", slot_enum()},
                                               {"DECLARATIONS", declarations},
                                               {"DEFINITIONS", definitions},
                                               {"DESCRIPTORS", descriptors}};
    out.header = fill(tmpl(templates_, "model.h.in"), v);
    out.source = fill(tmpl(templates_, "model.c.in"), v);

    audit_input a;
    a.d = &d_;
    a.symbolic = &symbolic;
    a.certs = &certs;
    a.info = &info_;
    a.banner = banner;
    a.prefix = prefix_;
    for (const kernel &k : kernels_) a.kernels.push_back(k.name);
    a.ops = out.ops;
    if (par_)
        for (size_t i = 0; i < par_->slots().size(); ++i)
            a.slots.push_back({par_->slots()[i].name, slot_index(i), par_->slots()[i].formula, par_->slots()[i].value});
    out.audit = write_audit(a);
    return out;
}

}  // namespace

emission emit_model(const derivation &d, const derivation &symbolic, const std::vector<certificate> &certs,
                    const model_info &info, const std::map<std::string, std::string> &templates)
{
    return model_emitter(d, info, templates).run(symbolic, certs);
}

}  // namespace sok3
