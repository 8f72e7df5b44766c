/* sok3: the fixed-step trajectory driver and its output sinks. Steppers never print; the driver
 * hands every N-th state to a sink. */
#ifndef SOK3_TRAJECTORY_H
#define SOK3_TRAJECTORY_H

#include <stddef.h>
#include <stdio.h>

#include "sok3/attitude.h"
#include "sok3/model.h"
#include "sok3/stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One output row: time, body momentum, H and K (eqs. (8), (7)); with an attitude method also
 * the attitude quaternion (scalar last) and, for the MRP methods, s. */
typedef struct sok3_row {
    double t;
    double pi[3];
    double energy;
    double casimir;
    int has_attitude; /* q is set */
    int has_mrp;      /* s is set */
    double q[4];
    double s[3];
} sok3_row;

/* A sink takes rows; write returns SOK3_OK or SOK3_ESINK (the driver then stops and returns it). */
typedef struct sok3_sink {
    int (*write)(void *ctx, const sok3_row *row);
    void *ctx;
} sok3_sink;

/* CSV on a stream: header "t,pi1,pi2,pi3,H,K" (then ",q1,q2,q3,q4" and ",s1,s2,s3" when the
 * rows carry them), written before the first row; numbers with 17 significant digits.
 * sok3_csv_sink_make sets *s (stream, header not yet written) and returns the sink bound to it; s
 * and the stream must outlive the sink, which neither flushes nor closes the stream. A failed
 * write (fputs/fprintf error) is SOK3_ESINK; part of the row may then have been written. */
typedef struct sok3_csv_sink {
    FILE *stream;
    int header_written;
} sok3_csv_sink;
sok3_sink sok3_csv_sink_make(sok3_csv_sink *s, FILE *stream);

/* Rows into a caller's buffer rows[0 .. capacity-1]; sok3_memory_sink_make sets *s (count 0).
 * Each write copies the row to rows[count++]; a full buffer is SOK3_ESINK and changes nothing. */
typedef struct sok3_memory_sink {
    sok3_row *rows;
    size_t capacity;
    size_t count;
} sok3_memory_sink;
sok3_sink sok3_memory_sink_make(sok3_memory_sink *s, sok3_row *rows, size_t capacity);

/* Integrate nsteps steps of size dt from pi (and a, or NULL), writing the state at t = 0 and
 * after every `every` steps (and after the last step) to sink (or no output if sink is NULL).
 * Time is n * dt, never accumulated. On return pi (and a) hold the last state reached and
 * *done (if not NULL) the steps completed; on a failed step the code of the stepper is
 * returned and the state is that at t = *done * dt.
 * Errors: SOK3_EINVAL (NULL m, stepper, w or pi; nsteps < 0; every < 1; a sink without write),
 *   nothing done, *done = 0; the stepper's codes (sok3/stepper.h: SOK3_ESINGULAR, SOK3_ENOCONV,
 *   SOK3_ENONFINITE, SOK3_EINVAL for a model without the stepper's kernels); SOK3_ESINK from the
 *   sink, the state then being that after step *done (rows up to the refused one were written).
 * Returns SOK3_OK after nsteps steps (*done = nsteps). No allocation, no printing. */
int sok3_trajectory(const sok3_model *m, const sok3_stepper *stepper, sok3_workspace *w, double dt, long nsteps,
                    long every, double pi[3], double a[9], const sok3_sink *sink, long *done);

/* The same with the body's attitude reconstructed along the way (sok3/attitude.h): after each
 * dynamics step pi_n -> pi_{n+1}, the attitude method am advances att (set by
 * sok3_attitude_init) with that pair; the rows carry q (and s for the MRP methods). A failed
 * attitude step undoes the dynamics step, so on failure pi and att are both those at
 * t = *done * dt. Errors: as sok3_trajectory, plus SOK3_EINVAL for a NULL am, aw or att, and the
 * attitude method's codes (sok3/attitude.h). */
int sok3_trajectory_attitude(const sok3_model *m, const sok3_stepper *stepper, sok3_workspace *w,
                             const sok3_attitude_method *am, sok3_attitude_workspace *aw, double dt, long nsteps,
                             long every, double pi[3], sok3_attitude_state *att, const sok3_sink *sink, long *done);

#ifdef __cplusplus
}
#endif

#endif /* SOK3_TRAJECTORY_H */
