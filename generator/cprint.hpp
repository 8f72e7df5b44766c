// sok3gen: C expressions from canonical forms (canon.hpp): literals, named constants,
// common-subexpression elimination into straight-line code, operation counts, and the
// parametric model's bound parameter block.
#pragma once

#include "canon.hpp"

#include <map>
#include <set>
#include <string>
#include <vector>

namespace sok3 {

// Kernels are printed once, against the real type SOK3_R of sok3/real.h, and compiled once per
// type (the generated sok3_<model>.c instantiates sok3_<model>_impl.h).

// A number printed as a C literal in SOK3_R: SOK3_K(d.ddde+x) with 40 significant digits (enough
// for binary128, and free of double rounding for double and long double); the sign outside.
std::string c_literal(const GiNaC::numeric &v);
// A number-valued expression (rational, or Pi, sqrt(2), ...; evaluated at 50 digits) as a literal.
std::string c_number(const GiNaC::ex &v);

// A quantity the derivation names (MATH 0): a kernel constant or a parameter slot equal to it
// is declared under its name.
struct named_value {
    std::string name;     // C identifier: b1, k2, s3, inv_I1, gd1, ...
    std::string math;     // as MATH writes it: b1, k2, s3, 1/I1, g1, ...
    std::string formula;  // what it is, for the comment: "b1 = eb1 a1"
    GiNaC::ex value;      // its value: exact numbers (a scene) or in I, eps (parametric)
};

// Straight-line C for the values of one kernel: every distinct non-leaf subexpression becomes one
// const temporary, computed once, in dependency order (the canonical order of the operands).
// Temporaries are named t<n> unless prefer() named their value (a stage of the derivation);
// constants other than trivial ones (integers, 1/2, 1/4) are declared once, by meaning (a
// named_value equal to them) or by value (KP1_400000000, as FFTW), with the exact value in a
// comment.
class cse_writer {
  public:
    cse_writer(canon &c, const std::vector<named_value> &meanings);

    // A symbol the code reads (an input, a bound value): its C name.
    void leaf(const GiNaC::ex &symbol, const std::string &c_name);
    // The temporary that computes `value` is called `name` (first come, first served).
    void prefer(const cterm &value, const std::string &name);
    // The C expression of a value written out whole (a temporary's name, a leaf, a literal).
    std::string value(const cterm &t);
    void line(const std::string &s) { body_ += s; }

    std::string body() const { return body_; }
    std::string constants() const;  // the declarations of the named constants
    long ops() const { return ops_; }
    bool read(const GiNaC::ex &symbol) const;  // whether the code read that leaf

  private:
    const cnode *written(const cnode *n) const;
    std::string ref(const cnode *n);
    std::string build(const cnode *n);
    std::string coefficient(const GiNaC::ex &v, bool &negate);
    std::string constant(const GiNaC::ex &v);
    std::string by_value_name(const GiNaC::numeric &approx);
    bool taken(const std::string &name) const;

    struct declared {
        std::string name, comment, literal;
        GiNaC::ex value;
    };
    canon &canon_;
    const std::vector<named_value> &meanings_;
    std::map<GiNaC::ex, std::string, GiNaC::ex_is_less> leaves_;
    std::set<std::string> leaf_read_;
    std::map<const cnode *, std::string> names_, preferred_;
    std::set<std::string> reserved_;
    std::vector<declared> constants_;
    std::string body_;
    long count_ = 0;
    long ops_ = 0;
};

// Operations (+ - * /) of a value as a tree (no sharing), counted with the writer's rules.
long tree_ops(canon &c, const cterm &t);

// The parametric model: every maximal parameter-only subexpression of a kernel (the terms of a
// sum collected by their other factors, the rational content left in the code) becomes one slot
// of the bound parameter block par[], computed once by the bind kernel; equal or opposite values
// share one. A slot equal to a named_value (or its negative: the sign goes to the kernel) takes
// its name; the others are p<slot>, described as a product of two named values where one fits
// (p18 = k2 s2).
class par_block {
  public:
    par_block(canon &c, const GiNaC::lst &params, const std::vector<named_value> &meanings);
    GiNaC::ex operator()(const GiNaC::ex &e);  // e with its parameter-only parts as slot symbols

    struct slot {
        GiNaC::symbol symbol;  // what the kernels are written in
        std::string name;      // C name: b1, p12
        std::string formula;   // the named_value's formula, a product of two, or ""
        GiNaC::ex value;       // in the parameters, normalised
        GiNaC::numeric probe;  // value at a generic rational point (to find equal slots)
    };
    const std::vector<slot> &slots() const { return slots_; }

  private:
    GiNaC::ex hoist(const cnode *n);
    bool params_only(const cnode *n);
    GiNaC::ex make_slot(const GiNaC::ex &v);
    GiNaC::numeric probe(const GiNaC::ex &v, int point = 0) const;
    std::string describe(const GiNaC::ex &v, const GiNaC::numeric &p) const;

    canon &canon_;
    GiNaC::lst params_;
    GiNaC::exmap point_[2];
    std::vector<named_value> meanings_;
    std::vector<GiNaC::numeric> meaning_probes_[2];
    std::map<const cnode *, bool> only_;
    std::vector<slot> slots_;
};

}  // namespace sok3
