/* The allocation-failure shim of tests/oom.sh: preloaded, it fails the
 * FAIL_AT-th malloc/calloc/realloc of the process (counting from the first
 * after it is loaded); COUNT_ALLOC prints how many there were, FAIL_BT a backtrace of the
 * failing call.  Allocations before the real functions are found come from
 * a static buffer.  An allocation NLopt makes is never the one failed (the
 * next one is): NLopt 2.7's nlopt_copy dereferences its own failed
 * allocation, a crash in the library, not in matfit.  Nor one of GSL's
 * gsl_odeiv2_control_alloc: GSL 2.7's gsl_odeiv2_control_standard_new
 * initialises the control it failed to allocate (under the handler
 * matfit turns off).  Nor one under jansson 2.14's json_loads, which
 * crashes on a failed allocation of its own (a five-line program that
 * only parses an object with the shim preloaded dies at its 15th).  All
 * are told by the library the caller lies in, so
 * the harness runs a matfit linked against them dynamically.  A failed
 * allocation sets errno to ENOMEM, as malloc does (glibc's pthread_create
 * asserts it). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <execinfo.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
static long n_alloc, fail_at = -1, inited;
static void *(*real_malloc)(size_t);
static void *(*real_calloc)(size_t, size_t);
static void *(*real_realloc)(void *, size_t);
static char boot[1 << 16]; static size_t boot_used;
static void init(void) {
    if (inited) return; inited = 2;
    real_malloc = dlsym(RTLD_NEXT, "malloc"); real_calloc = dlsym(RTLD_NEXT, "calloc");
    real_realloc = dlsym(RTLD_NEXT, "realloc");
    const char *e = getenv("FAIL_AT"); fail_at = e ? atol(e) : -1; inited = 1;
}
static int exempt(void *caller) {
    Dl_info d;
    if (caller && dladdr(caller, &d) && d.dli_fname && strstr(d.dli_fname, "libnlopt")) return 1;
    /* GSL's control allocates through a helper of its own, jansson's
     * parser through its lexer: look up the stack */
    void *b[16];
    int m = backtrace(b, 16);
    for (int i = 1; i < m; i++)
        if (dladdr(b[i], &d) && d.dli_sname &&
            (!strcmp(d.dli_sname, "gsl_odeiv2_control_alloc") || !strcmp(d.dli_sname, "json_loads")))
            return 1;
    return 0;
}
static int should_fail(void *caller) {
    if (inited != 1) return 0;
    long k = __atomic_add_fetch(&n_alloc, 1, __ATOMIC_RELAXED); /* the batch's threads */
    if (k != fail_at) return 0;
    if (exempt(caller)) { __atomic_store_n(&fail_at, k + 1, __ATOMIC_RELAXED); return 0; }
    if (getenv("FAIL_BT")) { void *b[12]; int m = backtrace(b, 12); backtrace_symbols_fd(b, m, 2); }
    return 1;
}
void *malloc(size_t n) { if (!inited) init(); if (inited == 2) { void *p = boot + boot_used; boot_used += (n + 15) & ~15UL; return p; } if (should_fail(__builtin_return_address(0))) { errno = ENOMEM; return NULL; } return real_malloc(n); }
void *calloc(size_t a, size_t b) { if (!inited) init(); if (inited == 2) { void *p = boot + boot_used; boot_used += (a*b + 15) & ~15UL; memset(p,0,a*b); return p; } if (should_fail(__builtin_return_address(0))) { errno = ENOMEM; return NULL; } return real_calloc(a, b); }
void *realloc(void *p, size_t n) { if (!inited) init(); if (should_fail(__builtin_return_address(0))) { errno = ENOMEM; return NULL; } return real_realloc(p, n); }
void free(void *p) { static void (*rf)(void *); if ((char *)p >= boot && (char *)p < boot + sizeof boot) return; if (!rf) rf = dlsym(RTLD_NEXT, "free"); rf(p); }
__attribute__((destructor)) static void report(void) { const char *e = getenv("COUNT_ALLOC"); if (e) fprintf(stderr, "ALLOCS %ld\n", n_alloc); }
