/* The large arrays of `sok3 ensemble` (every sample's values, the statistics' groups): malloc, and
 * on Linux a hint that they be backed by transparent huge pages. The values are written once, far
 * apart, into memory never touched before: with 4 KiB pages a run took a page fault every 512
 * doubles, and two threads of one process took them under the one address space's lock.
 * bench/bench_ensemble.sh --repeats 7 on 2026-12-18 (10^5 samples of the example): the integration
 * 0.95-1.04 s -> 0.46-0.68 s on one thread, 0.86 -> 0.32-0.45 s on two. Only a hint: where the system does not
 * offer the pages (transparent_hugepage "never", another system) the memory is ordinary, with the
 * same contents; free() releases it. */
#ifndef SOK3_APPS_ENSEMBLE_MEM_H
#define SOK3_APPS_ENSEMBLE_MEM_H

#include <stddef.h>

/* malloc(size), with the hint when size is at least one huge page; NULL when out of memory. */
void *ensemble_alloc(size_t size);

#endif /* SOK3_APPS_ENSEMBLE_MEM_H */
