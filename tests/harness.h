/* Shared test helpers: cmocka, the shared/ folder, tolerances. */
#ifndef MATFIT_TEST_HARNESS_H
#define MATFIT_TEST_HARNESS_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ../shared/ beside the checkout; MATFIT_SHARED overrides. */
static inline const char *mf_test_shared(void)
{
    const char *e = getenv("MATFIT_SHARED");
    return e ? e : "../shared";
}

static inline int mf_test_have_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* Skips (loudly) only where the external folder is absent. */
#define MF_REQUIRE_EXTERNAL(dir)                                               \
    do {                                                                       \
        if (!mf_test_have_dir(dir)) {                                          \
            fprintf(stderr, "SKIPPED: %s is absent (CI always has it)\n",     \
                    dir);                                                      \
            skip();                                                            \
        }                                                                      \
    } while (0)

#define assert_close_rel(a, b, rel)                                            \
    do {                                                                       \
        double a_ = (a), b_ = (b);                                             \
        if (!(fabs(a_ - b_) <= (rel) * fabs(b_))) {                            \
            print_error("%s = %.10g, expected %.10g within %g relative\n", #a, \
                        a_, b_, (double)(rel));                                \
            fail();                                                            \
        }                                                                      \
    } while (0)

#define assert_close_abs(a, b, tol)                                            \
    do {                                                                       \
        double a_ = (a), b_ = (b);                                             \
        if (!(fabs(a_ - b_) <= (tol))) {                                       \
            print_error("%s = %.10g, expected %.10g within %g\n", #a, a_, b_,  \
                        (double)(tol));                                        \
            fail();                                                            \
        }                                                                      \
    } while (0)

#endif
