// sok3ref: the exact Jacobi-elliptic solution of the forced Euler equations (MATH.md section 2)
// for Pi0 = (0, d, g), in CLN floating point.
//
// With b_i = (1 - eps_i) a_i, u = lam t:
//   about Pi2:  Pi = (al sn(u|m), d dn(u|m), g cn(u|m)),  lam = d sqrt(-b1 b3),  m = b2 g^2 / (b3 d^2)
//   about Pi3:  Pi = (al sn(u|m), d cn(u|m), g dn(u|m)),  lam = g sqrt(-b1 b2),  m = b3 d^2 / (b2 g^2)
// and al = b1 d g / lam in both. (Substituting sn' = cn dn, cn' = -sn dn, dn' = -m sn cn gives
// exactly these conditions; the sign of lam follows d or g and cancels in al.) The two forms are
// the reciprocal-modulus transformation of each other: they are the same solution whenever both
// lam are real, and the one with m < 1 is used (m = 1 is the separatrix, refused). When only one
// lam is real its m is <= 0 and the negative-parameter ("imaginary modulus") transformation is
// applied inside jacobi_sncndn. When neither is real (b1 b2 >= 0 and b1 b3 >= 0) the orbit
// through Pi0 is unbounded and is refused. Pi0 with d = 0 or g = 0 (or b1 = 0) is an equilibrium:
// Pi(t) = Pi0, and it has no period.
#pragma once

#include <ginac/ginac.h>

#include <cln/float.h>
#include <cln/rational.h>

#include <array>
#include <vector>

namespace sok3ref {

// sn(u|m), cn(u|m), dn(u|m) for real u and any real parameter m (m = k^2), at the precision of
// u and m (the lower of the two): 0 <= m < 1 by the AGM (descending Landen, A&S 16.4) after
// reducing u modulo 4K(m), with dn = sqrt(cn^2 + (1 - m) sn^2); m < 0 by sn(u|m) = sd(v|mu)/sqrt(1-m), cn = cd(v|mu), dn = nd(v|mu) with
// mu = -m/(1-m), v = u sqrt(1-m) (A&S 16.10); m = 1 by tanh, sech, sech; m > 1 by the reciprocal
// modulus sn(u|m) = sn(k u|1/m)/k, cn(u|m) = dn(k u|1/m), dn(u|m) = cn(k u|1/m) (A&S 16.11).
std::array<cln::cl_F, 3> jacobi_sncndn(const cln::cl_F &u, const cln::cl_F &m);

// The complete elliptic integral of the first kind K(m) = pi / (2 AGM(1, sqrt(1-m))) for m < 1
// (m < 0 via K(m) = K(mu)/sqrt(1-m)). Throws std::invalid_argument for m >= 1.
cln::cl_F elliptic_k(const cln::cl_F &m);

// The closed form for one Pi0 = (0, d, g), evaluated at `digits` digits (internally with
// guard digits). axis: 2 or 3 for the two forms above, 0 for an equilibrium.
struct elliptic_orbit {
    int axis = 0;
    cln::cl_F lam, al, m, d, g;  // at digits + guard_digits
};
// Throws std::invalid_argument for bad input (as sok3ref::integrate), the separatrix (m = 1)
// and unbounded orbits.
elliptic_orbit elliptic_orbit_of(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                                 const GiNaC::ex &d, const GiNaC::ex &g, long digits = 40);

// Pi(t) for Pi0 = (0, d, g), rounded to `digits` digits.
std::array<cln::cl_F, 3> elliptic_pi(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                                     const GiNaC::ex &d, const GiNaC::ex &g, const cln::cl_RA &t,
                                     long digits = 40);
// The same at many times (the orbit is set up once).
std::vector<std::array<cln::cl_F, 3>> elliptic_pi(const GiNaC::ex inertia[3],
                                                  const GiNaC::ex gains[3], const GiNaC::ex &d,
                                                  const GiNaC::ex &g,
                                                  const std::vector<cln::cl_RA> &times,
                                                  long digits = 40);

// The period T = 4 K(m) / |lam| of Pi(t). Throws std::invalid_argument also for an equilibrium.
cln::cl_F elliptic_period(const GiNaC::ex inertia[3], const GiNaC::ex gains[3],
                          const GiNaC::ex &d, const GiNaC::ex &g, long digits = 40);

// Whether pi0 has the form (0, d, g) this solution needs (pi0[0] zero, exactly or to
// 10^-(digits+guard_digits)).
bool has_elliptic_form(const GiNaC::ex pi0[3], long digits = 40);

}  // namespace sok3ref
