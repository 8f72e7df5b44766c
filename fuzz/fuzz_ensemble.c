/* libFuzzer target: the reader of resolved ensembles (apps/sok3/ensemble_file.c), as
 * `sok3 ensemble FILE` calls it (fuzz/README.md). The contract: it never crashes or hangs, and it
 * accepts an ensemble or refuses it with one line "FILE: ..." (FILE:LINE for the base scene's
 * lines). An accepted ensemble has what the command relies on without checking again. */
#include "ensemble_file.h"

#include "fuzz_text.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define PATH "fuzz.resolved"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    static ensemble e;
    char message[1024];
    memset(message, 0, sizeof message);
    if (ensemble_parse(text, PATH, &e, message, sizeof message)) {
        if (strncmp(message, PATH ":", strlen(PATH ":")) != 0 || strchr(message, '\n') != NULL ||
            strlen(message) <= strlen(PATH ":"))
            abort();
        free(text);
        return 0;
    }
    /* what ensemble.c uses as it is */
    if (memchr(e.name, '\0', sizeof e.name) == NULL || memchr(e.description, '\0', sizeof e.description) == NULL)
        abort();
    if (e.samples < 1 || e.every < 1 || e.steps < 1 || e.steps % e.every || e.seed < 0 || !e.dyn) abort();
    if (e.nq < 1 || e.nq > NQ || e.np < 0 || e.np > MAXPCT) abort();
    /* the output folder's name (out/ensemble/NAME: no '/', no "..") and a figure per quantity */
    char name[sizeof e.name];
    if (resolved_identifier(e.name, 0, name)) abort();
    for (int i = 0; i < e.nq; ++i) {
        if (e.q[i] < 0 || e.q[i] >= NQ || (e.q[i] == Q_ANGLE && !e.am)) abort();
        for (int j = 0; j < i; ++j)
            if (e.q[j] == e.q[i]) abort();
    }
    for (int i = 0; i < e.np; ++i)
        if (!(e.pct[i] >= 0 && e.pct[i] <= 100) || (i && !(e.pct[i] > e.pct[i - 1]))) abort();
    int zero = 1;
    for (int i = 0; i < 4; ++i) {
        if (!isfinite(e.target[i])) abort();
        zero = zero && e.target[i] == 0;
    }
    if (zero || e.samples > SOK3_MAX_SAMPLES) abort();
    if (resolved_body(e.base.inertia) || resolved_unit_gain(e.base.gains)) abort();
    for (int c = 0; c < NCOMP; ++c) {
        const dist *d = &e.comp[c];
        if (d->kind < 0 || d->kind > 3) abort();
        if ((d->kind == 1 || d->kind == 2) && !(d->lo < d->hi)) abort();
        if (d->kind == 2 && !(d->sd > 0 && d->lo <= 0 && d->hi >= 0)) abort();
        if (d->kind == 3 && (d->n < 1 || d->n > MAXLIST)) abort();
    }
    free(text);
    return 0;
}
