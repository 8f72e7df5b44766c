/* ensemble_mem.h. madvise and MADV_HUGEPAGE are outside POSIX (Linux, the BSDs' own), hence the
 * feature macro of this file alone. */
#define _DEFAULT_SOURCE
#include "ensemble_mem.h"

#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

void *ensemble_alloc(size_t size)
{
    void *p = malloc(size);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    enum { HUGE_PAGE = 2 << 20 }; /* x86-64's and arm64's (4 KiB granule) */
    const long pg = sysconf(_SC_PAGESIZE);
    if (p && size >= HUGE_PAGE && pg > 0) {
        /* the pages wholly inside the block (mapped by itself, or from the heap: the hint is the
         * range's either way); the kernel backs the 2 MiB-aligned parts of it with huge pages */
        const uintptr_t m = (uintptr_t)pg - 1, a = ((uintptr_t)p + m) & ~m, b = ((uintptr_t)p + size) & ~m;
        if (b > a) (void)madvise((void *)a, b - a, MADV_HUGEPAGE); /* a hint: its failure changes nothing */
    }
#endif
    return p;
}
