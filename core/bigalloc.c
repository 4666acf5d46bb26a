/* Arrays of megabytes (a million-row column, a whole file).  Their first
 * touch faults each 4 KB page in; on a virtual machine a fault costs
 * microseconds, so filling 24 MB of doubles took twice as long as parsing
 * them.  The kernel is asked (madvise MADV_HUGEPAGE, Linux's transparent
 * huge pages in their "madvise" mode) to back the 2 MB-aligned interior of
 * such a block by 2 MB pages: a few hundred times fewer faults.  The block
 * stays an ordinary malloc block (free, realloc); where the advice is not
 * available nothing changes but the speed. */
#define _DEFAULT_SOURCE /* madvise */
#include "matfit/bigalloc.h"

#include <stdint.h>
#include <stdlib.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

/* Below this a block is left alone: the advice costs a system call. */
#define MF_BIG_MIN ((size_t)4 << 20)
#define MF_HUGE_PAGE ((uintptr_t)2 << 20)

void mf_big_advise(void *p, size_t n)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (!p || n < MF_BIG_MIN)
        return;
    uintptr_t a = ((uintptr_t)p + MF_HUGE_PAGE - 1) & ~(MF_HUGE_PAGE - 1);
    uintptr_t b = ((uintptr_t)p + n) & ~(MF_HUGE_PAGE - 1);
    if (b > a)
        (void)madvise((void *)a, b - a, MADV_HUGEPAGE); /* advice: a refusal is no error */
#else
    (void)p;
    (void)n;
#endif
}

void *mf_big_realloc(void *p, size_t n)
{
    void *q = realloc(p, n);
    if (q)
        mf_big_advise(q, n);
    return q;
}
