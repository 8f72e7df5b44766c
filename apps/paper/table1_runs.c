/* The Table 1 experiment (table1.h), shared by `sok3 paper` and bench/bench_attitude.c. */
#define _POSIX_C_SOURCE 200809L
#include "table1.h"

#include "harness.h"
#include "sok3/stepper.h"

int sok3_table1_run(const sok3_scene *sc, const sok3_attitude_method *am, int e, double (*pi_src)[3],
                    double (*const std[2])[4], double (*out)[4], double err[2], double *iterations)
{
    const double dt = ldexp(1.0, -e);
    const long n = 30L << e, stride = 1L << (SOK3_TABLE1_EFINE - e), every = 1L << (e - 3);
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_workspace ws;
    sok3_workspace_init(&ws);
    sok3_attitude_state st;
    sok3_attitude_init(&st, sc->attitude0);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    err[0] = err[1] = 0;
    if (out) memcpy(out[0], st.q, sizeof out[0]);
    for (long s = 1; s <= n; ++s) {
        double next[3];
        if (pi_src) {
            memcpy(pi, pi_src[(s - 1) * stride], sizeof pi);
            memcpy(next, pi_src[s * stride], sizeof next);
        } else {
            memcpy(next, pi, sizeof next);
            if (sok3_lewis_simo.step(sc->system, &ws, dt, next, NULL)) return 0;
        }
        if (am->step(sc->system, &w, dt, pi, next, &st)) return 0;
        memcpy(pi, next, sizeof pi);
        if (s % every == 0) {
            for (int k = 0; k < 2; ++k)
                if (std[k]) {
                    const double d = sok3_quat_distance(st.q, std[k][s / every]);
                    if (d > err[k]) err[k] = d;
                }
            if (out) memcpy(out[s / every], st.q, sizeof out[0]);
        }
    }
    if (iterations) *iterations = (double)w.iterations / (double)n;
    return 1;
}

typedef struct timed_run {
    const sok3_scene *sc;
    const sok3_attitude_method *am;
    double dt;
    long n, stride;
    double (*pi)[3];
} timed_run;

/* The attitude steps alone, on the stored Pi. */
static int attitude_steps(void *ctx)
{
    const timed_run *r = ctx;
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st;
    sok3_attitude_init(&st, r->sc->attitude0);
    for (long s = 0; s < r->n; ++s)
        if (r->am->step(r->sc->system, &w, r->dt, r->pi[s * r->stride], r->pi[(s + 1) * r->stride], &st)) return 0;
    return 1;
}

int sok3_table1_time(const sok3_scene *sc, const sok3_attitude_method *am, int e, double (*pi)[3], int batches,
                     double *seconds)
{
    timed_run r = {sc, am, ldexp(1.0, -e), 30L << e, 1L << (SOK3_TABLE1_EFINE - e), pi};
    return sok3_bench_measure(attitude_steps, &r, batches, seconds);
}
