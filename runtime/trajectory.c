/* libsok3: the fixed-step trajectory driver and sinks (sok3/trajectory.h). */
#include "sok3/trajectory.h"

#include <string.h>

static int csv_write(void *ctx, const sok3_row *r)
{
    sok3_csv_sink *s = ctx;
    if (!s->header_written) {
        if (fputs("t,pi1,pi2,pi3,H,K", s->stream) < 0) return SOK3_ESINK;
        if (r->has_attitude && fputs(",q1,q2,q3,q4", s->stream) < 0) return SOK3_ESINK;
        if (r->has_mrp && fputs(",s1,s2,s3", s->stream) < 0) return SOK3_ESINK;
        if (fputs("\n", s->stream) < 0) return SOK3_ESINK;
        s->header_written = 1;
    }
    if (fprintf(s->stream, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", r->t, r->pi[0], r->pi[1], r->pi[2], r->energy,
                r->casimir) < 0)
        return SOK3_ESINK;
    if (r->has_attitude && fprintf(s->stream, ",%.17g,%.17g,%.17g,%.17g", r->q[0], r->q[1], r->q[2], r->q[3]) < 0)
        return SOK3_ESINK;
    if (r->has_mrp && fprintf(s->stream, ",%.17g,%.17g,%.17g", r->s[0], r->s[1], r->s[2]) < 0) return SOK3_ESINK;
    if (fputs("\n", s->stream) < 0) return SOK3_ESINK;
    return SOK3_OK;
}

sok3_sink sok3_csv_sink_make(sok3_csv_sink *s, FILE *stream)
{
    s->stream = stream;
    s->header_written = 0;
    sok3_sink k = {csv_write, s};
    return k;
}

static int memory_write(void *ctx, const sok3_row *r)
{
    sok3_memory_sink *s = ctx;
    if (s->count >= s->capacity) return SOK3_ESINK;
    s->rows[s->count++] = *r;
    return SOK3_OK;
}

sok3_sink sok3_memory_sink_make(sok3_memory_sink *s, sok3_row *rows, size_t capacity)
{
    s->rows = rows;
    s->capacity = capacity;
    s->count = 0;
    sok3_sink k = {memory_write, s};
    return k;
}

static int emit(const sok3_model *m, const sok3_sink *sink, double t, const double pi[3],
                const sok3_attitude_method *am, const sok3_attitude_state *att)
{
    if (!sink) return SOK3_OK;
    sok3_row r;
    memset(&r, 0, sizeof r);
    r.t = t;
    memcpy(r.pi, pi, sizeof r.pi);
    r.energy = m->energy(m->par, pi);
    r.casimir = m->casimir(m->par, pi);
    if (am && att) {
        r.has_attitude = 1;
        memcpy(r.q, att->q, sizeof r.q);
        r.has_mrp = am->mrp;
        memcpy(r.s, att->s, sizeof r.s);
    }
    return sink->write(sink->ctx, &r);
}

/* The driver: a (configuration) may be given only without an attitude method. */
static int drive(const sok3_model *m, const sok3_stepper *stepper, sok3_workspace *w, const sok3_attitude_method *am,
                 sok3_attitude_workspace *aw, double dt, long nsteps, long every, double pi[3], double a[9],
                 sok3_attitude_state *att, const sok3_sink *sink, long *done)
{
    if (done) *done = 0;
    if (!m || !stepper || !w || !pi || nsteps < 0 || every < 1 || (sink && !sink->write)) return SOK3_EINVAL;
    if (am && (!aw || !att || a)) return SOK3_EINVAL;
    int rc = emit(m, sink, 0.0, pi, am, att);
    if (rc) return rc;
    for (long n = 1; n <= nsteps; ++n) {
        double before[3];
        memcpy(before, pi, sizeof before);
        rc = stepper->step(m, w, dt, pi, a);
        if (rc) return rc;
        if (am) {
            rc = am->step(m, aw, dt, before, pi, att);
            if (rc) {
                memcpy(pi, before, sizeof before); /* both at t = (n - 1) dt */
                return rc;
            }
        }
        if (done) *done = n;
        if (n % every == 0 || n == nsteps) {
            rc = emit(m, sink, (double)n * dt, pi, am, att);
            if (rc) return rc;
        }
    }
    return SOK3_OK;
}

int sok3_trajectory(const sok3_model *m, const sok3_stepper *stepper, sok3_workspace *w, double dt, long nsteps,
                    long every, double pi[3], double a[9], const sok3_sink *sink, long *done)
{
    return drive(m, stepper, w, NULL, NULL, dt, nsteps, every, pi, a, NULL, sink, done);
}

int sok3_trajectory_attitude(const sok3_model *m, const sok3_stepper *stepper, sok3_workspace *w,
                             const sok3_attitude_method *am, sok3_attitude_workspace *aw, double dt, long nsteps,
                             long every, double pi[3], sok3_attitude_state *att, const sok3_sink *sink, long *done)
{
    if (!am) return SOK3_EINVAL;
    return drive(m, stepper, w, am, aw, dt, nsteps, every, pi, NULL, att, sink, done);
}
