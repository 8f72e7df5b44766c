/* libFuzzer target: the C reader of resolved scenes (apps/sok3/resolved.c), as `sok3 run FILE`
 * and `sok3 info FILE` call it (fuzz/README.md). The contract: it never crashes or hangs, and it
 * accepts a scene or refuses it with one line "FILE:LINE: KEY: REASON" (or "FILE: KEY: REASON",
 * "FILE:LINE: REASON"). An accepted scene has what the command relies on. */
#include "resolved.h"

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
    resolved_scene rs;
    char message[1024];
    memset(message, 0, sizeof message);
    const int rc = resolved_scene_parse(text, PATH, &rs, message, sizeof message);
    if (rc != 0) {
        /* one line, naming the file, and not empty after it */
        if (strncmp(message, PATH ":", strlen(PATH ":")) != 0 || strchr(message, '\n') != NULL ||
            strlen(message) <= strlen(PATH ":"))
            abort();
    } else {
        /* what cli.c uses without checking again */
        if (memchr(rs.name, '\0', sizeof rs.name) == NULL || memchr(rs.model, '\0', sizeof rs.model) == NULL ||
            memchr(rs.description, '\0', sizeof rs.description) == NULL || !rs.name[0] || !rs.model[0])
            abort();
        if (!(rs.dt > 0) || !(rs.t_end > 0) || !isfinite(rs.dt) || !isfinite(rs.t_end) || rs.steps < 0 ||
            rs.first_dynamics == 0 || (rs.methods & rs.first_dynamics) == 0)
            abort();
        const double *v[] = {rs.inertia, rs.gains, rs.pi0, rs.attitude0};
        const int n[] = {3, 3, 3, 4};
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < n[i]; ++j)
                if (!isfinite(v[i][j])) abort();
        /* a name that is a path component, a body and gains the parametric model binds, a unit q */
        char name[sizeof rs.name];
        if (resolved_identifier(rs.name, 1, name) || resolved_identifier(rs.model, 1, name)) abort();
        if (resolved_body(rs.inertia) || resolved_unit_gain(rs.gains)) abort();
        const double *q = rs.attitude0;
        if (!(fabs(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1) <= SOK3_UNIT_TOLERANCE)) abort();
    }
    free(text);
    return 0;
}
