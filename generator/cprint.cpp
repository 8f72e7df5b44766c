// sok3gen: C expressions from canonical forms (see cprint.hpp).
#include "cprint.hpp"

#include "digits.hpp"

#include <cln/integer.h>
#include <cln/integer_io.h>
#include <cln/rational.h>
#include <cln/real.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

using namespace GiNaC;

namespace sok3 {

std::string c_literal(const numeric &v)
{
    // Exact decimal rounding of the rational to 40 significant digits.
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
    out << sign << "SOK3_K(" << mant[0] << '.' << mant.substr(1) << 'e' << (e < 0 ? "-" : "+") << (e < 0 ? -e : e) << ")";
    return out.str();
}

namespace {

// A number-valued expression as a rational at 50 digits, beyond every kit type.
numeric approximation(const ex &v)
{
    if (is_a<numeric>(v) && ex_to<numeric>(v).is_rational()) return ex_to<numeric>(v);
    const digits_guard guard(50);
    const ex e = evalf(v);
    if (!is_a<numeric>(e) || !ex_to<numeric>(e).is_real()) throw std::logic_error("a kernel constant is not a real number");
    return numeric(cln::rational(cln::the<cln::cl_R>(ex_to<numeric>(e).to_cl_N())));
}

bool same_value(const ex &a, const ex &b)
{
    if (is_a<numeric>(a) && is_a<numeric>(b)) return ex_to<numeric>(a).is_equal(ex_to<numeric>(b));
    return normal(a - b).is_zero();
}

// Integers and 1/2, 1/4: exact in every type, printed as they are (2, 0.5) in every type.
bool trivial(const ex &v, std::string &text)
{
    if (!is_a<numeric>(v)) return false;
    const numeric a = abs(ex_to<numeric>(v));
    if (a.is_integer() && a <= 1024) {
        text = number_text(a);
        return true;
    }
    if (a.is_equal(numeric(1, 2)) || a.is_equal(numeric(1, 4))) {
        text = a.is_equal(numeric(1, 2)) ? "0.5" : "0.25";
        return true;
    }
    return false;
}

bool negative(const ex &v) { return approximation(v).is_negative(); }

}  // namespace

std::string c_number(const ex &v) { return c_literal(approximation(v)); }

// ---- cse_writer ----

cse_writer::cse_writer(canon &c, const std::vector<named_value> &meanings)
    : canon_(c), meanings_(meanings)
{
}

void cse_writer::leaf(const ex &symbol, const std::string &c_name)
{
    leaves_[symbol] = c_name;
    reserved_.insert(c_name);
}

bool cse_writer::read(const ex &symbol) const
{
    auto it = leaves_.find(symbol);
    return it != leaves_.end() && leaf_read_.count(it->second);
}

bool cse_writer::taken(const std::string &name) const
{
    if (reserved_.count(name)) return true;
    for (const declared &d : constants_)
        if (d.name == name) return true;
    return false;
}

void cse_writer::prefer(const cterm &value, const std::string &name)
{
    const cnode *r = canon_.root(value);
    if (!r || r->constant || r->kind == cnode::leaf || preferred_.count(r) || names_.count(r)) return;
    if (taken(name)) throw std::logic_error("two values of a kernel are both named " + name);
    preferred_[r] = name;
    reserved_.insert(name);
}

std::string cse_writer::value(const cterm &t)
{
    if (!t.node) return constant(t.coeff);
    if (t.node->constant) return constant(t.coeff * t.node->value);
    return ref(canon_.root(t));
}

std::string cse_writer::by_value_name(const numeric &approx)
{
    // FFTW's names: KP + the integer part + _ + nine decimals (KP559016994 = 0.559016994...).
    const cln::cl_RA r = cln::the<cln::cl_RA>(approx.to_cl_N());
    const cln::cl_I n = cln::floor1(r);
    const cln::cl_I f = cln::floor1((r - n) * cln::cl_I(1000000000));
    std::ostringstream os;
    os << "KP";
    if (!cln::zerop(n)) os << n << '_';
    char frac[32];
    std::snprintf(frac, sizeof frac, "%09ld", cln::cl_I_to_long(f));
    os << frac;
    std::string name = os.str();
    for (int k = 2; taken(name); ++k) name = os.str() + "_" + std::to_string(k);
    return name;
}

// The C text of a positive or negative number-valued v standing alone.
std::string cse_writer::constant(const ex &v)
{
    bool neg = false;
    const std::string c = coefficient(v, neg);
    return neg ? "-" + c : c;
}

// The C text of v as a coefficient: v = (negate ? -1 : 1) * text. A constant equal to a named
// quantity takes its name (with the sign it has); other non-trivial ones are named by value.
std::string cse_writer::coefficient(const ex &v, bool &negate)
{
    std::string text;
    if (trivial(v, text)) {
        negate = ex_to<numeric>(v).is_negative();
        return text;
    }
    for (const declared &d : constants_) {
        if (same_value(d.value, v)) {
            negate = false;
            return d.name;
        }
        if (same_value(d.value, -v)) {
            negate = true;
            return d.name;
        }
    }
    // Not declared yet: a named quantity equal to v or to -v, else by the value of |v|.
    declared d;
    for (int s = 1; s >= -1 && d.name.empty(); s -= 2)
        for (const named_value &m : meanings_)
            if (same_value(m.value, s * v) && !taken(m.name)) {
                d.name = m.name;
                d.value = s * v;
                break;
            }
    if (d.name.empty()) {
        d.value = negative(v) ? ex(-v) : v;
        d.name = by_value_name(approximation(d.value));
    }
    d.comment = is_a<numeric>(d.value) ? number_text(ex_to<numeric>(d.value)) : canon_.text(d.value);
    for (const named_value &m : meanings_)
        if (same_value(m.value, d.value)) d.comment += " = " + m.formula;
    d.literal = c_number(d.value);
    constants_.push_back(d);
    negate = !same_value(d.value, v);
    return d.name;
}

std::string cse_writer::constants() const
{
    std::string out;
    for (const declared &d : constants_)
        out += "    const SOK3_R " + d.name + " = " + d.literal + "; /* " + d.comment + " */\n";
    return out;
}

namespace {

// Whether c * sum costs fewer operations written term by term (c * (a + 2 b) as c a + 2c b) than
// as a product with the sum: each term with a coefficient +-1 that loses it costs a
// multiplication, each that gains it saves one. Ties go term by term (a shorter chain).
bool distributes(const numeric &c, const cnode *sum)
{
    long delta = 0;
    for (const cterm &t : sum->terms) {
        if (!t.node) continue;
        const bool unit = t.coeff.is_equal(1) || t.coeff.is_equal(-1);
        const numeric d = c * t.coeff;
        const bool unit_after = d.is_equal(1) || d.is_equal(-1);
        delta += (unit && !unit_after ? 1 : 0) - (!unit && unit_after ? 1 : 0);
    }
    return delta <= 1;
}

}  // namespace

// The node a value is written as: c * sum as a sum term by term when that is cheaper and the
// sum is not already a temporary (-sum always: it is a negation of that temporary or a sum).
const cnode *cse_writer::written(const cnode *n) const
{
    if (n->kind != cnode::mul || n->factors.size() != 1 || n->factors[0]->kind != cnode::add) return n;
    const cnode *s = n->factors[0];
    if (n->coeff.is_equal(-1)) return canon_.negated(s);
    if (names_.count(s) || !distributes(n->coeff, s)) return n;
    return canon_.distributed(n->coeff, s);
}

// The C expression for a node: a leaf, or a temporary (made on first use).
std::string cse_writer::ref(const cnode *given)
{
    if (given->constant) return constant(given->value);
    if (given->kind == cnode::leaf) {
        auto it = leaves_.find(given->value);
        if (it == leaves_.end()) throw std::logic_error("unbound symbol in kernel: " + given->text);
        leaf_read_.insert(it->second);
        return it->second;
    }
    auto it = names_.find(given);
    if (it != names_.end()) return it->second;
    const cnode *n = written(given);
    it = names_.find(n);
    if (it != names_.end()) return names_[given] = it->second;
    std::string code;
    // A sum whose negation is already a temporary: one negation instead of the sum again.
    auto neg = n->kind == cnode::add ? names_.find(canon_.negated(n)) : names_.end();
    if (neg != names_.end()) {
        code = "-" + neg->second;
        ++ops_;
    } else {
        code = build(n);
    }
    auto p = preferred_.find(given);
    if (p == preferred_.end()) p = preferred_.find(n);
    const std::string name = p != preferred_.end() ? p->second : "t" + std::to_string(++count_);
    body_ += "    const SOK3_R " + name + " = " + code + ";\n";
    names_[n] = names_[given] = name;
    return name;
}

std::string cse_writer::build(const cnode *n)
{
    if (n->kind == cnode::add) {
        std::string out;
        for (const cterm &t : n->terms) {
            bool neg = false;
            std::string term;
            if (!t.node || t.node->constant) {
                term = coefficient(t.node ? t.coeff * t.node->value : ex(t.coeff), neg);
            } else if (t.coeff.is_equal(1) || t.coeff.is_equal(-1)) {
                neg = t.coeff.is_negative();
                term = ref(t.node);
            } else if (t.node->has_reciprocal()) {
                // the coefficient goes before the reciprocal (see mul)
                neg = t.coeff.is_negative();
                term = ref(canon_.scaled(abs(t.coeff), t.node));
            } else {
                term = coefficient(t.coeff, neg) + " * " + ref(t.node);
                ++ops_;
            }
            if (out.empty()) {
                out = neg ? "-" + term : term;
                if (neg) ++ops_;  // unary minus
            } else {
                out += (neg ? " - " : " + ") + term;
                ++ops_;
            }
        }
        return out;
    }
    if (n->kind == cnode::mul) {
        // the number (coefficient and constant factors), the other factors, the reciprocals
        ex k = n->coeff;
        std::vector<const cnode *> consts, other, recip, rest;
        for (const cnode *f : n->factors) {
            if (f->constant) {
                k *= f->value;
                consts.push_back(f);
            } else {
                (f->kind == cnode::power && f->exponent < 0 ? recip : other).push_back(f);
                rest.push_back(f);
            }
        }
        // A product with a reciprocal: the number and the other factors first, the reciprocal
        // (usually the last value to be ready) last, so that it ends the chain.
        if (!recip.empty() && !other.empty()) {
            ++ops_;
            std::vector<const cnode *> first = consts;
            first.insert(first.end(), other.begin(), other.end());
            return ref(canon_.scaled(n->coeff, canon_.product(first))) + " * " + ref(canon_.product(recip));
        }
        if (rest.empty()) throw std::logic_error("a constant product reached the C printer");
        if (!k.is_equal(1)) {
            ++ops_;
            const std::string r = ref(canon_.product(rest));
            if (k.is_equal(-1)) return "-" + r;
            bool neg = false;
            const std::string c = coefficient(k, neg);
            return (neg ? "-" : "") + c + " * " + r;
        }
        std::string out;
        for (const cnode *f : rest) {
            if (!out.empty()) {
                out += " * ";
                ++ops_;
            }
            out += ref(f);
        }
        return out;
    }
    if (n->kind == cnode::power) {
        if (n->exponent < 0) {
            ++ops_;
            return "1 / " + ref(canon_.power(n->base, -n->exponent));
        }
        // binary powering through shared temporaries: b^n = b^(n/2) * b^(n - n/2)
        ++ops_;
        return ref(canon_.power(n->base, n->exponent / 2)) + " * " + ref(canon_.power(n->base, n->exponent - n->exponent / 2));
    }
    throw std::logic_error("unsupported expression in a kernel: " + n->text);
}

// ---- operation counts ----

namespace {

long node_ops(const cnode *n)
{
    if (!n || n->constant || n->kind == cnode::leaf || n->kind == cnode::opaque) return 0;
    if (n->kind == cnode::add) {
        long k = static_cast<long>(n->terms.size()) - 1;
        for (size_t i = 0; i < n->terms.size(); ++i) {
            const cterm &t = n->terms[i];
            const bool scaled = t.node && !t.node->constant && !t.coeff.is_equal(1) && !t.coeff.is_equal(-1);
            k += (scaled ? 1 : 0) + (i == 0 && t.coeff.is_negative() ? 1 : 0) + node_ops(t.node);
        }
        return k;
    }
    if (n->kind == cnode::mul) {
        bool scaled = !n->coeff.is_equal(1);
        long k = 0, factors = 0;
        for (const cnode *f : n->factors) {
            if (f->constant) {
                scaled = true;
                continue;
            }
            ++factors;
            k += node_ops(f);
        }
        return k + (factors - 1) + (scaled ? 1 : 0);
    }
    const long m = n->exponent < 0 ? -n->exponent : n->exponent;
    return (n->exponent < 0 ? 1 : 0) + (m - 1) + node_ops(n->base);
}

}  // namespace

long tree_ops(canon &c, const cterm &t) { return t.node && t.node->constant ? 0 : node_ops(c.root(t)); }

// ---- par_block ----

par_block::par_block(canon &c, const lst &params, const std::vector<named_value> &meanings)
    : canon_(c), params_(params), meanings_(meanings)
{
    // Two generic rational points (I decreasing, every eps_i != 1): equal values there are
    // candidates for equal slots, confirmed symbolically.
    const numeric at[2][6] = {{numeric(13, 11), numeric(9, 10), numeric(7, 12), numeric(3, 17), numeric(-5, 19), numeric(7, 23)},
                              {numeric(17, 7), numeric(11, 6), numeric(5, 4), numeric(-2, 13), numeric(4, 11), numeric(9, 5)}};
    for (int k = 0; k < 2; ++k) {
        for (size_t i = 0; i < params_.nops() && i < 6; ++i) point_[k][params_.op(i)] = at[k][i];
        for (const named_value &m : meanings_) meaning_probes_[k].push_back(probe(m.value, k));
    }
}

numeric par_block::probe(const ex &v, int point) const
{
    try {
        const ex p = v.subs(point_[point]);
        if (is_a<numeric>(p)) return ex_to<numeric>(p);
    } catch (const std::exception &) {
    }
    return numeric(0);  // no probe: compared symbolically only when both are zero
}

// v as +-1 times a product of two named values (k2 s2, -b1/I1), or "".
std::string par_block::describe(const ex &v, const numeric &p) const
{
    const numeric p2 = probe(v, 1);
    const size_t n = meanings_.size();
    for (size_t a = 0; a < n; ++a)
        for (size_t b = a; b < n; ++b)
            for (int sign = 1; sign >= -1; sign -= 2) {
                const numeric q = sign * meaning_probes_[0][a] * meaning_probes_[0][b];
                const numeric q2 = sign * meaning_probes_[1][a] * meaning_probes_[1][b];
                if (q.is_zero() || !p.is_equal(q) || !p2.is_equal(q2)) continue;
                if (!normal(v - sign * meanings_[a].value * meanings_[b].value).is_zero()) continue;
                std::string num, den;
                auto put = [&](const named_value &m, const std::string &power) {
                    const bool inv = m.math.compare(0, 2, "1/") == 0;
                    std::string &part = inv ? den : num;
                    part += (part.empty() ? "" : " ") + (inv ? m.math.substr(2) : m.math) + power;
                };
                if (a == b) {
                    put(meanings_[a], "^2");
                } else {
                    put(meanings_[a], "");
                    put(meanings_[b], "");
                }
                const std::string d = den.find(' ') != std::string::npos ? "(" + den + ")" : den;
                return (sign < 0 ? "-" : "") + (num.empty() ? "1" : num) + (den.empty() ? "" : "/" + d);
            }
    return "";
}

ex par_block::operator()(const ex &e)
{
    const cterm t = canon_.term(e);
    return t.node ? t.coeff * hoist(t.node) : ex(t.coeff);
}

bool par_block::params_only(const cnode *n)
{
    if (n->constant) return false;
    auto it = only_.find(n);
    if (it != only_.end()) return it->second;
    bool only = true;
    if (n->kind == cnode::leaf) {
        only = false;
        for (const ex &p : params_)
            if (p.is_equal(n->value)) only = true;
    } else if (n->kind == cnode::add) {
        for (const cterm &t : n->terms) only = only && (!t.node || t.node->constant || params_only(t.node));
    } else if (n->kind == cnode::mul) {
        for (const cnode *f : n->factors) only = only && (f->constant || params_only(f));
    } else if (n->kind == cnode::power) {
        only = params_only(n->base);
    } else {
        only = false;
    }
    only_[n] = only;
    return only;
}

ex par_block::hoist(const cnode *n)
{
    if (n->constant || (n->kind == cnode::leaf && !params_only(n))) return n->value;
    if (params_only(n)) return make_slot(n->value);
    if (n->kind == cnode::add) {
        // Terms collected by their factors other than parameters: sum_j c_j P_j M = c slot(P) M
        // with c P = sum_j c_j P_j, c the rational content (the number stays in the code, the
        // slot is a quantity of its own): one slot and one product per distinct M (M = 1: the
        // parameter-only terms).
        ex other = 0;
        std::vector<std::pair<const cnode *, ex>> groups;  // (M or nullptr for 1, sum_j c_j P_j)
        for (const cterm &t : n->terms) {
            if (!t.node || t.node->constant) {
                other += t.node ? t.coeff * t.node->value : ex(t.coeff);
                continue;
            }
            ex p = t.coeff;
            const cnode *m = nullptr;
            if (params_only(t.node)) {
                p *= t.node->value;
            } else if (t.node->kind == cnode::mul) {
                std::vector<const cnode *> rest;
                for (const cnode *f : t.node->factors) {
                    if (f->constant || params_only(f))
                        p *= f->value;
                    else
                        rest.push_back(f);
                }
                m = canon_.product(rest);
            } else {
                m = t.node;
            }
            auto g = std::find_if(groups.begin(), groups.end(), [&](const std::pair<const cnode *, ex> &u) { return u.first == m; });
            if (g == groups.end())
                groups.push_back({m, p});
            else
                g->second += p;
        }
        for (const auto &g : groups) {
            const ex p = expand(g.second);
            if (p.is_zero()) continue;
            const numeric c = p.integer_content();
            const ex k = is_a<numeric>(p) ? p : c * make_slot(p / c);
            other += g.first ? k * hoist(g.first) : k;
        }
        return other;
    }
    if (n->kind == cnode::mul) {
        ex pure = 1, other = n->coeff;
        for (const cnode *f : n->factors) {
            if (f->constant)
                other *= f->value;
            else if (params_only(f))
                pure *= f->value;
            else
                other *= hoist(f);
        }
        return (pure.is_equal(1) ? ex(1) : make_slot(pure)) * other;
    }
    if (n->kind == cnode::power) return pow(hoist(n->base), n->exponent);
    throw std::logic_error("hoist: unsupported expression " + n->text);
}

ex par_block::make_slot(const ex &v)
{
    const numeric p = probe(v);
    for (const slot &s : slots_) {
        if (p.is_equal(s.probe) && normal(v - s.value).is_zero()) return s.symbol;
        if (p.is_equal(-s.probe) && normal(v + s.value).is_zero()) return -s.symbol;
    }
    slot s;
    int sign = 1;
    for (size_t i = 0; i < meanings_.size() && s.name.empty(); ++i)
        for (int k = 1; k >= -1; k -= 2)
            if (p.is_equal(k * meaning_probes_[0][i]) && normal(v - k * meanings_[i].value).is_zero()) {
                s.name = meanings_[i].name;
                s.formula = meanings_[i].formula;
                sign = k;
                break;
            }
    if (s.name.empty()) {
        s.name = "p" + std::to_string(slots_.size());
        const std::string d = describe(v, p);
        if (!d.empty()) s.formula = s.name + " = " + d;
    }
    s.symbol = symbol("par_" + s.name);
    s.value = normal(sign * v);
    s.probe = sign * p;
    slots_.push_back(s);
    return sign * s.symbol;
}

}  // namespace sok3
