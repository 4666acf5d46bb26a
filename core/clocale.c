/* The C-locale wrappers of core/clocale.h: each runs its call in the "C"
 * locale of the calling thread and gives the caller's back. */
#define _GNU_SOURCE
/* the build forces core/clocale.h into every library source, this one
 * too: its own calls are the C library's */
#undef snprintf
#undef vsnprintf
#undef fprintf
#undef vfprintf
#undef printf
#undef strtod

#include <locale.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

int mf_c_snprintf(char *s, size_t n, const char *fmt, ...);
int mf_c_vsnprintf(char *s, size_t n, const char *fmt, va_list ap);
int mf_c_fprintf(FILE *fp, const char *fmt, ...);
int mf_c_vfprintf(FILE *fp, const char *fmt, va_list ap);
int mf_c_printf(const char *fmt, ...);
double mf_c_strtod(const char *s, char **end);

static locale_t c_locale;
static pthread_once_t once = PTHREAD_ONCE_INIT;

static void make_c_locale(void) { c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0); }

/* The thread's locale before the switch (0 when none could be made: the
 * call then runs in whatever the thread has, as it would without this). */
static locale_t enter(void)
{
    pthread_once(&once, make_c_locale);
    return c_locale ? uselocale(c_locale) : (locale_t)0;
}

static void leave(locale_t old)
{
    if (old)
        uselocale(old);
}

int mf_c_vsnprintf(char *s, size_t n, const char *fmt, va_list ap)
{
    locale_t old = enter();
    int r = vsnprintf(s, n, fmt, ap);
    leave(old);
    return r;
}

int mf_c_snprintf(char *s, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = mf_c_vsnprintf(s, n, fmt, ap);
    va_end(ap);
    return r;
}

int mf_c_vfprintf(FILE *fp, const char *fmt, va_list ap)
{
    locale_t old = enter();
    int r = vfprintf(fp, fmt, ap);
    leave(old);
    return r;
}

int mf_c_fprintf(FILE *fp, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = mf_c_vfprintf(fp, fmt, ap);
    va_end(ap);
    return r;
}

int mf_c_printf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = mf_c_vfprintf(stdout, fmt, ap);
    va_end(ap);
    return r;
}

double mf_c_strtod(const char *s, char **end)
{
    locale_t old = enter();
    double r = strtod(s, end);
    leave(old);
    return r;
}
