/* Embedded use of sok3: the generated kernels of one scene (generated/paper_s4) and a Lewis-Simo
 * step written here with them alone. No libsok3, no CMake, no GiNaC, no allocation; only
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
 * with the generated Jacobian, from x = dt S^-1 pi; then pi <- cay(-X^K) pi. Returns 0, or -1
 * (Cayley pole, singular Jacobian, no convergence) with pi unchanged. */
static int ls_step(double dt, double pi[3])
{
    const sok3_model *m = &sok3_paper_s4;
    double x[3], f[3], j[9], scale = 0;
    for (int i = 0; i < 3; ++i) {
        x[i] = dt * pi[i] / m->sdiag[i];
        if (fabs(x[i]) > scale) scale = fabs(x[i]);
    }
    for (int it = 0; it < 50; ++it) {
        if (!(sok3_paper_s4_ls_residual(NULL, x, pi, dt, f, j) > 0)) return -1; /* Cayley pole */
        /* dx = J^-1 f by the adjugate */
        const double c0 = j[4] * j[8] - j[5] * j[7], c1 = j[5] * j[6] - j[3] * j[8], c2 = j[3] * j[7] - j[4] * j[6];
        const double det = j[0] * c0 + j[1] * c1 + j[2] * c2;
        if (!(det != 0)) return -1;
        const double dx[3] = {
            (c0 * f[0] + (j[2] * j[7] - j[1] * j[8]) * f[1] + (j[1] * j[5] - j[2] * j[4]) * f[2]) / det,
            (c1 * f[0] + (j[0] * j[8] - j[2] * j[6]) * f[1] + (j[2] * j[3] - j[0] * j[5]) * f[2]) / det,
            (c2 * f[0] + (j[1] * j[6] - j[0] * j[7]) * f[1] + (j[0] * j[4] - j[1] * j[3]) * f[2]) / det};
        double n = 0;
        for (int i = 0; i < 3; ++i) {
            x[i] -= dx[i];
            if (fabs(dx[i]) > n) n = fabs(dx[i]);
        }
        if (n <= 1e-15 * scale) {
            double out[3];
            if (!(sok3_paper_s4_coadjoint_cayley(NULL, x, pi, out) > 0)) return -1;
            for (int i = 0; i < 3; ++i) pi[i] = out[i];
            return 0;
        }
    }
    return -1;
}

int main(void)
{
    const sok3_model *m = &sok3_paper_s4;
    double pi[3] = {m->pi0[0], m->pi0[1], m->pi0[2]};
    const double h0 = sok3_paper_s4_energy(NULL, pi), k0 = sok3_paper_s4_casimir(NULL, pi);
    const long nsteps = 240; /* t = 0 .. 30 with dt = 1/8, the scene's run */
    for (long n = 1; n <= nsteps; ++n)
        if (ls_step(m->dt, pi) != 0) {
            fprintf(stderr, "embedded: step %ld failed\n", n);
            return 1;
        }
    const double dh = fabs(sok3_paper_s4_energy(NULL, pi) / h0 - 1), dk = fabs(sok3_paper_s4_casimir(NULL, pi) / k0 - 1);
    printf("%s: %ld Lewis-Simo steps of %g: pi = (%.17g, %.17g, %.17g), |dH/H| = %.1e, |dK/K| = %.1e\n", m->name,
           nsteps, m->dt, pi[0], pi[1], pi[2], dh, dk);
    return dh <= 1e-12 && dk <= 1e-12 ? 0 : 1;
}
