// sok3gen: the canonical form of an expression, from which both the C kernels (cprint.hpp) and
// the audit are printed.
//
// GiNaC orders the operands of sums and products by hash values seeded with addresses, and it
// normalises the sign of a sum inside a product by whichever term its order puts first: its
// printed text, and the structure itself, depend on the process layout. The canonical form
// rebuilds an expression as its own DAG over GiNaC's leaves, with
//   - the operands of every sum and product in an order computed from the operands' own
//     canonical text (sums: positive terms first, then by text; products: plain factors, then
//     sums, then reciprocals, each group by text), and
//   - the sign of every sum inside a product or a power fixed by the sum itself (more positive
//     than negative terms; on a tie, the first term by text positive),
// so that everything printed from it is a function of the expression's value as written, not of
// GiNaC's internals. Nodes are interned by their canonical text: equal text, one node.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace sok3 {

struct cnode;

// coeff * node; node == nullptr: the number coeff itself.
struct cterm {
    GiNaC::numeric coeff;
    const cnode *node = nullptr;
};

struct cnode {
    enum kind_t { leaf, opaque, add, mul, power };
    kind_t kind = leaf;
    GiNaC::ex value;        // what the node stands for (leaf: the symbol; opaque: the GiNaC object)
    std::string text;       // canonical text, GiNaC's syntax; the node's identity
    bool constant = false;  // no symbol below: a number (non-rational: Pi, sqrt(2), cos(3/10), ...)
    // add: the terms in canonical order; the constant term, if any, has node == nullptr.
    std::vector<cterm> terms;
    // mul: coefficient (1 except for products the C printer scales) and factors in canonical
    // order (leaves, opaque constants, sums and powers, no two with the same base).
    GiNaC::numeric coeff = 1;
    std::vector<const cnode *> factors;
    // power: base (not a product, not a power) and an integer exponent other than 0 and 1.
    const cnode *base = nullptr;
    long exponent = 0;

    bool has_reciprocal() const;  // a product with a factor b^-n
};

class canon {
  public:
    // e as coefficient * canonical node. Throws std::logic_error for what a kernel cannot be
    // (a symbol under a non-integer power or a function).
    cterm term(const GiNaC::ex &e);
    // The canonical text of e, of a term, of a node (a top-level sum keeps its own sign).
    std::string text(const GiNaC::ex &e) { return text(term(e)); }
    static std::string text(const cterm &t);

    // Nodes the printers build: c * n as one product node (n itself when c = 1), the sum -n,
    // the product of factors (canonically ordered; one factor: itself), b^n.
    const cnode *scaled(const GiNaC::numeric &c, const cnode *n);
    const cnode *negated(const cnode *sum);
    const cnode *distributed(const GiNaC::numeric &c, const cnode *sum);  // c * sum, term by term
    const cnode *product(std::vector<const cnode *> factors);
    const cnode *power(const cnode *base, long n);
    // The node that a value c * n is computed as when it is written out whole (a temporary, a
    // stage, an output): n, the sum -n, or the product c * n; nullptr for a number.
    const cnode *root(const cterm &t);

  private:
    const cnode *intern(std::unique_ptr<cnode> n);
    cterm sum(const std::vector<cterm> &terms, bool keep_sign);
    cterm convert(const GiNaC::ex &e);
    std::map<std::string, std::unique_ptr<cnode>> pool_;
    std::map<GiNaC::ex, cterm, GiNaC::ex_is_less> memo_;
};

// The text of a number in GiNaC's syntax (15/14, -3/2).
std::string number_text(const GiNaC::numeric &v);

}  // namespace sok3
