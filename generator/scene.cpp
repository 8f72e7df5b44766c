// sok3gen: reading and validating a scene file (ARCHITECTURE.md, "The scene file").
//
// Checks run in a fixed order so that a scene with several problems always gets the
// same message: read, TOML syntax, unknown keys (in document order), then name, body,
// control, initial, run; within a section the keys in the order they are documented.

#include "digits.hpp"
#include "escape.hpp"
#include "scene.hpp"
#include "scene_limits.h" /* apps/sok3: the bounds the resolved texts' reader applies too */

#include <cln/integer.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <climits>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace sok3 {

// The method names, from the runtime's table (runtime/include/sok3/methods.def).
const std::vector<std::string> dynamics_names = {
#define SOK3_DYNAMICS_METHOD(name, NAME, bit, order, kernels) #name,
#include "sok3/methods.def"
#undef SOK3_DYNAMICS_METHOD
};
const std::vector<std::string> attitude_names = {
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) #name,
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
};
#define SOK3_NAME_(name) #name,
const std::vector<std::string> precision_names = {SOK3_PRECISIONS(SOK3_NAME_)};
#undef SOK3_NAME_

namespace {

using GiNaC::ex;
using GiNaC::numeric;

// Working precision for every comparison of values that are not rational.
constexpr long k_digits = 50;

// Two values that are not both rational count as equal when they differ by less than
// 1e-45 times max(1, |a|, |b|) (so absolutely for the O(1) values of a scene). GiNaC
// cannot always prove two closed forms equal (2 cos^2(3/10) against 1 + cos(3/5)), and
// at 50 digits each evaluation is off by about 1e-50 of its size: 1e-45 leaves five
// guard digits for the cancellation in a - b, while distinct closed forms built from a
// scene's few small inputs do not come that close. It decides I_i = I_j (refused: the
// order is strict), I_i + I_j = I_k (allowed) and eps_i = 1 (refused).
const char *const k_equal_tolerance = "1e-45";


std::string print(const ex &e)
{
    std::ostringstream os;
    os << e;
    return os.str();
}

// ---------------------------------------------------------------------------------------
// Exact expressions

bool is_allowed_identifier(const std::string &id)
{
    static const char *const allowed[] = {"sin",  "cos", "tan", "asin", "acos",
                                          "atan", "sqrt", "exp", "log", "Pi"};
    for (const char *a : allowed)
        if (id == a) return true;
    return false;
}

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The longest description, in bytes, and the longest name and model (docs/scene-format.md).
constexpr std::size_t k_max_description = SOK3_MAX_DESCRIPTION;
constexpr std::size_t k_max_identifier = SOK3_MAX_IDENTIFIER;

// Bounds on one value (docs/scene-format.md, "Limits"), so that no scene can make the reader
// recurse without bound (GiNaC's parser recurses once per parenthesis and per sign after an
// operator) or compute huge exact numbers (GiNaC evaluates 2^(10^10) exactly while parsing).
// Decimal exponents beyond 400 are refused rather than expanded: the double range is within
// 1e-324..1e308, and every exact value is limited to 1000 digits anyway.
constexpr long k_max_decimal_exponent = 400;
constexpr std::size_t k_max_value_length = 1000;
constexpr int k_max_depth = 64;
constexpr long k_max_exact_digits = 1000;
// log10(2): bits to decimal digits, for the size estimates below
constexpr double k_log10_2 = 0.30102999566398120;

// why: what exceeded its bound; empty for the size of an exact value
struct too_large {
    std::string why;
};
constexpr long k_max_argument = 1000;

// The deepest nesting of the text: open parentheses plus the signs after an operator or at
// the start of a group, each of which GiNaC parses as a new sub-expression up to the group's
// end (the quirk in docs/scene-format.md).
int nesting_depth(const std::string &text)
{
    std::vector<int> signs{0};
    int depth = 0, deepest = 0;
    char previous = '(';  // the start acts as an open group
    for (char c : text) {
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') continue;
        if (c == '(') {
            signs.push_back(0);
            ++depth;
        } else if (c == ')' && signs.size() > 1) {
            depth -= 1 + signs.back();
            signs.pop_back();
        } else if ((c == '+' || c == '-') && std::strchr("(+-*/^", previous) != nullptr) {
            ++signs.back();
            ++depth;
        }
        deepest = std::max(deepest, depth);
        previous = c;
    }
    return deepest;
}

// The most bits of an integer in e (numerators and denominators of its rational numbers).
long max_bits(const ex &e)
{
    long bits = 0;
    for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
        if (GiNaC::is_a<numeric>(*it)) {
            const numeric &n = GiNaC::ex_to<numeric>(*it);
            if (!n.is_rational()) continue;
            bits = std::max({bits, static_cast<long>(cln::integer_length(cln::the<cln::cl_I>(n.numer().to_cl_N()))),
                             static_cast<long>(cln::integer_length(cln::the<cln::cl_I>(n.denom().to_cl_N())))});
        }
    return bits;
}

// [b, e) of the matching parenthesis group starting (forward) or ending (backward) at i, or
// false when unmatched (the text is then malformed, which GiNaC reports).
bool group_forward(const std::string &t, std::size_t i, std::size_t &end)
{
    int d = 0;
    for (std::size_t k = i; k < t.size(); ++k) {
        d += t[k] == '(' ? 1 : t[k] == ')' ? -1 : 0;
        if (d == 0) {
            end = k + 1;
            return true;
        }
    }
    return false;
}

// The base of the power whose `^` is at p: the primary just before it (a number, Pi, a group,
// a function applied to a group); "" if there is none.
std::string power_base(const std::string &t, std::size_t p)
{
    std::size_t e = p;
    while (e > 0 && std::isspace(static_cast<unsigned char>(t[e - 1]))) --e;
    if (e == 0) return "";
    std::size_t b = e;
    if (t[e - 1] == ')') {
        int d = 0;
        std::size_t k = e;
        while (k > 0) {
            --k;
            d += t[k] == ')' ? 1 : t[k] == '(' ? -1 : 0;
            if (d == 0) break;
        }
        if (d != 0) return "";
        b = k;
        while (b > 0 && is_ident_char(t[b - 1])) --b;  // a function's name
    } else {
        while (b > 0 && is_ident_char(t[b - 1])) --b;
    }
    return t.substr(b, e - b);
}

// The exponent of the power whose `^` is at p: the primary after it, or after a sign the rest of
// the enclosing group (GiNaC's quirk); "" if there is none.
std::string power_exponent(const std::string &t, std::size_t p)
{
    std::size_t b = p + 1;
    while (b < t.size() && std::isspace(static_cast<unsigned char>(t[b]))) ++b;
    if (b >= t.size()) return "";
    std::size_t e = b;
    if (t[b] == '+' || t[b] == '-') {
        for (int d = 0; e < t.size(); ++e) {
            if (t[e] == '(') ++d;
            if (t[e] == ')' && d-- == 0) break;
        }
    } else if (t[b] == '(') {
        if (!group_forward(t, b, e)) return "";
    } else {
        while (e < t.size() && is_ident_char(t[e])) ++e;
        std::size_t k = e;
        while (k < t.size() && std::isspace(static_cast<unsigned char>(t[k]))) ++k;
        if (e > b && is_ident_start(t[b]) && k < t.size() && t[k] == '(' && !group_forward(t, k, e)) return "";
    }
    return t.substr(b, e - b);
}

struct malformed {};
struct out_of_range {};

// GiNaC would read "0.7" as a float; every number literal with a point or an exponent
// is replaced by its exact rational in parentheses. Identifiers other than the allowed
// functions and Pi (GiNaC also knows I, Euler, Catalan, zeta, ...) and any character
// outside the expression alphabet make the text malformed.
std::string rewrite_decimals(const std::string &text)
{
    std::string out;
    std::size_t i = 0, n = text.size();
    while (i < n) {
        char c = text[i];
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
            out += c;
            ++i;
        } else if (is_ident_start(c)) {
            std::size_t j = i;
            while (j < n && is_ident_char(text[j])) ++j;
            std::string id = text.substr(i, j - i);
            if (!is_allowed_identifier(id)) throw malformed{};
            if (id != "Pi") {
                // A function needs a non-empty argument list: GiNaC's parser crashes on "sin()".
                std::size_t k = j;
                while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
                if (k >= n || text[k] != '(') throw malformed{};
                ++k;
                while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
                if (k >= n || text[k] == ')') throw malformed{};
            }
            out += id;
            i = j;
        } else if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(text[i + 1]))) {
            std::string whole, frac;
            bool exact_integer = true;
            while (i < n && is_digit(text[i])) whole += text[i++];
            if (i < n && text[i] == '.') {
                exact_integer = false;
                ++i;
                while (i < n && is_digit(text[i])) frac += text[i++];
            }
            long exponent = 0;
            if (i < n && (text[i] == 'e' || text[i] == 'E')) {
                std::size_t j = i + 1;
                bool negative = false;
                if (j < n && (text[j] == '+' || text[j] == '-')) negative = text[j++] == '-';
                if (j < n && is_digit(text[j])) {
                    exact_integer = false;
                    bool too_big = false;
                    while (j < n && is_digit(text[j])) {
                        if (!too_big) {
                            exponent = exponent * 10 + (text[j] - '0');
                            too_big = exponent > k_max_decimal_exponent;
                        }
                        ++j;
                    }
                    if (too_big) throw out_of_range{};
                    if (negative) exponent = -exponent;
                    i = j;
                }
            }
            if (exact_integer) {
                out += whole;
            } else {
                std::string digits = whole + frac;
                std::size_t nz = digits.find_first_not_of('0');
                digits = nz == std::string::npos ? "0" : digits.substr(nz);
                exponent -= static_cast<long>(frac.size());
                ex value = numeric(digits.c_str()) * GiNaC::pow(numeric(10), numeric(exponent));
                out += "(" + print(value) + ")";
            }
        } else if (c != '\0' && std::strchr("+-*/^()", c) != nullptr) {
            out += c;
            ++i;
        } else {
            throw malformed{};
        }
    }
    return out;
}

// The grammar of docs/scene-format.md on rewritten text (numbers are digits, identifiers
// allowed): signs and an operand, then binary operators each with signs and an operand; groups
// balanced. GiNaC's parser ends a sub-expression at an unexpected token and evaluates what it has
// built before it reports the error, while checked_read skips the bounds of a power whose
// exponent does not read: so "2^-30 +1e-400^-3(0" computed 2^-(30 + 10^1200) without end.
bool well_formed(const std::string &t)
{
    std::size_t i = 0, n = t.size();
    int depth = 0;
    auto blanks = [&] {
        while (i < n && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    };
    for (;;) {
        // an operand, after any signs
        for (blanks(); i < n && (t[i] == '+' || t[i] == '-'); blanks()) ++i;
        if (i >= n) return false;
        if (is_digit(t[i])) {
            while (i < n && is_digit(t[i])) ++i;
        } else if (is_ident_start(t[i])) {
            const std::size_t b = i;
            while (i < n && is_ident_char(t[i])) ++i;
            if (t.compare(b, i - b, "Pi") != 0) {
                blanks();
                if (i >= n || t[i] != '(') return false;
                ++i;
                ++depth;
                continue;
            }
        } else if (t[i] == '(') {
            ++i;
            ++depth;
            continue;
        } else {
            return false;
        }
        // closing groups, then a binary operator or the end
        for (blanks(); i < n && t[i] == ')'; blanks()) {
            if (depth == 0) return false;
            --depth;
            ++i;
        }
        if (i >= n) return depth == 0;
        if (t[i] == '\0' || std::strchr("+-*/^", t[i]) == nullptr) return false;
        ++i;
    }
}

// GiNaC's messages start with the function that threw ("power::eval(): division by
// zero"); the scene author wants only the reason.
std::string reason(const std::string &what)
{
    std::size_t p = what.find("(): ");
    if (p != std::string::npos) {
        bool name = p > 0;
        for (std::size_t i = 0; i < p && name; ++i)
            name = is_ident_char(what[i]) || what[i] == ':';
        if (name) return what.substr(p + 4);
    }
    return what;
}

// The 50-digit value of an exact expression already known to be numeric.
numeric evaluate(const ex &e)
{
    digits_guard guard(k_digits);
    ex v = e.evalf();
    if (!GiNaC::is_a<numeric>(v)) throw malformed{};
    return GiNaC::ex_to<numeric>(v);
}

// sign(a - b), exactly for rationals and at 50 digits otherwise.
int compare(const ex &a, const ex &b)
{
    ex d = a - b;
    if (GiNaC::is_a<numeric>(d) && GiNaC::ex_to<numeric>(d).is_rational())
        return GiNaC::ex_to<numeric>(d).csgn();
    digits_guard guard(k_digits);
    numeric dv = GiNaC::ex_to<numeric>(d.evalf()).real();
    numeric av = GiNaC::abs(GiNaC::ex_to<numeric>(a.evalf()));
    numeric bv = GiNaC::abs(GiNaC::ex_to<numeric>(b.evalf()));
    numeric scale = std::max({numeric(1), av, bv},
                             [](const numeric &x, const numeric &y) { return x < y; });
    if (GiNaC::abs(dv) < numeric(k_equal_tolerance) * scale) return 0;
    return dv.csgn();
}

// GiNaC's reader, strict: an unknown symbol throws instead of becoming a free symbol. GiNaC's
// default function table is used as is: rewrite_decimals() has already refused every identifier
// but the allowed functions and Pi. (A table of our own reader functions is not safe: GiNaC 1.8
// tells its serial numbers from reader pointers by the low address bit, so an unaligned
// function would be taken for a serial.)
ex ginac_read(const std::string &text)
{
    GiNaC::parser reader(GiNaC::symtab(), true);
    return reader(text);
}

// Each text checked_read has read: its value, or nullopt when it did not read.
using read_memo = std::map<std::string, std::optional<ex>>;

ex checked_read(const std::string &text, read_memo &memo);

// Parses rewritten text after checking that no power in it would be too large to compute: each
// power's base and exponent are read first (themselves checked, each text once: memo), and
// |exponent| times the base's largest integer, in digits, must stay within k_max_exact_digits.
// A base or exponent that does not read is left to the whole text's reading to report.
ex checked_read_once(const std::string &text, read_memo &memo)
{
    for (std::size_t p = text.find('^'); p != std::string::npos; p = text.find('^', p + 1)) {
        const std::string base = power_base(text, p), exponent = power_exponent(text, p);
        if (base.empty() || exponent.empty() || base == text || exponent == text) continue;
        ex b, x;
        try {
            b = checked_read(base, memo);
            x = checked_read(exponent, memo);
        } catch (const too_large &) {
            throw;
        } catch (const std::exception &) {
            continue;
        }
        if (GiNaC::is_a<numeric>(b) && (b.is_zero() || GiNaC::abs(GiNaC::ex_to<numeric>(b)).is_equal(1))) continue;
        double size;
        {
            digits_guard guard(k_digits);
            // A complex exponent counts by its modulus: 2^((asin(10^100))^3) has a real part of
            // -2.5e5 and took 20 s at 50 digits (found by fuzz_value).
            const ex xv = x.evalf();
            if (!GiNaC::is_a<numeric>(xv)) continue;
            const numeric ax = GiNaC::abs(GiNaC::ex_to<numeric>(xv));
            size = ax > numeric(1000000000) ? HUGE_VAL : ax.to_double();  // to_double could overflow
        }
        if (size * static_cast<double>(std::max(1L, max_bits(b) - 1)) * k_log10_2 > static_cast<double>(k_max_exact_digits))
            throw too_large{""};
    }
    // exp and the trigonometric functions of a huge argument are wrong at 50 digits, silently
    // (CLN's exponent wraps: exp(exp(exp(exp(10)))) came out as e; sin(10^300) needs 350 digits);
    // a complex argument counts by its modulus (sin(10^4 I) is cosh of it).
    for (const char *f : {"exp", "sin", "cos", "tan"}) {
        const std::size_t n = std::strlen(f);
        for (std::size_t p = text.find(f); p != std::string::npos; p = text.find(f, p + 1)) {
            if ((p > 0 && is_ident_char(text[p - 1])) || (p + n < text.size() && is_ident_char(text[p + n])))
                continue;  // asin, acos, atan
            std::size_t open = p + n, end;
            while (open < text.size() && std::isspace(static_cast<unsigned char>(text[open]))) ++open;
            if (open >= text.size() || text[open] != '(' || !group_forward(text, open, end)) continue;
            ex a;
            try {
                a = checked_read(text.substr(open, end - open), memo);
            } catch (const too_large &) {
                throw;
            } catch (const std::exception &) {
                continue;
            }
            digits_guard guard(k_digits);
            const ex av = a.evalf();
            if (GiNaC::is_a<numeric>(av) && GiNaC::abs(GiNaC::ex_to<numeric>(av)) > numeric(k_max_argument))
                throw too_large{std::string("argument of ") + f + " beyond " + std::to_string(k_max_argument) +
                                " in magnitude"};
        }
    }
    return ginac_read(text);
}

// checked_read_once, each text once. A text that did not read is remembered too: the exponent of
// a signed power is the rest of its group, so each power in it is read again inside every power
// before it, and a chain of powers GiNaC refuses ("2^-3 ^ 0-1 + 2^-3 ^ 0-1 + ...") took time
// exponential in its length (13 s for 276 characters; found by fuzz_value).
ex checked_read(const std::string &text, read_memo &memo)
{
    const auto known = memo.find(text);
    if (known != memo.end()) {
        if (known->second) return *known->second;
        throw std::invalid_argument(text + ": does not read");  // as the first time: skipped
    }
    try {
        ex value = checked_read_once(text, memo);
        memo.emplace(text, value);
        return value;
    } catch (const too_large &) {
        throw;
    } catch (const std::exception &) {
        memo.emplace(text, std::nullopt);
        throw;
    }
}

}  // namespace

ex parse_exact(const std::string &text, const std::string &where)
{
    auto fail_malformed = [&]() -> scene_error {
        return scene_error(where + ": malformed number or expression " + quote(text));
    };
    auto fail_evaluate = [&](const std::string &why) -> scene_error {
        return scene_error(where + ": cannot evaluate " + quote(text) + ": " + why);
    };

    if (nesting_depth(text) > k_max_depth)
        throw scene_error(where + ": nested deeper than " + std::to_string(k_max_depth) +
                          " levels (parentheses and signs) in " + quote(text));
    if (text.size() > k_max_value_length)
        throw scene_error(where + ": longer than " + std::to_string(k_max_value_length) + " characters: " +
                          quote(text));

    std::string rewritten;
    try {
        rewritten = rewrite_decimals(text);
        if (!well_formed(rewritten)) throw malformed{};
    } catch (const malformed &) {
        throw fail_malformed();
    } catch (const out_of_range &) {
        throw fail_evaluate("decimal exponent out of range");
    }

    const std::string too_large_why =
        "exact value beyond " + std::to_string(k_max_exact_digits) + " digits";
    ex value;
    try {
        read_memo memo;
        value = checked_read(rewritten, memo);
    } catch (const too_large &e) {
        throw fail_evaluate(e.why.empty() ? too_large_why : e.why);
    } catch (const std::invalid_argument &) {
        // GiNaC::parse_error, unknown symbols, "2^3^2" (GiNaC has no chained powers)
        throw fail_malformed();
    } catch (const std::exception &e) {
        // evaluation while building the expression: 1/0, log(0), tan(Pi/2)
        throw fail_evaluate(reason(e.what()));
    }

    // What the derivation computes with: numbers of thousands of digits would make it slow.
    if (static_cast<double>(max_bits(value)) * k_log10_2 > static_cast<double>(k_max_exact_digits))
        throw fail_evaluate(too_large_why);

    numeric v;
    try {
        v = evaluate(value);
    } catch (const malformed &) {
        throw fail_malformed();
    } catch (const std::exception &e) {
        throw fail_evaluate(reason(e.what()));
    }
    if (!v.is_real()) throw scene_error(where + ": must be a real number, got " + quote(text));
    // The generated kernels are double first: a value beyond the double range is inf there.
    if (GiNaC::abs(v) > numeric(DBL_MAX))
        throw scene_error(where + ": must be finite, got " + (v.csgn() < 0 ? "-inf" : "inf"));
    return value;
}

namespace {

// ---------------------------------------------------------------------------------------
// TOML

const char *type_name(const toml::node &n)
{
    switch (n.type()) {
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    case toml::node_type::array: return "array";
    case toml::node_type::table: return "table";
    default: return "nothing";
    }
}

// The shortest decimal that reads back as the same double.
std::string shortest_decimal(double d)
{
    char buf[64];
    for (int p = 1; p <= 17; ++p) {
        std::snprintf(buf, sizeof buf, "%.*g", p, d);
        if (std::strtod(buf, nullptr) == d) break;
    }
    return buf;
}

struct reader {
    const std::string &file;

    std::string where(const std::string &key) const { return file + ": " + key; }

    [[noreturn]] void fail(const std::string &key, const std::string &what) const
    {
        throw scene_error(where(key) + ": " + what);
    }

    // A section table, or nullptr when absent.
    const toml::table *section(const toml::table &root, const char *name) const
    {
        const toml::node *n = root.get(name);
        if (n == nullptr) return nullptr;
        if (!n->is_table()) fail(name, std::string("expected a table, got ") + type_name(*n));
        return n->as_table();
    }

    const toml::node *required(const toml::table *t, const std::string &section,
                               const char *key) const
    {
        const toml::node *n = t ? t->get(key) : nullptr;
        if (n == nullptr) fail(section + "." + key, "missing required key");
        return n;
    }

    ex value(const toml::node &n, const std::string &key) const
    {
        if (const auto *s = n.as_string()) return parse_exact(s->get(), where(key));
        if (const auto *i = n.as_integer()) return parse_exact(std::to_string(i->get()), where(key));
        if (const auto *f = n.as_floating_point()) {
            double d = f->get();
            if (std::isnan(d)) fail(key, "must be finite, got nan");
            if (std::isinf(d)) fail(key, d < 0 ? "must be finite, got -inf" : "must be finite, got inf");
            return parse_exact(shortest_decimal(d), where(key));
        }
        fail(key, std::string("expected a number or a string, got ") + type_name(n));
    }

    void values(const toml::node &n, const std::string &key, ex *out, std::size_t count) const
    {
        const toml::array *a = n.as_array();
        if (a == nullptr)
            fail(key, "expected an array of " + std::to_string(count) + " values, got " +
                          type_name(n));
        if (a->size() != count)
            fail(key, "expected an array of " + std::to_string(count) + " values, got " +
                          std::to_string(a->size()));
        for (std::size_t i = 0; i < count; ++i)
            out[i] = value(*a->get(i), key + "[" + std::to_string(i) + "]");
    }

    std::vector<std::string> methods(const toml::table *run, const char *name,
                                     const std::vector<std::string> &known,
                                     std::vector<std::string> fallback, bool at_least_one = false) const
    {
        const std::string key = std::string("run.") + name;
        const toml::node *n = run ? run->get(name) : nullptr;
        if (n == nullptr) return fallback;
        const toml::array *a = n->as_array();
        if (a == nullptr) fail(key, "expected an array of strings");
        for (const toml::node &m : *a)
            if (!m.is_string()) fail(key, "expected an array of strings");
        // a model without a momentum stepper cannot run (the default is lewis_simo)
        if (a->empty() && at_least_one) fail(key, "expected at least one method");
        std::vector<std::string> got;
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string &m = a->get(i)->as_string()->get();
            const std::string item = key + "[" + std::to_string(i) + "]";
            if (std::find(known.begin(), known.end(), m) == known.end()) {
                std::string list;
                for (const std::string &k : known) list += (list.empty() ? "" : ", ") + k;
                fail(item, "unknown method " + quote(m) + ", expected one of: " + list);
            }
            if (std::find(got.begin(), got.end(), m) != got.end())
                fail(item, "duplicate method " + quote(m));
            got.push_back(m);
        }
        return got;
    }
};

bool is_c_identifier(const std::string &s)
{
    if (s.empty()) return false;
    auto ascii_alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
    if (!ascii_alpha(s[0]) && s[0] != '_') return false;
    for (char c : s)
        if (!ascii_alpha(c) && !is_digit(c) && c != '_') return false;
    return true;
}

constexpr std::size_t k_max_scene_bytes = 1 << 20;

std::string read_file(const std::string &path)
{
    errno = 0;
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) throw scene_error(path + ": cannot read scene file: " + std::strerror(errno));
    std::string text;
    char buf[8192];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
        text.append(buf, got);
        // a scene is a few hundred bytes; /dev/zero or a wrong file must not exhaust memory
        if (text.size() > k_max_scene_bytes) {
            std::fclose(f);
            throw scene_error(path + ": cannot read scene file: larger than " + std::to_string(k_max_scene_bytes) +
                              " bytes");
        }
    }
    if (std::ferror(f)) {
        int e = errno;
        std::fclose(f);
        throw scene_error(path + ": cannot read scene file: " + std::strerror(e));
    }
    std::fclose(f);
    return text;
}

// toml++ 3.3 (Debian's) reaches __builtin_unreachable, undefined behaviour, when it tests some
// non-ASCII characters for whitespace (U+00A1.., U+2C5E.., U+FB86..; tomlplusplus issues #190 and
// #295): wherever it expects whitespace or a value's end outside strings and comments, and after
// a backslash in a multi-line basic string. TOML allows only ASCII outside strings and comments;
// so such a character is refused before toml++ reads the file (found by fuzz_scene, "\uFD3Fnt").
// Returns the message, or "" when the text is safe.
std::string toml_unsafe_character(const std::string &path, const std::string &t)
{
    enum { normal, comment, basic, literal, ml_basic, ml_literal } state = normal;
    const std::size_t n = t.size();
    auto at = [&](std::size_t i, const char *what) {
        std::size_t line = 1, column = 1;
        for (std::size_t k = 0; k < i; ++k) {
            if (t[k] == '\n') {
                ++line;
                column = 1;
            } else if ((static_cast<unsigned char>(t[k]) & 0xC0) != 0x80) {
                ++column;  // code points, as toml++ counts them
            }
        }
        return path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what;
    };
    // A quote opens a string where a key or a value starts; after a bare value ("1\"") toml++ is
    // still reading that value and tests what follows for whitespace.
    auto opens_string = [&](std::size_t i) {
        while (i > 0 && (t[i - 1] == ' ' || t[i - 1] == '\t')) --i;
        return i == 0 || std::strchr("\n=[,{.", t[i - 1]) != nullptr;
    };
    // Where a value starts: after `=`, or after `[` or `,` in an array (not in a table header:
    // the line's first non-blank character is not `[`).
    auto value_start = [&](std::size_t i) {
        while (i > 0 && (t[i - 1] == ' ' || t[i - 1] == '\t')) --i;
        if (i == 0) return false;
        const char p = t[i - 1];
        if (p == '=') return true;
        if (p != '[' && p != ',') return false;
        std::size_t b = i - 1;
        while (b > 0 && t[b - 1] != '\n') --b;
        while (b < i - 1 && (t[b] == ' ' || t[b] == '\t')) ++b;
        return !(t[b] == '[' && b == i - 1); /* `[` opening the line is a table header */
    };
    auto run = [&](std::size_t i, char q) {
        std::size_t k = i;
        while (k < n && t[k] == q) ++k;
        return k - i;
    };
    // A bare value (a number, boolean or date: what follows `=`, `[` or `,` and is not a string)
    // runs to the end of the line, a `,`, `]`, `}` or `#`: toml++ reads it character by character
    // and a quote inside it opens no string ("0\"00t=\"t\uFEBF": found by fuzz_scene; toml++
    // then tests the non-ASCII character for whitespace with undefined behaviour).
    bool bare = false;
    for (std::size_t i = 0; i < n;) {
        const char c = t[i];
        const bool ascii = static_cast<unsigned char>(c) < 0x80;
        switch (state) {
        case normal:
            if (!ascii) return at(i, "non-ASCII character outside a string or comment");
            if (bare) {
                if (c != '\0' && std::strchr("\n,]}#", c) != nullptr) bare = false; /* strchr finds NUL too */
                if (c == '#') state = comment;
                break;
            }
            if (c == '#') state = comment;
            else if ((c == '"' || c == '\'') && opens_string(i)) {
                const bool multi = run(i, c) >= 3;
                state = c == '"' ? (multi ? ml_basic : basic) : (multi ? ml_literal : literal);
                i += multi ? 3 : 1;
                continue;
            } else if (std::strchr(" \t\r\n=[]{},.\"'", c) == nullptr && value_start(i)) {
                bare = true;
            }
            break;
        case comment:
            if (c == '\n') state = normal;
            break;
        case basic:
        case ml_basic:
            if (c == '\\') {
                std::size_t k = i + 1;
                if (state == ml_basic) {
                    while (k < n && std::strchr(" \t\r\n", t[k]) != nullptr && t[k] != '\0') ++k;
                    if (k < n && static_cast<unsigned char>(t[k]) >= 0x80)
                        return at(k, "non-ASCII character after a backslash in a multi-line string (toml++ "
                                     "3.3 misreads it)");
                }
                i = k == i + 1 ? k + 1 : k;  // the escaped character, or the trimmed line break
                continue;
            }
            if (c == '"' && state == basic) state = normal;
            if (c == '\n' && state == basic) state = normal;  // unterminated: toml++ says so
            if (c == '"' && state == ml_basic && run(i, '"') >= 3) {
                i += std::min<std::size_t>(run(i, '"'), 5);  // up to two quotes before the delimiter
                state = normal;
                continue;
            }
            break;
        case literal:
            if (c == '\'' || c == '\n') state = normal;
            break;
        case ml_literal:
            if (c == '\'' && run(i, '\'') >= 3) {
                i += std::min<std::size_t>(run(i, '\''), 5);
                state = normal;
                continue;
            }
            break;
        }
        ++i;
    }
    return "";
}

// toml++ names the key in most redefinition errors ("cannot redefine existing integer
// 'a'") but not for a dotted key-value pair; then the key is read from the source line.
std::string syntax_error(const std::string &path, const std::string &text,
                         const toml::parse_error &err)
{
    const toml::source_position at = err.source().begin;
    std::string msg = path + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                      ": " + std::string(err.description());
    if (msg.find("as dotted key-value pair") == std::string::npos ||
        msg.find('\'') != std::string::npos)
        return msg;
    std::istringstream lines(text);
    std::string line;
    for (toml::source_index l = 0; l < at.line && std::getline(lines, line);) ++l;
    if (at.column < 1 || at.column > line.size()) return msg;
    std::string key;
    char in_quote = 0;
    for (std::size_t i = at.column - 1; i < line.size(); ++i) {
        char c = line[i];
        if (in_quote == 0 && c == '=') break;
        if (in_quote == 0 && (c == '"' || c == '\''))
            in_quote = c;
        else if (c == in_quote)
            in_quote = 0;
        key += c;
    }
    std::size_t b = key.find_first_not_of(" \t"), e = key.find_last_not_of(" \t");
    if (b == std::string::npos) return msg;
    return msg + " (key " + quote(key.substr(b, e - b + 1)) + ")";
}

// A key as TOML would write it: bare if it can be, else quoted (a decoded key may hold a
// newline or a control byte, and the message must stay one line).
std::string key_text(const std::string &k)
{
    const bool bare = !k.empty() && k.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                        "0123456789_-") == std::string::npos;
    return bare ? k : quote(k);
}

// The keys each format allows: a top-level key, and for a section the keys in it.
using key_table = std::map<std::string, std::vector<std::string>>;

// The scene file's keys.
const key_table scene_keys = {
    {"name", {}},
    {"model", {}},
    {"description", {}},
    {"body", {"inertia"}},
    {"control", {"gains"}},
    {"initial", {"pi", "attitude"}},
    {"run", {"dt", "t_end", "dynamics", "attitude", "precision"}},
};

// The first key, in document order, that the format does not allow.
void reject_unknown_keys(const std::string &path, const toml::table &root, const key_table &allowed = scene_keys)
{
    struct unknown {
        toml::source_position at;
        std::string key;
    };
    std::vector<unknown> found;
    for (auto &&[k, v] : root) {
        auto it = allowed.find(std::string(k.str()));
        if (it == allowed.end()) {
            found.push_back({k.source().begin, key_text(std::string(k.str()))});
            continue;
        }
        if (it->second.empty() || !v.is_table()) continue;
        for (auto &&[k2, v2] : *v.as_table()) {
            (void)v2;
            const auto &sub = it->second;
            if (std::find(sub.begin(), sub.end(), std::string(k2.str())) == sub.end())
                found.push_back({k2.source().begin, it->first + "." + key_text(std::string(k2.str()))});
        }
    }
    if (found.empty()) return;
    auto first = std::min_element(found.begin(), found.end(), [](const unknown &a, const unknown &b) {
        return a.at.line != b.at.line ? a.at.line < b.at.line : a.at.column < b.at.column;
    });
    throw scene_error(path + ": " + first->key + ": unknown key");
}

}  // namespace

scene load_scene(const std::string &path) { return parse_scene(path, read_file(path)); }

namespace {

// The TOML table of a scene or ensemble file's text, refusing first what toml++ cannot read safely.
toml::table parse_toml(const std::string &path, const std::string &text)
{
    const std::string unsafe = toml_unsafe_character(path, text);
    if (!unsafe.empty()) throw scene_error(unsafe);
    try {
        return toml::parse(std::string_view(text), std::string_view(path));
    } catch (const toml::parse_error &err) {
        throw scene_error(syntax_error(path, text, err));
    }
}

// A name (a scene's name and model, an ensemble's name): a string, a C identifier of at most
// SOK3_MAX_IDENTIFIER characters (the resolved texts' reader holds that many: apps/sok3/resolved.h;
// found by fuzz_scene's round trip), and, for a scene's, not the parametric model's.
std::string identifier(const reader &r, const toml::node &n, const char *key, bool scene)
{
    if (!n.is_string()) r.fail(key, "expected a string");
    const std::string v = n.as_string()->get();
    if (!is_c_identifier(v)) r.fail(key, quote(v) + " is not a C identifier");
    if (v.size() > k_max_identifier) r.fail(key, "longer than " + std::to_string(k_max_identifier) + " characters");
    if (scene && v == SOK3_RESERVED_MODEL) r.fail(key, quote(v) + " is reserved for the parametric model");
    return v;
}

// A description: a string without NUL (a C string literal ends there, so the descriptor could not
// carry the text) of at most SOK3_MAX_DESCRIPTION bytes (the resolved scene holds that many).
std::string description(const reader &r, const toml::node &n)
{
    if (!n.is_string()) r.fail("description", "expected a string");
    const std::string v = n.as_string()->get();
    if (v.find('\0') != std::string::npos)
        r.fail("description", "contains a NUL character (\\u0000), which a C string cannot hold");
    if (v.size() > k_max_description) r.fail("description", "longer than " + std::to_string(k_max_description) + " bytes");
    return v;
}

}  // namespace

scene parse_scene(const std::string &path, std::string text)
{
    scene s;
    s.path = path;
    s.text = std::move(text);
    const toml::table root = parse_toml(path, s.text);

    reject_unknown_keys(path, root);
    const reader r{path};

    // name, description
    {
        const toml::node *n = root.get("name");
        if (n == nullptr) r.fail("name", "missing required key");
        s.name = identifier(r, *n, "name", true);
        s.model = s.name;
        if (const toml::node *m = root.get("model")) s.model = identifier(r, *m, "model", true);
        if (const toml::node *d = root.get("description")) s.description = description(r, *d);
    }

    // body
    {
        const toml::table *body = r.section(root, "body");
        r.values(*r.required(body, "body", "inertia"), "body.inertia", s.inertia, 3);
        const ex *I = s.inertia;
        for (int i = 0; i < 3; ++i)
            if (compare(I[i], 0) <= 0) {
                std::string k = "I" + std::to_string(i + 1);
                r.fail("body.inertia", "require " + k + " > 0, got " + k + " = " + print(I[i]));
            }
        for (int i = 0; i < 2; ++i)
            if (compare(I[i], I[i + 1]) <= 0)
                r.fail("body.inertia", "require I1 > I2 > I3, got I" + std::to_string(i + 1) +
                                           " = " + print(I[i]) + ", I" + std::to_string(i + 2) +
                                           " = " + print(I[i + 1]));
        static const int forms[3][3] = {{1, 2, 0}, {2, 0, 1}, {0, 1, 2}};
        for (const auto &f : forms)
            if (compare(I[f[0]] + I[f[1]], I[f[2]]) < 0) {
                auto k = [](int i) { return "I" + std::to_string(i + 1); };
                r.fail("body.inertia", "triangle inequality " + k(f[0]) + " + " + k(f[1]) +
                                           " >= " + k(f[2]) + " violated: " + print(I[f[0]]) +
                                           " + " + print(I[f[1]]) + " < " + print(I[f[2]]));
            }
    }

    // control
    {
        const toml::table *control = r.section(root, "control");
        r.values(*r.required(control, "control", "gains"), "control.gains", s.gains, 3);
        for (int i = 0; i < 3; ++i)
            if (compare(s.gains[i], 1) == 0) {
                std::string k = std::to_string(i + 1);
                r.fail("control.gains", "eps" + k + " = " + print(s.gains[i]) + " makes I" + k +
                                            " (1 - eps" + k + ") = 0, so H (eq. 8) is undefined");
            }
    }

    // initial
    {
        const toml::table *initial = r.section(root, "initial");
        r.values(*r.required(initial, "initial", "pi"), "initial.pi", s.pi0, 3);
        const toml::node *q = initial ? initial->get("attitude") : nullptr;
        if (q == nullptr) {
            s.attitude0[0] = s.attitude0[1] = s.attitude0[2] = 0;
            s.attitude0[3] = 1;
        } else {
            r.values(*q, "initial.attitude", s.attitude0, 4);
            ex sum = 0;
            for (const ex &c : s.attitude0) sum += c * c;
            sum = sum.expand();
            double norm;
            {
                digits_guard guard(k_digits);
                numeric v = evaluate(sum).real();
                norm = GiNaC::sqrt(GiNaC::abs(v)).to_double();
            }
            // A quaternion typed with ~16 digits is accepted and made exactly unit below.
            if (!(std::fabs(norm - 1) <= SOK3_UNIT_TOLERANCE)) {
                char buf[64];
                std::snprintf(buf, sizeof buf, "%.17g", norm);
                r.fail("initial.attitude", std::string("require a unit quaternion, got norm ") + buf);
            }
            if (!sum.is_equal(1)) {
                ex scale = GiNaC::sqrt(sum);
                for (ex &c : s.attitude0) c = c / scale;
            }
        }
    }

    // run
    {
        const toml::table *run = r.section(root, "run");
        s.dt = r.value(*r.required(run, "run", "dt"), "run.dt");
        if (compare(s.dt, 0) <= 0) r.fail("run.dt", "require dt > 0, got " + print(s.dt));
        s.t_end = r.value(*r.required(run, "run", "t_end"), "run.t_end");
        if (compare(s.t_end, 0) <= 0)
            r.fail("run.t_end", "require t_end > 0, got " + print(s.t_end));
        s.dynamics = r.methods(run, "dynamics", dynamics_names, {"lewis_simo"}, true);
        s.attitude = r.methods(run, "attitude", attitude_names, {});
        std::vector<std::string> p = r.methods(run, "precision", precision_names, {"double"});
        s.precision = {"double"};
        for (const std::string &m : p)
            if (m != "double") s.precision.push_back(m);
    }
    return s;
}


// ---- the ensemble file ----

#define SOK3_NAME_(name, NAME) #name,
const std::vector<std::string> ensemble_quantities = {SOK3_QUANTITIES(SOK3_NAME_)};
#undef SOK3_NAME_

namespace {

// The ensemble file's keys.
const key_table ensemble_keys = {
    {"name", {}}, {"description", {}}, {"base", {}}, {"samples", {}}, {"seed", {}},
    {"vary", {"inertia", "gains", "pi", "attitude"}},
    {"run", {"dynamics", "attitude", "every"}},
    {"statistics", {"quantities", "target", "percentiles"}},
    {"output", {"samples", "format", "final"}},
};

long long integer(const reader &r, const toml::node &n, const std::string &key, long long lo, long long hi)
{
    const auto *i = n.as_integer();
    if (i == nullptr) r.fail(key, std::string("expected an integer, got ") + type_name(n));
    const long long v = i->get();
    if (v < lo || v > hi) r.fail(key, "expected an integer in " + std::to_string(lo) + " .. " + std::to_string(hi) +
                                          ", got " + std::to_string(v));
    return v;
}

std::string word(const reader &r, const toml::table *t, const std::string &section, const char *key,
                 const std::vector<std::string> &known, const std::string &fallback, bool none_allowed)
{
    const toml::node *n = t ? t->get(key) : nullptr;
    if (n == nullptr) return fallback;
    const std::string k = section + "." + key;
    if (!n->is_string()) r.fail(k, std::string("expected a string, got ") + type_name(*n));
    const std::string w = n->as_string()->get();
    if (none_allowed && w == "none") return "";
    if (std::find(known.begin(), known.end(), w) == known.end()) {
        std::string list;
        for (const std::string &m : known) list += (list.empty() ? "" : ", ") + m;
        r.fail(k, "unknown method " + quote(w) + ", expected one of: " + list + (none_allowed ? ", none" : ""));
    }
    return w;
}

// One component's distribution: an inline table {dist, relative, lo, hi, sd, values}.
distribution component(const reader &r, const toml::node &n, const std::string &key)
{
    const toml::table *t = n.as_table();
    if (t == nullptr) r.fail(key, std::string("expected a table such as { dist = \"uniform\", lo = \"-0.01\", hi = "
                                              "\"0.01\" }, got ") + type_name(n));
    static const std::vector<std::string> keys = {"dist", "relative", "lo", "hi", "sd", "values"};
    for (auto &&[k, v] : *t) {
        (void)v;
        if (std::find(keys.begin(), keys.end(), std::string(k.str())) == keys.end())
            r.fail(key + "." + key_text(std::string(k.str())), "unknown key");
    }
    distribution d;
    if (const toml::node *k = t->get("dist")) {
        if (!k->is_string()) r.fail(key + ".dist", "expected a string");
        d.kind = k->as_string()->get();
    } else if (!t->empty()) {
        r.fail(key + ".dist", "missing required key (fixed, uniform, normal or list)");
    }
    if (d.kind != "fixed" && d.kind != "uniform" && d.kind != "normal" && d.kind != "list")
        r.fail(key + ".dist", "unknown distribution " + quote(d.kind) + ", expected one of: fixed, uniform, normal, list");
    if (const toml::node *k = t->get("relative")) {
        if (!k->is_boolean()) r.fail(key + ".relative", "expected true or false");
        d.relative = k->as_boolean()->get();
    }
    auto need = [&](const char *name) -> const toml::node & {
        const toml::node *v = t->get(name);
        if (v == nullptr) r.fail(key + "." + name, "missing required key for dist = " + quote(d.kind));
        return *v;
    };
    auto refuse = [&](const char *name) {
        if (t->get(name)) r.fail(key + "." + name, "not a parameter of dist = " + quote(d.kind));
    };
    if (d.kind == "uniform" || d.kind == "normal") {
        d.lo = r.value(need("lo"), key + ".lo");
        d.hi = r.value(need("hi"), key + ".hi");
        if (compare(d.lo, d.hi) >= 0) r.fail(key, "require lo < hi, got lo = " + print(d.lo) + ", hi = " + print(d.hi));
        if (d.kind == "normal") {
            d.sd = r.value(need("sd"), key + ".sd");
            if (compare(d.sd, 0) <= 0) r.fail(key + ".sd", "require sd > 0, got " + print(d.sd));
            // the truncation keeps at least the central part: a sample is drawn by rejection
            if (compare(d.lo, 0) > 0 || compare(d.hi, 0) < 0)
                r.fail(key, "require lo <= 0 <= hi (the normal has mean 0: an offset from the base value)");
        } else {
            refuse("sd");
        }
        refuse("values");
    } else if (d.kind == "list") {
        const toml::array *a = need("values").as_array();
        if (a == nullptr || a->empty() || a->size() > SOK3_MAX_LIST)
            r.fail(key + ".values", "expected an array of 1 to " + std::to_string(SOK3_MAX_LIST) + " values");
        for (std::size_t i = 0; i < a->size(); ++i) d.values.push_back(r.value(*a->get(i), key + ".values[" + std::to_string(i) + "]"));
        refuse("lo"), refuse("hi"), refuse("sd");
    } else {
        refuse("lo"), refuse("hi"), refuse("sd"), refuse("values");
    }
    return d;
}

void components(const reader &r, const toml::table *vary, const char *name, distribution *out, std::size_t n)
{
    const toml::node *v = vary ? vary->get(name) : nullptr;
    if (v == nullptr) return;  // all fixed
    const std::string key = std::string("vary.") + name;
    const toml::array *a = v->as_array();
    if (a == nullptr || a->size() != n)
        r.fail(key, "expected an array of " + std::to_string(n) + " tables (one per component; {} keeps it fixed)");
    for (std::size_t i = 0; i < n; ++i) out[i] = component(r, *a->get(i), key + "[" + std::to_string(i) + "]");
}

}  // namespace

bool is_ensemble_file(const std::string &path)
{
    try {
        const std::string text = read_file(path);
        const toml::table root = parse_toml(path, text);
        if (root.get("base") != nullptr) return true;
        // without base, the keys only an ensemble has and none only a scene has: an ensemble file
        // that lacks its base (load_ensemble says so, not "samples: unknown key")
        bool ensemble_key = false;
        for (const char *k : {"samples", "seed", "vary", "statistics", "output"}) ensemble_key = ensemble_key || root.get(k) != nullptr;
        for (const char *k : {"model", "body", "control", "initial"})
            if (root.get(k)) return false;
        return ensemble_key;
    } catch (...) {
        return false;  // not readable or not TOML: load_scene says what is wrong
    }
}

ensemble load_ensemble(const std::string &path)
{
    ensemble e;
    e.path = path;
    e.text = read_file(path);
    const toml::table root = parse_toml(path, e.text);
    reject_unknown_keys(path, root, ensemble_keys);
    const reader r{path};
    {
        const toml::node *n = root.get("name");
        if (n == nullptr) r.fail("name", "missing required key");
        e.name = identifier(r, *n, "name", false);  // (the output folder's: not reserved)
        if (const toml::node *d = root.get("description")) e.description = description(r, *d);
    }
    {
        const toml::node *b = root.get("base");
        if (b == nullptr) r.fail("base", "missing required key (the scene file the samples vary)");
        if (!b->is_string() || b->as_string()->get().empty()) r.fail("base", "expected the path of a scene file");
        std::string bp = b->as_string()->get();
        const std::size_t slash = path.rfind('/');
        if (bp[0] != '/' && slash != std::string::npos) bp = path.substr(0, slash + 1) + bp;  // relative to this file
        if (is_ensemble_file(bp)) r.fail("base", quote(bp) + " is an ensemble file, not a scene");
        e.base = load_scene(bp);  // its own errors name its own file
    }
    {
        const toml::node *n = root.get("samples");
        if (n == nullptr) r.fail("samples", "missing required key");
        e.samples = integer(r, *n, "samples", 1, SOK3_MAX_SAMPLES);
    }
    if (const toml::node *s = root.get("seed")) e.seed = integer(r, *s, "seed", 0, LLONG_MAX);
    const toml::table *vary = r.section(root, "vary");
    components(r, vary, "inertia", e.inertia, 3);
    components(r, vary, "gains", e.gains, 3);
    components(r, vary, "pi", e.pi0, 3);
    components(r, vary, "attitude", e.attitude0, 4);
    const toml::table *run = r.section(root, "run");
    e.dynamics = word(r, run, "run", "dynamics", dynamics_names, e.base.dynamics.front(), false);
    e.attitude = word(r, run, "run", "attitude", attitude_names, e.base.attitude.empty() ? "" : e.base.attitude.front(), true);
    if (const toml::node *n = run ? run->get("every") : nullptr) e.every = integer(r, *n, "run.every", 1, LLONG_MAX);
    {
        const ex steps = (e.base.t_end / e.base.dt).normal();
        if (!GiNaC::is_a<numeric>(steps) || !GiNaC::ex_to<numeric>(steps).is_pos_integer())
            r.fail("base", "the base scene's t_end / dt = " + print(steps) + " is not a whole number of steps");
        const numeric ns = GiNaC::ex_to<numeric>(steps);
        if (!GiNaC::irem(ns, numeric(e.every)).is_zero())
            r.fail("run.every", "t_end / dt = " + print(steps) + " steps is not a multiple of every = " + std::to_string(e.every));
    }
    const toml::table *st = r.section(root, "statistics");
    e.quantities = ensemble_quantities;
    if (const toml::node *q = st ? st->get("quantities") : nullptr) {
        const toml::array *a = q->as_array();
        if (a == nullptr || a->empty()) r.fail("statistics.quantities", "expected a non-empty array of strings");
        e.quantities.clear();
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string k = "statistics.quantities[" + std::to_string(i) + "]";
            if (!a->get(i)->is_string()) r.fail(k, "expected a string");
            const std::string w = a->get(i)->as_string()->get();
            if (std::find(ensemble_quantities.begin(), ensemble_quantities.end(), w) == ensemble_quantities.end()) {
                std::string list;
                for (const std::string &m : ensemble_quantities) list += (list.empty() ? "" : ", ") + m;
                r.fail(k, "unknown quantity " + quote(w) + ", expected one of: " + list);
            }
            if (std::find(e.quantities.begin(), e.quantities.end(), w) != e.quantities.end())
                r.fail(k, "duplicate quantity " + quote(w));
            e.quantities.push_back(w);
        }
    }
    if (e.attitude.empty()) {
        auto a = std::find(e.quantities.begin(), e.quantities.end(), "angle");
        if (a != e.quantities.end()) {
            if (st && st->get("quantities")) r.fail("statistics.quantities", "\"angle\" needs an attitude method (run.attitude)");
            e.quantities.erase(a);  // the default list without an attitude
        }
    }
    for (int i = 0; i < 4; ++i) e.target[i] = e.base.attitude0[i];
    if (const toml::node *t = st ? st->get("target") : nullptr) {
        r.values(*t, "statistics.target", e.target, 4);
        ex sum = 0;
        for (const ex &c : e.target) sum += c * c;
        if (compare(sum, 0) <= 0) r.fail("statistics.target", "require a nonzero quaternion");
    }
    if (const toml::node *p = st ? st->get("percentiles") : nullptr) {
        const toml::array *a = p->as_array();
        if (a == nullptr || a->size() > SOK3_MAX_PERCENTILES)
            r.fail("statistics.percentiles", "expected an array of at most " + std::to_string(SOK3_MAX_PERCENTILES) + " values");
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string k = "statistics.percentiles[" + std::to_string(i) + "]";
            const ex v = r.value(*a->get(i), k);
            if (compare(v, 0) < 0 || compare(v, 100) > 0) r.fail(k, "require 0 <= p <= 100, got " + print(v));
            if (!e.percentiles.empty() && compare(v, e.percentiles.back()) <= 0) r.fail(k, "require increasing percentiles");
            e.percentiles.push_back(v);
        }
    } else {
        e.percentiles = {5, 50, 95};
    }
    if (const toml::table *o = r.section(root, "output")) {
        if (const toml::node *n = o->get("samples")) {
            if (!n->is_boolean()) r.fail("output.samples", "expected true or false");
            e.write_samples = n->as_boolean()->get();
        }
        if (const toml::node *n = o->get("format")) {
            if (!n->is_string() || (n->as_string()->get() != "csv" && n->as_string()->get() != "hdf5"))
                r.fail("output.format", "expected \"csv\" or \"hdf5\"");
            e.samples_format = n->as_string()->get();
        }
        if (const toml::node *n = o->get("final")) {
            if (!n->is_boolean()) r.fail("output.final", "expected true or false");
            e.write_final = n->as_boolean()->get();
        }
    }
    return e;
}

}  // namespace sok3
