// sok3gen: the audit file <name>.audit.md. It shows the derivation in readable symbolic form
// (in eb_i = 1 - eps_i, factored) and for the scene, the named stages of ls_newton as the kernel
// computes them, the certificates, the operation counts and, for the parametric model, the
// slots of the bound parameter block. Expressions are printed from their canonical form
// (canon.hpp), as the C is: same order of operands, same signs.
#pragma once

#include "emit.hpp"

#include <map>
#include <string>
#include <vector>

namespace sok3 {

// A slot of the parametric model's bound parameter block.
struct audit_slot {
    std::string name;     // C name (b1, p12)
    std::string index;    // its index macro (SOK3_PARAMETRIC_PAR_B1)
    std::string formula;  // the named quantity it is, or ""
    GiNaC::ex value;      // in I and eps
};

struct audit_input {
    const derivation *d = nullptr;         // the model's (specialised) derivation
    const derivation *symbolic = nullptr;  // the derivation in I, eps
    const std::vector<certificate> *certs = nullptr;
    const model_info *info = nullptr;
    std::string banner;                           // the files' banner
    std::string prefix;                           // sok3_<name>_
    std::vector<std::string> kernels;             // the kernels emitted, in order
    std::map<std::string, op_count> ops;          // their operation counts
    std::vector<audit_slot> slots;                // parametric: the bound parameter block
};

std::string write_audit(const audit_input &in);

}  // namespace sok3
