// sok3gen: the audit file <name>.audit.md. It shows the derivation in readable symbolic form
// (in eb_i = 1 - eps_i, factored) and for the scene, the named stages of ls_newton as the kernel
// computes them, the certificates and the operation counts. Expressions are printed from their canonical form
// (canon.hpp), as the C is: same order of operands, same signs.
#pragma once

#include "emit.hpp"

#include <map>
#include <string>
#include <vector>

namespace sok3 {

struct audit_input {
    const derivation *d = nullptr;         // the model's (specialised) derivation
    const derivation *symbolic = nullptr;  // the derivation in I, eps
    const std::vector<certificate> *certs = nullptr;
    const model_info *info = nullptr;
    std::string banner;                           // the files' banner
    std::string prefix;                           // sok3_<name>_
    std::vector<std::string> kernels;             // the kernels emitted, in order
    std::map<std::string, op_count> ops;          // their operation counts
    size_t npar = 0;                              // parametric: slots of the bound parameter block
};

std::string write_audit(const audit_input &in);

}  // namespace sok3
