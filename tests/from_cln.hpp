// Tests: a CLN float as the nearest value of a kit real type (double, long double, binary128),
// correctly rounded from its decimal form (CLN prints 1.25L-3 for a long float), and a value of
// such a type as an exact CLN rational.
#pragma once

#include <cln/float.h>
#include <cln/float_io.h>
#include <cln/rational.h>
#include <cln/real.h>
#include <quadmath.h>

#include <cmath>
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

// x as an exact rational, for any of the kit's real types (its significand taken 32 bits at a
// time): the inverse of from_cln, without rounding.
template <class R> cln::cl_RA exact_rational(R x)
{
    int e = 0;
    R m;
#ifdef SOK3_HAVE_FLOAT128
    if constexpr (std::is_same<R, sok3_float128>::value) m = frexpq(x, &e);
    else
#endif
        m = std::frexp(x, &e);
    cln::cl_RA r = 0, scale = 1;
    for (int i = 0; i < 5 && m != 0; ++i) { // |m| < 1: 32 bits an integer part, 4 rounds hold 113 bits
        m *= (R)4294967296.0;
        scale = scale / 4294967296;
        const long long ip = (long long)m; // truncates toward zero, exactly (|ip| < 2^32)
        r = r + cln::cl_RA(ip) * scale;
        m -= (R)ip;
    }
    return r * cln::expt(cln::cl_RA(2), e);
}
