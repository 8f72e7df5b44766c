/* sok3: the `sok3 paper` subcommand (apps/paper/main.c), linked into the sok3 command. */
#ifndef SOK3_PAPER_H
#define SOK3_PAPER_H

/* sok3 paper [--out DIR] [--quick]: argv[1] is "paper". Exit status 0, 1 (a failed run, no
 * gnuplot, an unwritable DIR) or 2 (usage). */
int sok3_paper_main(int argc, char **argv);

#endif /* SOK3_PAPER_H */
