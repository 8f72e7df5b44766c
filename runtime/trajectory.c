/* libsok3: the fixed-step trajectory driver and sinks (sok3/trajectory.h). */
#include "sok3/trajectory.h"

static int csv_write(void *ctx, const sok3_row *r)
{
    sok3_csv_sink *s = ctx;
    if (!s->header_written) {
        if (fputs("t,pi1,pi2,pi3,H,K\n", s->stream) < 0) return SOK3_ESINK;
        s->header_written = 1;
    }
    if (fprintf(s->stream, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r->t, r->pi[0], r->pi[1], r->pi[2], r->energy,
                r->casimir) < 0)
        return SOK3_ESINK;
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

static int emit(const sok3_model *m, const sok3_sink *sink, double t, const double pi[3])
{
    if (!sink) return SOK3_OK;
    sok3_row r = {t, {pi[0], pi[1], pi[2]}, m->energy(m->par, pi), m->casimir(m->par, pi)};
    return sink->write(sink->ctx, &r);
}

int sok3_trajectory(const sok3_model *m, const sok3_stepper *stepper, sok3_workspace *w, double dt, long nsteps,
                    long every, double pi[3], double a[9], const sok3_sink *sink, long *done)
{
    if (done) *done = 0;
    if (!m || !stepper || !w || !pi || nsteps < 0 || every < 1 || (sink && !sink->write)) return SOK3_EINVAL;
    int rc = emit(m, sink, 0.0, pi);
    if (rc) return rc;
    for (long n = 1; n <= nsteps; ++n) {
        rc = stepper->step(m, w, dt, pi, a);
        if (rc) return rc;
        if (done) *done = n;
        if (n % every == 0 || n == nsteps) {
            rc = emit(m, sink, (double)n * dt, pi);
            if (rc) return rc;
        }
    }
    return SOK3_OK;
}
