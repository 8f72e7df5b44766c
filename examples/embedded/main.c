/* Embedded use of sok3: the generated kernels of one model (generated/paper_s4, with its system
 * and the scene paper_s4) and a Lewis-Simo step written here with them alone. No libsok3, no CMake, no GiNaC, no allocation; only
 * <math.h> (fabs) and <stdio.h> for the report. Build and run (README.md in this folder):
 *
 *   cc -std=c11 -O2 -ffp-contract=off -I../../runtime/include -I../../generated/paper_s4 \
 *      main.c ../../generated/paper_s4/sok3_paper_s4.c -lm -o embedded && ./embedded
 *
 * Exit status 0 when every step converged and H and K are conserved to a relative 1e-12. */
#include <math.h>
#include <stdio.h>

#include "sok3_paper_s4.h"

/* One Lewis-Simo step (MATH 1a): solve F(x) = S x - dt/2 (pi + cay(-X^K) pi) = 0 by full Newton
 * with the generated Jacobian, from x = dt S^-1 pi. The fused kernel ls_newton does one Newton
 * iteration (residual, Jacobian and the 3x3 solve; the new iterate is y[0..2] / y[3]) and returns
 * the momentum cay(-X_new^K) pi of the new iterate in next[0..2], with its Cayley-pole monitor in
 * next[3]. Returns 0, or -1 (Cayley pole, singular Jacobian, no convergence) with pi unchanged. */
static int ls_step(double dt, double pi[3])
{
    const sok3_system *sys = &sok3_paper_s4_system; /* the model bound to its body: S's diagonal */
    double x[3], y[4], next[4], scale = 0;
    for (int i = 0; i < 3; ++i) {
        x[i] = dt * pi[i] / sys->sdiag[i];
        if (fabs(x[i]) > scale) scale = fabs(x[i]);
    }
    for (int it = 0; it < 50; ++it) {
        if (!(sok3_paper_s4_ls_newton(NULL, x, pi, dt, y, next) > 0)) return -1; /* Cayley pole at x */
        if (!(y[3] != 0)) return -1;                                            /* singular Jacobian */
        double n = 0;
        for (int i = 0; i < 3; ++i) {
            const double xi = y[i] / y[3];
            if (!(fabs(xi - x[i]) <= n)) n = fabs(xi - x[i]); /* NaN propagates */
            x[i] = xi;
        }
        if (n <= 1e-15 * scale) {
            if (!(next[3] > 0)) return -1; /* the new iterate is across the Cayley pole */
            for (int i = 0; i < 3; ++i) pi[i] = next[i];
            return 0;
        }
        if (n != n) return -1;
    }
    return -1;
}

int main(void)
{
    const sok3_scene *sc = &sok3_scene_paper_s4; /* the initial state and run of the scene paper_s4 */
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    const double h0 = sok3_paper_s4_energy(NULL, pi), k0 = sok3_paper_s4_casimir(NULL, pi);
    const long nsteps = 240; /* t = 0 .. 30 with dt = 1/8, the scene's run */
    for (long n = 1; n <= nsteps; ++n)
        if (ls_step(sc->dt, pi) != 0) {
            fprintf(stderr, "embedded: step %ld failed\n", n);
            return 1;
        }
    const double dh = fabs(sok3_paper_s4_energy(NULL, pi) / h0 - 1), dk = fabs(sok3_paper_s4_casimir(NULL, pi) / k0 - 1);
    printf("%s: %ld Lewis-Simo steps of %g: pi = (%.17g, %.17g, %.17g), |dH/H| = %.1e, |dK/K| = %.1e\n", sc->name,
           nsteps, sc->dt, pi[0], pi[1], pi[2], dh, dk);
    return dh <= 1e-12 && dk <= 1e-12 ? 0 : 1;
}
