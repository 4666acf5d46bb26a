/* Decimal numbers as the reader takes them: [+-]digits[.digits][(e|E)[+-]digits]
 * (at least one digit before the exponent), '.' as the decimal mark, in
 * the C locale whatever the host's LC_NUMERIC says, converted to the double
 * strtod rounds to (IEEE 754 round-to-nearest-even).
 *
 * Most recorded numbers are short ("25.0001", "-1.662282"): their
 * significand m fits 53 bits and their power of ten p lies in [-22, 22], so
 * m and 10^|p| are both exact doubles and one IEEE multiplication or
 * division rounds correctly (Clinger, "How to read floating point numbers
 * accurately", PLDI 1990, the "fast path").  A significand short enough
 * that m * 10^(p - 22) is still an exact integer below 2^53 takes the
 * fast path too (the extended form).  Everything else - 17 or more
 * significant digits, subnormals, exponents past 22 - goes to strtod,
 * which is exact (and in the C locale: core/clocale.h makes every library
 * source's strtod the C locale's).  The fast path is where the reader
 * spends its time; the slow one is where exactness is hard, and glibc's
 * is proven.
 */
#include "internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* strtod of [s, s + n) (the text is well formed).
 * Returns: the value; 0 with *ok 0 when no memory was to be had for a copy
 * of a text longer than the stack buffer. */
static double slow(const char *s, size_t n, int *ok)
{
    char small[80], *b = n < sizeof small ? small : malloc(n + 1);
    *ok = b != NULL;
    if (!b)
        return 0;
    memcpy(b, s, n);
    b[n] = '\0';
    double v = strtod(b, NULL);
    if (b != small)
        free(b);
    return v;
}

static int digit(char c) { return (unsigned)(c - '0') < 10u; }

const char *mf_number_scan(const char *s, const char *end, double *out)
{
    static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char *p = s;
    int neg = 0, exact = 1;
    uint64_t m = 0;
    long e10 = 0;
    size_t digits = 0;
    if (p < end && (*p == '+' || *p == '-'))
        neg = *p++ == '-';
    /* the significand's digits; m stays exact while below 2^53 / 10 */
    for (; p < end && digit(*p); p++, digits++) {
        if (m > (UINT64_C(1) << 53) / 10)
            exact = 0;
        m = m * 10 + (uint64_t)(*p - '0');
    }
    if (p < end && *p == '.')
        for (p++; p < end && digit(*p); p++, digits++, e10--) {
            if (m > (UINT64_C(1) << 53) / 10)
                exact = 0;
            m = m * 10 + (uint64_t)(*p - '0');
        }
    if (digits == 0)
        return NULL;
    if (p < end && (*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        int eneg = 0;
        long ex = 0;
        if (q < end && (*q == '+' || *q == '-'))
            eneg = *q++ == '-';
        if (q >= end || !digit(*q))
            return NULL; /* "1e", "1e+": not a number (strtod would stop before the e) */
        for (; q < end && digit(*q); q++)
            if (ex < 100000) /* past any double's range either way */
                ex = ex * 10 + (*q - '0');
        e10 += eneg ? -ex : ex;
        p = q;
    }
    if (exact && m <= (UINT64_C(1) << 53)) {
        double v = (double)m;
        if (m == 0 || (e10 >= -22 && e10 <= 22)) {
            if (m != 0)
                v = e10 < 0 ? v / p10[-e10] : v * p10[e10];
            *out = neg ? -v : v;
            return p;
        }
        /* 10^e10 = 10^(e10 - 22) * 10^22: the first factor taken into m
         * while m stays an exact integer under 2^53 */
        if (e10 > 22 && e10 <= 22 + 15) {
            uint64_t mm = m;
            long k = e10 - 22;
            for (; k > 0 && mm <= ((UINT64_C(1) << 53) / 10); k--)
                mm *= 10;
            if (k == 0) {
                v = (double)mm * 1e22;
                *out = neg ? -v : v;
                return p;
            }
        }
    }
    int ok;
    double v = slow(s, (size_t)(p - s), &ok);
    if (!ok)
        return NULL;
    *out = v;
    return p;
}

/* A blank as isspace in the C locale, without the locale's table. */
static int blank(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

int mf_number_parse(const char *s, size_t len, double *out)
{
    while (len && blank(*s)) {
        s++;
        len--;
    }
    while (len && blank(s[len - 1]))
        len--;
    double v;
    if (len == 0 || mf_number_scan(s, s + len, &v) != s + len)
        return -1;
    if (!isfinite(v))
        return -2;
    *out = v;
    return 0;
}

int mf_number_parse_dec(const char *s, size_t len, char dec, double *out)
{
    if (dec != ',')
        return mf_number_parse(s, len, out);
    char small[80], *b = len < sizeof small ? small : malloc(len + 1);
    if (!b)
        return -1;
    int rc = 0;
    for (size_t i = 0; i < len && rc == 0; i++) {
        if (s[i] == '.')
            rc = -1; /* a point where the comma is the decimal mark */
        b[i] = s[i] == ',' ? '.' : s[i];
    }
    if (rc == 0)
        rc = mf_number_parse(b, len, out);
    if (b != small)
        free(b);
    return rc;
}
