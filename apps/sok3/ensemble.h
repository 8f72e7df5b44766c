/* `sok3 ensemble`: Monte Carlo ensembles around a scene (docs/scene-format.md, "The ensemble
 * file"). The ensemble file is read by the one scene reader (`sok3gen --resolve`, as `sok3 run`
 * reads scene files); this command draws the samples, integrates them on the parametric model
 * (every sample has its own body and gains), and writes the statistics. */
#ifndef SOK3_APPS_ENSEMBLE_H
#define SOK3_APPS_ENSEMBLE_H

#include <stddef.h>

/* sok3 ensemble FILE [--out DIR] [--threads N]: returns the exit status (0, 1 failure, 2 bad
 * input), after one line on stderr when it is not 0. */
int sok3_ensemble_main(int argc, char **argv);

/* From cli.c: the resolved text of the file at path (read as it is when it is resolved already,
 * else through sok3gen --resolve) into text[size]. Returns 0, or the exit status to give (the
 * message is printed, prefixed by who; a directory is "PATH: a directory, not WHAT"). */
int sok3_cli_resolved_text(const char *who, const char *path, const char *what, char *text, size_t size);

/* From cli.c: s made safe for a terminal and one line (control bytes and backslash escaped as in
 * C); static storage, four at a time. */
const char *sok3_cli_shown(const char *s);

#endif /* SOK3_APPS_ENSEMBLE_H */
