// sok3: GiNaC's working precision (GiNaC::Digits) set for a scope and restored on exit, also
// when an exception leaves the scope.
#pragma once

#include <ginac/ginac.h>

namespace sok3 {

struct digits_guard {
    long saved;
    explicit digits_guard(long d) : saved(GiNaC::Digits) { GiNaC::Digits = d; }
    ~digits_guard() { GiNaC::Digits = saved; }
    digits_guard(const digits_guard &) = delete;
    digits_guard &operator=(const digits_guard &) = delete;
};

}  // namespace sok3
