// sok3gen: the canonical form of an expression (see canon.hpp).
#include "canon.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

using namespace GiNaC;

namespace sok3 {

namespace {

bool has_symbol(const ex &e)
{
    if (is_a<symbol>(e)) return true;
    for (size_t i = 0; i < e.nops(); ++i)
        if (has_symbol(e.op(i))) return true;
    return false;
}

// The text of n where it is an operand of a product or a power.
std::string operand_text(const cnode *n) { return n->kind == cnode::add ? "(" + n->text + ")" : n->text; }

// The text of coeff * n as a term of a sum (with its sign).
std::string term_text(const cterm &t)
{
    if (!t.node) return number_text(t.coeff);
    if (t.coeff.is_equal(1)) return operand_text(t.node);
    if (t.coeff.is_equal(-1)) return "-" + operand_text(t.node);
    return number_text(t.coeff) + "*" + operand_text(t.node);
}

// Sort key of a term: the constant term first, then by the text of the node.
const std::string &term_key(const cterm &t)
{
    static const std::string empty;
    return t.node ? t.node->text : empty;
}

// Canonical order of the terms of a sum: positive ones first (a sum then starts with a minus
// only when every term is negative), each group by text.
void order_terms(std::vector<cterm> &terms)
{
    std::sort(terms.begin(), terms.end(), [](const cterm &a, const cterm &b) {
        const bool na = a.coeff.is_negative(), nb = b.coeff.is_negative();
        if (na != nb) return nb;
        return term_key(a) < term_key(b);
    });
}

std::string sum_text(const std::vector<cterm> &terms)
{
    std::string out;
    for (const cterm &t : terms) {
        if (out.empty()) {
            out = term_text(t);
        } else if (t.coeff.is_negative()) {
            out += "-" + term_text({-t.coeff, t.node});
        } else {
            out += "+" + term_text(t);
        }
    }
    return out;
}

// Products: plain factors, then sums (and their powers), then reciprocals; each group by text.
int factor_group(const cnode *f)
{
    if (f->kind == cnode::power && f->exponent < 0) return 2;
    const cnode *b = f->kind == cnode::power ? f->base : f;
    return b->kind == cnode::add ? 1 : 0;
}

void order_factors(std::vector<const cnode *> &fs)
{
    std::sort(fs.begin(), fs.end(), [](const cnode *a, const cnode *b) {
        const int ga = factor_group(a), gb = factor_group(b);
        if (ga != gb) return ga < gb;
        return a->text < b->text;
    });
}

std::string product_text(const numeric &c, const std::vector<const cnode *> &fs)
{
    std::string out = c.is_equal(1) ? "" : c.is_equal(-1) ? "-" : number_text(c) + "*";
    for (size_t i = 0; i < fs.size(); ++i) out += (i ? "*" : "") + operand_text(fs[i]);
    return out;
}

std::string power_text(const cnode *b, long n)
{
    return operand_text(b) + (n < 0 ? "^(" + std::to_string(n) + ")" : "^" + std::to_string(n));
}

}  // namespace

std::string number_text(const numeric &v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

bool cnode::has_reciprocal() const
{
    if (kind != mul) return false;
    for (const cnode *f : factors)
        if (f->kind == power && f->exponent < 0) return true;
    return false;
}

std::string canon::text(const cterm &t)
{
    if (!t.node) return number_text(t.coeff);
    if (t.coeff.is_equal(1)) return t.node->text;
    if (t.node->kind == cnode::add && t.coeff.is_equal(-1)) {
        std::vector<cterm> neg = t.node->terms;
        for (cterm &u : neg) u.coeff = -u.coeff;
        order_terms(neg);
        return sum_text(neg);
    }
    if (t.node->kind == cnode::mul) return product_text(t.coeff * t.node->coeff, t.node->factors);
    return term_text(t);
}

const cnode *canon::intern(std::unique_ptr<cnode> n)
{
    auto it = pool_.find(n->text);
    if (it != pool_.end()) return it->second.get();
    const cnode *p = n.get();
    pool_.emplace(n->text, std::move(n));
    return p;
}

cterm canon::term(const ex &e)
{
    auto it = memo_.find(e);
    if (it != memo_.end()) return it->second;
    const cterm t = convert(e);
    memo_.emplace(e, t);
    return t;
}

// The sum of terms, merged, zeros dropped: a number, one term, or sign * (a sum node), written
// with its canonical sign unless keep_sign.
cterm canon::sum(const std::vector<cterm> &in, bool keep_sign)
{
    std::vector<cterm> terms;
    numeric constant = 0;
    for (const cterm &t : in) {
        if (!t.node) {
            constant += t.coeff;
            continue;
        }
        auto same = std::find_if(terms.begin(), terms.end(), [&](const cterm &u) { return u.node == t.node; });
        if (same != terms.end())
            same->coeff += t.coeff;
        else
            terms.push_back(t);
    }
    terms.erase(std::remove_if(terms.begin(), terms.end(), [](const cterm &t) { return t.coeff.is_zero(); }), terms.end());
    if (terms.empty()) return {constant, nullptr};
    if (terms.size() == 1 && constant.is_zero()) return terms[0];
    if (!constant.is_zero()) terms.push_back({constant, nullptr});
    numeric sign = 1;
    if (!keep_sign) {
        long pos = 0, neg = 0;
        const cterm *lead = nullptr;
        for (const cterm &t : terms) {
            (t.coeff.is_negative() ? neg : pos) += 1;
            if (!lead || term_key(t) < term_key(*lead)) lead = &t;
        }
        if (neg > pos || (neg == pos && lead->coeff.is_negative())) sign = -1;
        for (cterm &t : terms) t.coeff *= sign;
    }
    order_terms(terms);
    std::unique_ptr<cnode> n(new cnode);
    n->kind = cnode::add;
    n->constant = true;
    ex v = 0;
    for (const cterm &t : terms) {
        v += t.node ? t.coeff * t.node->value : ex(t.coeff);
        n->constant = n->constant && (!t.node || t.node->constant);
    }
    n->value = v;
    n->terms = terms;
    n->text = sum_text(terms);
    return {sign, intern(std::move(n))};
}

const cnode *canon::negated(const cnode *s)
{
    std::vector<cterm> terms = s->terms;
    for (cterm &t : terms) t.coeff = -t.coeff;
    return sum(terms, true).node;
}

const cnode *canon::distributed(const numeric &c, const cnode *s)
{
    std::vector<cterm> terms = s->terms;
    for (cterm &t : terms) t.coeff *= c;
    return sum(terms, true).node;
}

const cnode *canon::product(std::vector<const cnode *> fs)
{
    if (fs.size() == 1) return fs[0];
    order_factors(fs);
    std::unique_ptr<cnode> n(new cnode);
    n->kind = cnode::mul;
    n->constant = true;
    ex v = 1;
    for (const cnode *f : fs) {
        v *= f->value;
        n->constant = n->constant && f->constant;
    }
    n->value = v;
    n->factors = fs;
    n->text = product_text(1, fs);
    return intern(std::move(n));
}

const cnode *canon::scaled(const numeric &c, const cnode *n)
{
    if (c.is_equal(1) && !(n->kind == cnode::mul && !n->coeff.is_equal(1))) return n;
    std::unique_ptr<cnode> m(new cnode);
    m->kind = cnode::mul;
    m->coeff = n->kind == cnode::mul ? c * n->coeff : c;
    m->factors = n->kind == cnode::mul ? n->factors : std::vector<const cnode *>{n};
    m->constant = n->constant;
    m->value = c * n->value;
    m->text = product_text(m->coeff, m->factors);
    if (m->coeff.is_equal(1) && m->factors.size() == 1) return m->factors[0];
    return intern(std::move(m));
}

const cnode *canon::power(const cnode *base, long k)
{
    if (k == 1) return base;
    if (k == 0) throw std::logic_error("canon: zero power");
    std::unique_ptr<cnode> n(new cnode);
    n->kind = cnode::power;
    n->base = base;
    n->exponent = k;
    n->constant = base->constant;
    n->value = pow(base->value, k);
    n->text = power_text(base, k);
    return intern(std::move(n));
}

const cnode *canon::root(const cterm &t)
{
    if (!t.node) return nullptr;
    if (t.coeff.is_equal(1)) return t.node;
    if (t.node->kind == cnode::add && t.coeff.is_equal(-1)) return negated(t.node);
    return scaled(t.coeff, t.node);
}

cterm canon::convert(const ex &e)
{
    if (is_a<numeric>(e) && ex_to<numeric>(e).is_rational()) return {ex_to<numeric>(e), nullptr};
    if (is_a<symbol>(e)) {
        std::unique_ptr<cnode> n(new cnode);
        n->kind = cnode::leaf;
        n->value = e;
        n->text = ex_to<symbol>(e).get_name();
        return {1, intern(std::move(n))};
    }
    if (is_a<add>(e)) {
        std::vector<cterm> terms;
        for (size_t i = 0; i < e.nops(); ++i) {
            const cterm t = term(e.op(i));
            if (t.node && t.node->kind == cnode::add)
                for (const cterm &u : t.node->terms) terms.push_back({t.coeff * u.coeff, u.node});
            else
                terms.push_back(t);
        }
        return sum(terms, false);
    }
    if (is_a<mul>(e) || (is_a<GiNaC::power>(e) && e.op(1).info(info_flags::integer))) {
        // factors as (base, exponent), merged by base
        numeric c = 1;
        std::vector<std::pair<const cnode *, long>> fs;
        auto add_factor = [&](const cnode *f, long k) {
            const cnode *b = f->kind == cnode::power ? f->base : f;
            const long m = (f->kind == cnode::power ? f->exponent : 1) * k;
            auto same = std::find_if(fs.begin(), fs.end(), [&](const std::pair<const cnode *, long> &p) { return p.first == b; });
            if (same != fs.end())
                same->second += m;
            else
                fs.push_back({b, m});
        };
        auto add_term = [&](const cterm &t, long k) {
            c *= t.coeff.power(k);
            if (!t.node) return;
            if (t.node->kind == cnode::mul) {
                c *= t.node->coeff.power(k);
                for (const cnode *f : t.node->factors) add_factor(f, k);
            } else {
                add_factor(t.node, k);
            }
        };
        if (is_a<GiNaC::power>(e)) {
            const long k = ex_to<numeric>(e.op(1)).to_long();
            const cterm b = term(e.op(0));
            if (!b.node) return {b.coeff.power(k), nullptr};
            add_term(b, k);
        } else {
            for (size_t i = 0; i < e.nops(); ++i) add_term(term(e.op(i)), 1);
        }
        std::vector<const cnode *> factors;
        for (const auto &p : fs)
            if (p.second != 0) factors.push_back(power(p.first, p.second));
        if (factors.empty()) return {c, nullptr};
        return {c, product(factors)};
    }
    // A number that is not rational, a constant, a function or a non-integer power: opaque.
    std::unique_ptr<cnode> n(new cnode);
    n->kind = cnode::opaque;
    n->value = e;
    n->constant = !has_symbol(e);
    if (is_a<function>(e)) {
        std::string args;
        for (size_t i = 0; i < e.nops(); ++i) args += (i ? "," : "") + text(e.op(i));
        n->text = ex_to<function>(e).get_name() + "(" + args + ")";
    } else if (is_a<GiNaC::power>(e)) {
        const cterm b = term(e.op(0));
        const std::string bt = b.node && b.coeff.is_equal(1) && b.node->kind != cnode::add ? b.node->text : "(" + text(b) + ")";
        n->text = e.op(1).is_equal(numeric(1, 2)) ? "sqrt(" + text(b) + ")" : bt + "^(" + text(e.op(1)) + ")";
    } else if (is_a<constant>(e) || is_a<numeric>(e)) {
        std::ostringstream os;
        os << e;
        n->text = os.str();
    } else {
        throw std::logic_error(std::string("canonical form: unsupported expression ") + ex_to<basic>(e).class_name());
    }
    return {1, intern(std::move(n))};
}

}  // namespace sok3
