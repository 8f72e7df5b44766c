// sok3gen: kernel definitions and emission (see emit.hpp).
#include "emit.hpp"

#include "digits.hpp"

#include <cln/integer.h>
#include <cln/integer_io.h>
#include <cln/rational.h>
#include <cln/real.h>

#include <algorithm>
#include <set>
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
        std::vector<ex> next = entries(d.homog_update);
        next.push_back(d.homog_den);
        k.push_back({"ls_newton",
                     "One Lewis-Simo Newton iteration from x (MATH 1a): x_new = x - DF^-1 F, solved as G x_new = r with "
                     "G = D (1 + X^K/2) DF and r = G x - D (1 + X^K/2) F (the same iterate, no division) by Cramer's rule; "
                     "y = (adj(G) r, det G) are its homogeneous coordinates, x_new = y[0..2] / y[3]. next = C(X_new) pi over "
                     "one division (the momentum the step commits if x_new is accepted) and next[3] = y[3]^2 det(1 - "
                     "X_new^K/2), the pole monitor of x_new. Returns det(1 - X^K/2) at x.",
                     {x, pi, dt},
                     {{"y", "y = (adj(G) r, det G)", entries(d.newton_y), ysyms, d.newton_stages},
                      {"next", "C(X_new) pi and y4^2 det(1 - X_new^K/2), X_new = y / y4", next, {}, d.update_stages}},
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
    const bool mrp = contains(attitude, "mrp_heun") || contains(attitude, "rk4");
    const bool buss = contains(attitude, "buss") || contains(attitude, "buss_paper");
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

const real_type &real_type_named(const std::string &name)
{
    static const real_type types[] = {{"double", "double", "", "sok3_model"},
                                      {"long_double", "long double", "_l", "sok3_model_l"},
                                      {"float128", "sok3_float128", "_q", "sok3_model_q"}};
    for (const real_type &t : types)
        if (t.name == name) return t;
    throw std::logic_error("unknown real type " + name);
}

std::string c_literal(const numeric &v, const real_type &t)
{
    // Exact decimal rounding of the rational to 40 significant digits: enough for binary128
    // (36 needed) and free of double rounding for double and long double.
    const int digits = 40;
    if (!v.is_rational()) throw std::logic_error("c_literal: not rational");
    cln::cl_RA r = cln::the<cln::cl_RA>(v.to_cl_N());
    std::string sign;
    if (cln::minusp(r)) {
        sign = "-";
        r = -r;
    }
    std::string mant;
    long e = 0;
    if (cln::zerop(r)) {
        mant = "00";
    } else {
        // e = floor(log10 r): start from the digit counts of numerator and denominator, then fix.
        const cln::cl_I num = cln::numerator(r), den = cln::denominator(r);
        e = static_cast<long>(cln::integer_length(num)) - static_cast<long>(cln::integer_length(den));
        e = static_cast<long>(static_cast<double>(e) * 0.30102999566398120);
        auto pow10 = [](long k) { return k == 0 ? cln::cl_I(1) : cln::expt_pos(cln::cl_I(10), k); };
        auto scaled = [&](long ee) -> cln::cl_RA { return ee >= 0 ? r / pow10(ee) : r * pow10(-ee); };
        while (scaled(e) >= 10) ++e;
        while (scaled(e) < 1) --e;
        // m = round(r * 10^(digits-1-e)), ties away from zero
        cln::cl_RA s = scaled(e) * pow10(digits - 1);
        cln::cl_I m = cln::floor1(s + cln::cl_RA(1) / 2);
        if (m >= pow10(digits)) {
            ++e;
            m = cln::floor1(scaled(e) * pow10(digits - 1) + cln::cl_RA(1) / 2);
        }
        std::ostringstream os;
        os << m;
        mant = os.str();
        // An exactly representable decimal (the rounding changed nothing) loses its trailing
        // zeros: 5.0e-1, not 5.000...e-1.
        if (cln::cl_RA(m) == s)
            while (mant.size() > 2 && mant.back() == '0') mant.pop_back();
    }
    std::ostringstream out;
    const std::string lit_suffix = t.name == "double" ? "" : (t.name == "long_double" ? "L" : "Q");
    if (t.name == "float128") out << "__extension__ ";
    out << sign << mant[0] << '.' << mant.substr(1) << 'e' << (e < 0 ? "-" : "+") << (e < 0 ? -e : e) << lit_suffix;
    return out.str();
}

namespace {

// Split a term into numeric coefficient and the rest.
void split_coeff(const ex &e, numeric &c, ex &rest)
{
    if (is_a<numeric>(e)) {
        c = ex_to<numeric>(e);
        rest = 1;
        return;
    }
    if (is_a<mul>(e)) {
        c = 1;
        ex r = 1;
        for (size_t i = 0; i < e.nops(); ++i) {
            if (is_a<numeric>(e.op(i)))
                c *= ex_to<numeric>(e.op(i));
            else
                r *= e.op(i);
        }
        rest = r;
        return;
    }
    c = 1;
    rest = e;
}

// True when e contains no symbol: a number, possibly written with constants and functions.
bool is_constant_valued(const ex &e)
{
    if (is_a<symbol>(e)) return false;
    for (size_t i = 0; i < e.nops(); ++i)
        if (!is_constant_valued(e.op(i))) return false;
    return true;
}

// A product with a reciprocal factor b^-n among other factors.
bool has_reciprocal(const ex &e)
{
    if (!is_a<mul>(e)) return false;
    for (size_t i = 0; i < e.nops(); ++i)
        if (is_a<power>(e.op(i)) && e.op(i).op(1).info(info_flags::negative)) return true;
    return false;
}

// Common-subexpression elimination over GiNaC trees: every distinct non-leaf subexpression
// becomes one named temporary, computed once, in dependency order.
class cse_writer {
  public:
    cse_writer(const real_type &t, std::map<ex, std::string, ex_is_less> leaves) : type_(t), names_(std::move(leaves)) {}

    // C expression for e (a leaf, a literal or a temporary).
    std::string ref(const ex &e)
    {
        if (is_a<numeric>(e)) return literal(ex_to<numeric>(e));
        if (is_constant_valued(e)) {
            // An exact non-rational number (a scene value such as Pi^2 or cos(3/10) inside a
            // coefficient): printed from its 50-digit value, beyond every kit type.
            const digits_guard guard(50);
            const ex v = evalf(e);
            if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real())
                throw std::logic_error("a kernel constant is not a real number");
            return literal(numeric(cln::rational(cln::the<cln::cl_R>(ex_to<numeric>(v).to_cl_N()))));
        }
        auto it = names_.find(e);
        if (it != names_.end()) return it->second;
        std::string code;
        // A sum whose negation is already a temporary (GiNaC's sign normalisation writes -s as
        // its own sum): one negation instead of the sum again.
        auto neg = is_a<add>(e) ? names_.find(-e) : names_.end();
        if (neg != names_.end() && neg->second.size() > 1 && neg->second[0] == 't') {
            code = "-" + neg->second;
            ++ops_;
        } else {
            code = build(e);
        }
        std::string name = "t" + std::to_string(++count_);
        body_ << "    const " << type_.c_type << ' ' << name << " = " << code << ";\n";
        names_[e] = name;
        return name;
    }

    void line(const std::string &s) { body_ << s; }
    void bind(const ex &leaf, const std::string &name) { names_[leaf] = name; }
    std::string body() const { return body_.str(); }
    long ops() const { return ops_; }

  private:
    std::string literal(const numeric &v)
    {
        std::string s = c_literal(v, type_);
        return v.is_negative() ? "(" + s + ")" : s;
    }

    std::string build(const ex &e)
    {
        if (is_a<symbol>(e)) throw std::logic_error("unbound symbol in kernel: " + ex_to<symbol>(e).get_name());
        if (is_a<add>(e)) {
            std::string out;
            for (size_t i = 0; i < e.nops(); ++i) {
                numeric c;
                ex rest;
                split_coeff(e.op(i), c, rest);
                const bool neg = c.is_negative();
                const numeric a = neg ? -c : c;
                // a term with a reciprocal takes its coefficient before the reciprocal (see mul)
                const bool late = !a.is_equal(1) && has_reciprocal(rest);
                std::string term = rest.is_equal(1) ? literal(a)
                                   : (a.is_equal(1) ? ref(rest) : (late ? ref(a * rest) : literal(a) + " * " + ref(rest)));
                if (!rest.is_equal(1) && !a.is_equal(1) && !late) ++ops_;
                if (out.empty())
                    out = neg ? "-" + term : term;
                else {
                    out += neg ? " - " : " + ";
                    out += term;
                    ++ops_;
                }
                if (out[0] == '-' && i == 0) ++ops_;  // unary minus
            }
            return out;
        }
        if (is_a<mul>(e)) {
            numeric c;
            ex rest;
            split_coeff(e, c, rest);
            // A product with a reciprocal: the coefficient and the other factors first, the
            // reciprocal (usually the last value to be ready) last, so that it ends the chain.
            if (is_a<mul>(rest)) {
                ex recip = 1, other = 1;
                for (size_t i = 0; i < rest.nops(); ++i) {
                    const ex f = rest.op(i);
                    if (is_a<power>(f) && f.op(1).info(info_flags::negative))
                        recip *= f;
                    else
                        other *= f;
                }
                if (!recip.is_equal(1) && !other.is_equal(1)) {
                    ++ops_;
                    return ref(c * other) + " * " + ref(recip);
                }
            }
            if (c.is_negative()) {
                // -rest, or (-a) * rest: one operation (the sign of a product is exact)
                ++ops_;
                return c.is_equal(-1) ? "-" + ref(rest) : literal(c) + " * " + ref(rest);
            }
            if (!c.is_equal(1)) {
                ++ops_;
                return literal(c) + " * " + ref(rest);
            }
            std::string out;
            for (size_t i = 0; i < e.nops(); ++i) {
                if (!out.empty()) {
                    out += " * ";
                    ++ops_;
                }
                out += ref(e.op(i));
            }
            return out;
        }
        if (is_a<power>(e)) {
            const ex b = e.op(0), p = e.op(1);
            if (!p.info(info_flags::integer)) throw std::logic_error("non-integer power in a kernel");
            long n = ex_to<numeric>(p).to_long();
            if (n < 0) {
                ++ops_;
                return literal(numeric(1)) + " / " + ref(pow(b, -n));
            }
            if (n == 1) return ref(b);
            // binary powering through shared temporaries: b^n = b^(n/2) * b^(n - n/2)
            ++ops_;
            return ref(pow(b, n / 2)) + " * " + ref(pow(b, n - n / 2));
        }
        throw std::logic_error(std::string("unsupported expression in a kernel: ") + ex_to<basic>(e).class_name());
    }

    const real_type &type_;
    std::map<ex, std::string, ex_is_less> names_;
    std::ostringstream body_;
    long count_ = 0;
    long ops_ = 0;
};

// Operations of e as a tree, counted with the same rules as the writer.
long tree_ops(const ex &e)
{
    if (is_a<numeric>(e) || is_a<symbol>(e) || is_constant_valued(e)) return 0;
    long n = 0;
    if (is_a<add>(e)) {
        n += static_cast<long>(e.nops()) - 1;
        for (size_t i = 0; i < e.nops(); ++i) {
            numeric c;
            ex rest;
            split_coeff(e.op(i), c, rest);
            if (!rest.is_equal(1) && !c.is_equal(1) && !c.is_equal(-1)) ++n;
            if (i == 0 && c.is_negative()) ++n;
            n += tree_ops(rest);
        }
        return n;
    }
    if (is_a<mul>(e)) {
        numeric c;
        ex rest;
        split_coeff(e, c, rest);
        if (c.is_equal(-1)) return 1 + tree_ops(rest);
        if (c.is_negative()) return 1 + tree_ops(rest);
        if (!c.is_equal(1)) return 1 + tree_ops(rest);
        n += static_cast<long>(e.nops()) - 1;
        for (size_t i = 0; i < e.nops(); ++i) n += tree_ops(e.op(i));
        return n;
    }
    if (is_a<power>(e)) {
        long p = ex_to<numeric>(e.op(1)).to_long();
        long m = p < 0 ? -p : p;
        return (p < 0 ? 1 : 0) + (m - 1) + tree_ops(e.op(0));
    }
    return 0;
}

// Parametric models: every maximal parameter-only subexpression becomes one slot of the bound
// parameter block par[], computed once by the bind kernel instead of on every call.
class hoister {
  public:
    explicit hoister(const lst &params) : params_(params) {}

    ex operator()(const ex &e)
    {
        if (is_a<numeric>(e) || (is_a<symbol>(e) && !is_param(e))) return e;
        if (param_only(e)) return slot(e);
        if (is_a<mul>(e) || is_a<add>(e)) {
            ex pure = is_a<mul>(e) ? ex(1) : ex(0), other = pure;
            for (size_t i = 0; i < e.nops(); ++i) {
                const ex o = e.op(i);
                if (!is_a<numeric>(o) && param_only(o)) {
                    pure = is_a<mul>(e) ? pure * o : pure + o;
                } else {
                    other = is_a<mul>(e) ? other * (*this)(o) : other + (*this)(o);
                }
            }
            const ex p = (pure.is_equal(1) && is_a<mul>(e)) || (pure.is_zero() && is_a<add>(e)) ? pure : slot(pure);
            return is_a<mul>(e) ? p * other : p + other;
        }
        if (is_a<power>(e)) return pow((*this)(e.op(0)), e.op(1));
        throw std::logic_error("hoist: unsupported expression");
    }

    const std::vector<std::pair<symbol, ex>> &slots() const { return slots_; }

  private:
    bool is_param(const ex &e) const
    {
        for (const ex &p : params_)
            if (p.is_equal(e)) return true;
        return false;
    }
    bool param_only(const ex &e) const
    {
        if (is_a<numeric>(e)) return false;
        bool only = true;
        std::function<void(const ex &)> walk = [&](const ex &f) {
            if (is_a<symbol>(f)) {
                if (!is_param(f)) only = false;
                return;
            }
            for (size_t i = 0; i < f.nops(); ++i) walk(f.op(i));
        };
        walk(e);
        return only;
    }
    ex slot(const ex &e)
    {
        const ex key = normal(e);
        auto it = index_.find(key);
        if (it != index_.end()) return slots_[it->second].first;
        symbol s("par" + std::to_string(slots_.size()));
        index_[key] = slots_.size();
        slots_.push_back({s, key});
        return s;
    }

    lst params_;
    std::map<ex, size_t, ex_is_less> index_;
    std::vector<std::pair<symbol, ex>> slots_;
};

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

std::string print_ex(const ex &e)
{
    std::ostringstream os;
    os << e;
    return os.str();
}

std::string print_matrix(const matrix &m)
{
    std::ostringstream os;
    for (unsigned i = 0; i < m.rows(); ++i) {
        os << "    [";
        for (unsigned j = 0; j < m.cols(); ++j) os << (j ? ",  " : " ") << m(i, j);
        os << " ]\n";
    }
    return os.str();
}

}  // namespace

emission emit_model(const derivation &d, const derivation &symbolic, const std::vector<certificate> &certs,
                    const model_info &info, const std::map<std::string, std::string> &templates)
{
    const model_symbols &s = model_symbols::get();
    const std::string prefix = "sok3_" + info.name + "_";
    std::vector<kernel> ks = kernels_for(d, info.dynamics, info.attitude);
    emission out;

    // Parametric: hoist parameter-only subexpressions of every kernel into par[].
    hoister hoist(s.parameters());
    if (info.parametric)
        for (kernel &k : ks)
            for (kernel_output &o : k.outputs) {
                for (auto &st : o.stages) st.second = hoist(st.second);
                for (ex &e : o.exprs) e = hoist(e);
            }
    // The diagonals of the parametric model are kernels over par as well.
    kernel diag{"diagonals", "Diagonals of Kmat, S and the Killing metric g for the bound parameters.", {}, {}, false};
    if (info.parametric) {
        std::vector<ex> kd, sd, gd;
        for (unsigned i = 0; i < 3; ++i) {
            kd.push_back(hoist(d.kmat(i, i)));
            sd.push_back(hoist(d.smat(i, i)));
            gd.push_back(hoist(d.killing(i, i)));
        }
        diag.outputs = {{"kdiag", "diag Kmat", kd}, {"sdiag", "diag S", sd}, {"gdiag", "diag g", gd}};
    }

    const ex det_ex = info.parametric ? hoist(d.cayley_det) : d.cayley_det;
    std::string declarations, definitions, descriptors;
    for (const std::string &pname : info.precision) {
        const real_type &t = real_type_named(pname);
        const std::string R = t.c_type;
        std::string section_decl, section_def;
        auto emit_kernel = [&](const kernel &k, bool is_bind) {
            std::map<ex, std::string, ex_is_less> leaves;
            std::string params = is_bind ? "const " + R + " inertia[3], const " + R + " gains[3]"
                                         : "const " + R + " *par";
            if (is_bind) {
                for (int i = 0; i < 3; ++i) {
                    leaves[s.inertia[i]] = "inertia[" + std::to_string(i) + "]";
                    leaves[s.gains[i]] = "gains[" + std::to_string(i) + "]";
                }
            } else {
                for (const auto &sl : hoist.slots())
                    leaves[sl.first] = "par[" + ex_to<symbol>(sl.first).get_name().substr(3) + "]";
            }
            for (const kernel_input &in : k.inputs) {
                if (in.scalar) {
                    params += ", " + R + " " + in.name;
                    leaves[in.symbols[0]] = in.name;
                } else {
                    params += ", const " + R + " " + in.name + "[" + std::to_string(in.symbols.size()) + "]";
                    for (size_t i = 0; i < in.symbols.size(); ++i)
                        leaves[in.symbols[i]] = in.name + "[" + std::to_string(i) + "]";
                }
            }
            const bool scalar_return = k.outputs.size() == 1 && k.outputs[0].name.empty();
            for (const kernel_output &o : k.outputs)
                if (!o.name.empty()) params += ", " + R + " " + o.name + "[" + std::to_string(o.exprs.size()) + "]";
            cse_writer w(t, leaves);
            long tree = 0;
            if (!is_bind)
                w.line(info.parametric ? "    (void)par; /* some kernels need no parameter */\n"
                                       : "    (void)par; /* specialised: the scene's numbers are in the code */\n");
            if (k.uses_det) {
                // det is a named intermediate: computed once, then a leaf of every output
                // (substituting its polynomial would let GiNaC renormalise 1/det per entry).
                w.line("    /* det = det(1 - X^K/2) = 1 + x^T g x / 4 (MATH 1, Cayley pole) */\n");
                tree += tree_ops(det_ex);
                const std::string dref = w.ref(det_ex);
                w.line("    const " + R + " det = " + dref + ";\n");
                w.bind(s.det, "det");
            }
            std::string ret;
            for (const kernel_output &o : k.outputs) {
                for (const auto &st : o.stages) {
                    // a stage is computed once (counted once) and then a leaf of what follows
                    tree += tree_ops(k.uses_det ? st.second.subs(s.det == det_ex) : st.second);
                    w.bind(st.first, w.ref(st.second));
                }
                w.line("    /* " + c_comment(o.doc) + " */\n");
                std::vector<std::string> refs;
                for (const ex &e : o.exprs) {
                    tree += tree_ops(k.uses_det ? e.subs(s.det == det_ex) : e);
                    refs.push_back(w.ref(e));
                }
                if (scalar_return)
                    ret = refs[0];
                else
                    for (size_t i = 0; i < refs.size(); ++i)
                        w.line("    " + o.name + "[" + std::to_string(i) + "] = " + refs[i] + ";\n");
                for (size_t i = 0; i < o.binds.size(); ++i) w.bind(o.binds[i], refs[i]);
            }
            if (k.uses_det) ret = "det";
            const std::string rtype = (scalar_return || k.uses_det) ? R : "void";
            if (!ret.empty()) w.line("    return " + ret + ";\n");
            const std::string fname = prefix + k.name + t.suffix;
            std::string doc = wrap_comment(k.doc, "");
            doc += " * Operations (+ - * /): " + std::to_string(tree) + " as a tree, " + std::to_string(w.ops()) +
                   " after common-subexpression elimination.\n";
            section_def += fill(tmpl(templates, "kernel.c.in"),
                                {{"DOC", doc}, {"RETURN_TYPE", rtype}, {"NAME", fname}, {"PARAMS", params}, {"BODY", w.body()}});
            section_decl += rtype + " " + fname + "(" + params + ");\n";
            if (t.name == "double") out.ops[k.name] = {tree, w.ops()};
        };
        for (const kernel &k : ks) emit_kernel(k, false);
        if (info.parametric) {
            emit_kernel(diag, false);
            kernel bind{"bind", "Fill the bound parameter block par[] (sok3_" + info.name + "_npar slots) from I and eps.", {}, {}, false};
            std::vector<ex> slots;
            for (const auto &sl : hoist.slots()) slots.push_back(sl.second);
            bind.outputs = {{"par", "parameter-only subexpressions of the kernels", slots}};
            emit_kernel(bind, true);
        }
        // Descriptor.
        std::map<std::string, std::string> v;
        auto fn = [&](const std::string &k) {
            for (const kernel &kk : ks)
                if (kk.name == k) return prefix + k + t.suffix;
            return std::string("NULL");
        };
        auto lit = [&](const ex &e) {
            // Exact rationals print exactly; other values at 50 digits, beyond binary128.
            if (is_a<numeric>(e) && ex_to<numeric>(e).is_rational()) return c_literal(ex_to<numeric>(e), t);
            const digits_guard guard(50);
            ex val = evalf(e);
            if (!is_a<numeric>(val)) throw std::logic_error("descriptor value not numeric");
            numeric n = ex_to<numeric>(val);
            if (!n.is_rational()) n = numeric(cln::rational(cln::the<cln::cl_R>(n.to_cl_N())));
            return c_literal(n, t);
        };
        auto arr = [&](const ex *e, int n) {
            std::string o = "{";
            for (int i = 0; i < n; ++i) o += (i ? ", " : "") + (info.parametric ? c_literal(0, t) : lit(e[i]));
            return o + "}";
        };
        ex kd[3], sd[3], gd[3];
        for (unsigned i = 0; i < 3; ++i) {
            kd[i] = d.kmat(i, i);
            sd[i] = d.smat(i, i);
            gd[i] = d.killing(i, i);
        }
        unsigned methods = 0;
        std::string method_names;
        const char *dyn_bits[] = {"lewis_simo", "munthe_kaas"};
        const char *att_bits[] = {"mrp_heun", "akw_cayley", "akw_exp", "buss", "hairer", "buss_paper", "hairer_paper", "rk4"};
        for (unsigned i = 0; i < 2; ++i)
            if (std::find(info.dynamics.begin(), info.dynamics.end(), dyn_bits[i]) != info.dynamics.end()) methods |= 1u << i;
        for (unsigned i = 0; i < 8; ++i)
            if (std::find(info.attitude.begin(), info.attitude.end(), att_bits[i]) != info.attitude.end()) methods |= 1u << (8 + i);
        v["TYPE"] = t.model;
        v["SYMBOL"] = "sok3_" + info.name + t.suffix;
        v["NAME"] = info.name;
        v["DESCRIPTION"] = c_string(info.description);
        std::string cert_lines;
        for (const certificate &c : certs) cert_lines += "\n        \"" + c.name + ": " + (c.passed ? "pass" : "FAIL") + "\\n\"";
        v["CERTIFICATES"] = cert_lines;
        v["PARAMETRIC"] = info.parametric ? "1" : "0";
        v["NPAR"] = info.parametric ? std::to_string(hoist.slots().size()) : "0";
        v["METHODS"] = std::to_string(methods) + "u";
        v["INERTIA"] = arr(d.inertia, 3);
        v["GAINS"] = arr(d.gains, 3);
        v["KDIAG"] = arr(kd, 3);
        v["SDIAG"] = arr(sd, 3);
        v["GDIAG"] = arr(gd, 3);
        v["PI0"] = arr(info.pi0, 3);
        v["ATTITUDE0"] = arr(info.attitude0, 4);
        v["DT"] = info.parametric ? c_literal(0, t) : lit(info.dt);
        v["T_END"] = info.parametric ? c_literal(0, t) : lit(info.t_end);
        v["BIND"] = info.parametric ? prefix + "bind" + t.suffix : "NULL";
        v["DIAGONALS"] = info.parametric ? prefix + "diagonals" + t.suffix : "NULL";
        for (const char *k : {"rhs", "energy", "casimir", "omega", "cayley", "coadjoint_cayley", "ls_residual", "ls_newton",
                              "mk_residual", "mk_jacobian", "mk_jacobian0", "omega_dot", "mrp_rate"}) {
            std::string up = k;
            std::transform(up.begin(), up.end(), up.begin(), ::toupper);
            v["K_" + up] = fn(k);
        }
        const std::string guard_open = t.name == "float128" ? "#ifdef SOK3_HAVE_FLOAT128\n" : "";
        const std::string guard_close = t.name == "float128" ? "#endif /* SOK3_HAVE_FLOAT128 */\n" : "";
        section_decl += "extern const " + t.model + " sok3_" + info.name + t.suffix + ";\n";
        declarations += "\n/* " + t.name + " */\n" + guard_open + section_decl + guard_close;
        definitions += guard_open + section_def + guard_close;
        descriptors += guard_open + fill(tmpl(templates, "descriptor.c.in"), v) + guard_close;
    }

    std::string banner = "DO NOT EDIT: generated by " + std::string(generator_version) + " from the scene \"" + info.name +
                         "\".\n * Command: " + info.command + "\n * Inputs hash (FNV-1a 64 of the scene file, the templates and the generator version): " + info.input_hash;
    std::map<std::string, std::string> v{{"BANNER", banner},
                                        {"NAME", info.name},
                                        {"GUARD", ""},
                                        {"NPAR", info.parametric ? std::to_string(hoist.slots().size()) : "0"},
                                        {"DECLARATIONS", declarations},
                                        {"DEFINITIONS", definitions},
                                        {"DESCRIPTORS", descriptors}};
    std::string up = info.name;
    std::transform(up.begin(), up.end(), up.begin(), ::toupper);
    v["NAME_UPPER"] = up;
    v["GUARD"] = "SOK3_GENERATED_" + up + "_H";
    out.header = fill(tmpl(templates, "model.h.in"), v);
    out.source = fill(tmpl(templates, "model.c.in"), v);

    // Audit: the derivation in readable symbolic form, specialised values, certificates.
    std::ostringstream a;
    a << "# Audit: " << info.name << "\n\n<!-- " << banner << " -->\n\n";
    if (!info.description.empty()) a << info.description << "\n\n";
    a << "Generated by `" << info.command << "`. Equation numbers (n) are the paper's, \"MATH x\" sections of MATH.md.\n"
      << "Notation: eb_i = 1 - eps_i (the symbolic forms are written in eb_i); x are the algebra coordinates of\n"
      << "X = x^K = hat(x) Kmat; D = det(1 - X^K/2) is a named intermediate of the residuals and Jacobians.\n"
      << "Matrices are printed row by row.\n\n";
    if (!info.parametric) {
        a << "## Scene\n\n| quantity | exact value |\n|---|---|\n";
        a << "| I | " << d.inertia[0] << ", " << d.inertia[1] << ", " << d.inertia[2] << " |\n";
        a << "| eps | " << d.gains[0] << ", " << d.gains[1] << ", " << d.gains[2] << " |\n";
        a << "| pi0 | " << info.pi0[0] << ", " << info.pi0[1] << ", " << info.pi0[2] << " |\n";
        a << "| attitude0 | " << info.attitude0[0] << ", " << info.attitude0[1] << ", " << info.attitude0[2] << ", "
          << info.attitude0[3] << " |\n";
        a << "| dt, t_end | " << info.dt << ", " << info.t_end << " |\n";
        a << "| dynamics | " << (info.dynamics.empty() ? "-" : "") ;
        for (size_t i = 0; i < info.dynamics.size(); ++i) a << (i ? ", " : "") << info.dynamics[i];
        a << " |\n| attitude | " << (info.attitude.empty() ? "-" : "");
        for (size_t i = 0; i < info.attitude.size(); ++i) a << (i ? ", " : "") << info.attitude[i];
        a << " |\n| precision | ";
        for (size_t i = 0; i < info.precision.size(); ++i) a << (i ? ", " : "") << info.precision[i];
        a << " |\n\n";
    }
    auto section = [&](const std::string &title, const std::string &sym, const std::string &spec) {
        a << "### " << title << "\n\nSymbolic:\n\n```\n" << sym << "```\n\n";
        if (!info.parametric) a << "This scene:\n\n```\n" << spec << "```\n\n";
    };
    // Readable symbolic forms: in eb_i = 1 - eps_i (MATH 0) and factored.
    const symbol eb[3] = {symbol("eb1"), symbol("eb2"), symbol("eb3")};
    exmap to_eb;
    for (int i = 0; i < 3; ++i) to_eb[s.gains[i]] = 1 - eb[i];
    auto fac = [&](const ex &e) { return factor(normal(e.subs(to_eb))); };
    auto facm = [&](const matrix &m) {
        matrix r(m.rows(), m.cols());
        for (unsigned i = 0; i < m.rows(); ++i)
            for (unsigned j = 0; j < m.cols(); ++j) r(i, j) = fac(m(i, j));
        return r;
    };
    a << "## Derived quantities\n\n";
    section("Kmat = Hessian of K (7)", print_matrix(facm(symbolic.kmat)), print_matrix(d.kmat));
    section("S = diag(I_i eb_i) (6)", print_matrix(facm(symbolic.smat)), print_matrix(d.smat));
    section("Killing metric g = -1/2 Tr(ad ad)", print_matrix(facm(symbolic.killing)), print_matrix(d.killing));
    {
        std::ostringstream ss, sp;
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    if (!symbolic.structure[k][i][j].is_zero()) {
                        ss << "C^" << k + 1 << "_" << i + 1 << j + 1 << " = " << fac(symbolic.structure[k][i][j]) << "\n";
                        sp << "C^" << k + 1 << "_" << i + 1 << j + 1 << " = " << d.structure[k][i][j] << "\n";
                    }
        section("Structure constants [E_i, E_j] = C^k_ij E_k (non-zero ones)", ss.str(), sp.str());
    }
    section("H(pi) (8)", print_ex(expand(symbolic.energy.subs(to_eb))) + "\n", print_ex(d.energy) + "\n");
    section("K(pi) (7)", print_ex(fac(symbolic.casimir)) + "\n", print_ex(d.casimir) + "\n");
    section("rhs = ad*_{S^-1 pi} pi", print_matrix(facm(symbolic.rhs)), print_matrix(d.rhs));
    section("D = det(1 - X^K/2)", print_ex(fac(symbolic.cayley_det)) + "\n", print_ex(d.cayley_det) + "\n");
    section("cay(X^K) = N / D, N =", print_matrix(facm(symbolic.cayley_num)), print_matrix(d.cayley_num));
    section("C(X) = cay(-X^K) = N_C / D, N_C =", print_matrix(facm(symbolic.cminus_num)), print_matrix(d.cminus_num));
    auto in_eb = [&](const matrix &m) { return ex_to<matrix>(m.subs(to_eb)); };
    section("Lewis-Simo residual F(X; pi, dt) (31)", print_matrix(in_eb(symbolic.ls_f)), print_matrix(d.ls_f));
    section("Lewis-Simo Jacobian DF", print_matrix(in_eb(symbolic.ls_df)), print_matrix(d.ls_df));
    {
        // The fused Newton kernel's named stages, in evaluation order (derive.hpp).
        auto stages_text = [&](const derivation &dd, bool eb_form) {
            std::ostringstream o;
            auto show = [&](const ex &e) { return eb_form ? fac(e) : e; };
            for (const auto &st : dd.newton_stages) o << st.first << " = " << show(st.second) << "\n";
            for (unsigned i = 0; i < 4; ++i) o << "y" << i + 1 << " = " << show(dd.newton_y(i, 0)) << "\n";
            for (const auto &st : dd.update_stages) o << st.first << " = " << show(st.second) << "\n";
            o << "den = " << show(dd.homog_den) << "\n";
            // next = pi + (v/2 - y4 u) / den, as derive.cpp builds it (GiNaC renormalises 1/den)
            for (unsigned i = 0; i < 3; ++i)
                o << "next" << i + 1 << " = pi" << i + 1 << " + (vy" << i + 1 << "/2 - y4*uy" << i + 1 << ")/den\n";
            return o.str();
        };
        section("Lewis-Simo Newton iteration (kernel ls_newton): named stages, x_new = y / y4, next = C(X_new) pi",
                stages_text(symbolic, true), stages_text(d, false));
    }
    section("Munthe-Kaas residual F_MK (50)", print_matrix(in_eb(symbolic.mk_f)), print_matrix(d.mk_f));
    section("Munthe-Kaas DF(0) (52) corrected", print_matrix(facm(symbolic.mk_df0)), print_matrix(d.mk_df0));
    section("Omega = I^-1 pi", print_matrix(symbolic.omega), print_matrix(d.omega));
    section("Omega_dot = I^-1 rhs", print_matrix(facm(symbolic.omega_dot)), print_matrix(d.omega_dot));
    section("MRP rate s_dot (negative of (58))", print_matrix(symbolic.mrp_rate), print_matrix(d.mrp_rate));
    a << "## Certificates\n\nEach identity is checked exactly (rational normal form or polynomial expansion)";
    a << (info.parametric ? " in the symbols I_i, eps_i.\n\n" : " for the symbolic derivation and again for this scene's numbers.\n\n");
    a << "| certificate | statement | source | result |\n|---|---|---|---|\n";
    for (const certificate &c : certs)
        a << "| " << c.name << " | " << c.statement << " | " << c.source << " | " << (c.passed ? "pass" : "FAIL") << " |\n";
    a << "\n## Kernels emitted\n\n| kernel | operations as a tree | after CSE |\n|---|---|---|\n";
    for (const kernel &k : ks) a << "| " << prefix << k.name << " | " << out.ops[k.name].tree << " | " << out.ops[k.name].cse << " |\n";
    if (info.parametric) a << "\nBound parameter block: " << hoist.slots().size() << " slots, filled once by " << prefix << "bind.\n";
    out.audit = a.str();
    return out;
}

}  // namespace sok3
