// Tests: a CLN float as the nearest value of a kit real type (double, long double, binary128),
// correctly rounded from its decimal form (CLN prints 1.25L-3 for a long float).
#pragma once

#include <cln/float.h>
#include <cln/float_io.h>
#include <quadmath.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <type_traits>

#include "sok3/model.h"  // sok3_float128

template <class R> R from_cln(const cln::cl_F &x)
{
    std::ostringstream os;
    os << x;
    std::string s = os.str();
    for (char &c : s)
        if (c == 'L' || c == 'd' || c == 'f' || c == 's') c = 'e';
    if constexpr (std::is_same<R, sok3_float128>::value) return strtoflt128(s.c_str(), nullptr);
    else if constexpr (std::is_same<R, long double>::value) return std::strtold(s.c_str(), nullptr);
    else return std::strtod(s.c_str(), nullptr);
}
