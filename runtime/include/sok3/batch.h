/* sok3: the batched Lewis-Simo step, SOK3_BATCH_LANES trajectories of the parametric model per
 * call (issue 14). Each lane is one trajectory with its own system (its own I and eps), its own Pi
 * and its own workspace, and gives bit for bit what sok3_lewis_simo gives that trajectory with
 * that workspace (sok3/stepper.h: the same predictor, Newton iterations, stopping rules and
 * commit). The lanes run side by side in the vector registers on the generated batched kernels
 * (sok3/kernels.def, batch column: ls_newton_batch), lane-minor like them: entry i of lane l at
 * [i][l].
 *
 * sok3_lewis_simo_batch (names for double; _l long double, _q binary128):
 *   sys[l]     lane l's system, NULL: the lane is inactive (never stepped)
 *   w[l]       lane l's workspace: settings (tol, max_iter, predictor, extrapolation; the caller
 *              may change them between calls), counts and predictor history, exactly those of the
 *              single-trajectory step; set to the defaults by sok3_lewis_simo_batch_init
 *   status[l]  SOK3_OK, or why lane l stopped: the code its step failed with (as sok3_lewis_simo's:
 *              SOK3_ESINGULAR, SOK3_ENOCONV, SOK3_ENONFINITE, SOK3_EINVAL), SOK3_EINVAL for an
 *              inactive lane. A stopped lane is not stepped again (its Pi and workspace stay as
 *              before the failed step) until the caller sets its status to SOK3_OK, for instance
 *              after a smaller dt or a new Pi; it changes nothing in the other lanes.
 *   model, par and the rest: read-only, set by sok3_lewis_simo_batch_init (par: the lanes' parameter blocks,
 *              [slot][lane], by sok3_batch_par_set; the lanes' constants of the stopping rules).
 *
 * sok3_lewis_simo_batch_init(b, sys, lanes): lanes 1..SOK3_BATCH_LANES, lane l < lanes stepping sys[l]
 *   (NULL: inactive), the others inactive. Every system must be bound to one model with the
 *   batched kernels (sok3_parametric via sok3_system_bind) and must outlive b. SOK3_EINVAL for bad
 *   arguments (*b then unspecified), else SOK3_OK.
 * sok3_batch_par_set(model, par, lane, lane_par): copies lane_par's model->npar slots (a bound
 *   parameter block, sok3_system.par) to lane `lane` of the lane-minor block par[slot][lane]
 *   (par[slot * SOK3_BATCH_LANES + lane]), the batched kernels' par. SOK3_EINVAL for NULL or a lane
 *   outside 0..SOK3_BATCH_LANES-1.
 * sok3_lewis_simo_batch_step(b, dt, pi): one Lewis-Simo step of size dt of every lane whose status is
 *   SOK3_OK: in/out pi[i][l], component i of lane l's Pi (the lanes not stepped are left as they
 *   are). The SO_K(3) configuration is not propagated (the ensemble integrates Pi). Returns
 *   SOK3_EINVAL for NULL arguments, else SOK3_OK: each lane's outcome is in its status. No
 *   allocation, no printing; a lane whose start from the history fails is stepped by
 *   sok3_lewis_simo itself (which retries from the sweeps), which gives the same bits.
 *
 * sok3_lewis_simo_batch_walk(b, dt, nsteps, pi, rows): nsteps calls of sok3_lewis_simo_batch_step(b,
 *   dt, pi), rows[k][i][l] = pi[i][l] after the k-th (unless rows is NULL): the same bits, statuses
 *   and workspaces. Faster: while every lane that steps continues a full history with the
 *   default predictor (extrapolation 6) and converges, the walk keeps the histories side by side
 *   and predicts, iterates and commits all lanes at once, writing the workspaces back at the end
 *   of such a stretch; every other step is sok3_lewis_simo_batch_step's. SOK3_EINVAL for NULL
 *   arguments or nsteps < 0, else SOK3_OK (each lane's outcome in its status).
 *
 * Speed: bench_steppers, the rows "batch: 8 trajectories (per lane)" and "batch walk (per lane)"
 * under "lewis_simo parametric" (ns per trajectory-step, beside the single step's). */
#ifndef SOK3_BATCH_H
#define SOK3_BATCH_H

#include "sok3/model.h"
#include "sok3/status.h"
#include "sok3/stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SOK3_BATCH_API(R, S)                                                                                  \
    typedef struct sok3_lewis_simo_batch##S {                                                                 \
        const sok3_system##S *sys[SOK3_BATCH_LANES]; /* lane l's system; NULL: inactive */                    \
        sok3_workspace##S w[SOK3_BATCH_LANES];       /* lane l's workspace (sok3/stepper.h) */                \
        int status[SOK3_BATCH_LANES];                /* SOK3_OK or why lane l stopped */                      \
        const sok3_model##S *model;                  /* the lanes' model (read-only) */                       \
        R par[SOK3_BATCH_NPAR][SOK3_BATCH_LANES];    /* the lanes' parameter blocks (read-only) */            \
        /* the lanes' constants of the stopping rules (read-only): 1/|S_ii|, |S^-1|, |Kmat|, |g|/4 */         \
        R sinv[3][SOK3_BATCH_LANES], sigma[SOK3_BATCH_LANES], k[SOK3_BATCH_LANES],                            \
            gamma[SOK3_BATCH_LANES];                                                                          \
    } sok3_lewis_simo_batch##S;                                                                               \
    int sok3_lewis_simo_batch_init##S(sok3_lewis_simo_batch##S *b, const sok3_system##S *const sys[], int lanes); \
    int sok3_batch_par_set##S(const sok3_model##S *model, R *par, int lane, const R *lane_par);               \
    int sok3_lewis_simo_batch_step##S(sok3_lewis_simo_batch##S *b, R dt, R (*pi)[SOK3_BATCH_LANES]);          \
    int sok3_lewis_simo_batch_walk##S(sok3_lewis_simo_batch##S *b, R dt, long nsteps, R (*pi)[SOK3_BATCH_LANES],  \
                                      R (*rows)[3][SOK3_BATCH_LANES])

SOK3_BATCH_API(double, );
SOK3_BATCH_API(long double, _l);
#ifdef SOK3_HAVE_FLOAT128
SOK3_BATCH_API(sok3_float128, _q);
#endif

#ifdef __cplusplus
}
#endif

#endif /* SOK3_BATCH_H */
