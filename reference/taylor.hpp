// sok3ref: an independent high-precision reference for the forced rigid body (MATH.md 0, 1c).
//
//   Pi_dot_i = b_i Pi_j Pi_k  (i, j, k cyclic),  b_i = (1 - eps_i) a_i,
//   a = (1/I3 - 1/I2, 1/I1 - 1/I3, 1/I2 - 1/I1),
//   q_dot = 1/2 q (x) (Omega, 0),  Omega = I^-1 Pi,  quaternion scalar last,
//   (u, u4) (x) (v, v4) = (u4 v + v4 u + u x v, u4 v4 - u.v).
//
// Both are polynomial ODEs, integrated by a Taylor series method in CLN floating point: the
// Taylor coefficients come from the Cauchy-product recurrences, the order is adaptive, and each
// step is chosen from the decay of the coefficients so that its truncation error is below
// 10^-(digits+5) relative. Time is an exact rational: every requested output time is hit
// exactly (the last step before it is shortened). This code shares nothing with the generated
// C kernels it is used to test (it uses neither the generator's derivation nor the runtime).
#pragma once

#include <ginac/ginac.h>

#include <cln/float.h>
#include <cln/rational.h>

#include <vector>

namespace sok3ref {

// Accepted range of the `digits` argument of every function of the reference.
constexpr long min_digits = 10;
constexpr long max_digits = 150;
// Guard digits carried internally on top of `digits` (results are rounded to `digits`).
constexpr long guard_digits = 10;

struct state {
    cln::cl_F pi[3];  // body angular momentum
    cln::cl_F q[4];   // attitude quaternion, scalar last
};

// The solution at each of `times` (strictly increasing, the first >= 0; t = 0 gives the initial
// state), starting at t = 0 from (pi0, q0). inertia, gains, pi0 and q0 are exact GiNaC values
// (rationals are used exactly, anything else is evaluated at the working precision); q0 must be a
// unit quaternion (to 1e-12). The results are accurate to about `digits` significant digits
// (truncation below 10^-(digits+5) per step, round-off controlled by guard_digits) and are
// returned in the float format of `digits` digits.
//
// Throws std::invalid_argument on bad input (times not increasing or negative, a value that is
// not a real number, I_i <= 0, |q0| != 1, digits outside [min_digits, max_digits]) and
// std::runtime_error when the integration cannot reach a requested time (the solution blows up
// in finite time, as it does for some gains).
std::vector<state> integrate(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                             const GiNaC::ex pi0[3], const GiNaC::ex q0[4],
                             const std::vector<cln::cl_RA> &times, long digits = 40);

// Statistics of the last call of integrate() in this thread (for benchmarks and tests).
struct taylor_stats {
    long steps = 0;       // Taylor steps taken
    long max_order = 0;   // highest order used
    long order_sum = 0;   // sum of the orders of all steps
};
taylor_stats last_stats();

// The conversion integrate() applies to its inputs: x at `digits` digits, exactly rounded when
// x is rational; digits in [min_digits, max_digits + guard_digits]. Throws
// std::invalid_argument (naming `what`) when x is not a real number.
cln::cl_F to_float(const GiNaC::ex &x, long digits, const char *what);

}  // namespace sok3ref
