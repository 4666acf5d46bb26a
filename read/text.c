/* Decoding an export to UTF-8 lines.
 *
 * Instruments write UTF-16LE with a BOM (TA Universal Analysis, Setaram
 * Calisto), UTF-8, or an 8-bit Windows code page (Latin-1/CP1252: the degree
 * sign 0xB0, German umlauts).  NETZSCH Proteus writes its degree sign as
 * 0x9B (the CP437 cent sign; '›' in CP1252): in 8-bit text that byte is read
 * as '°', the one meaning it has in these files.  Text that is valid UTF-8
 * (including an already mangled U+FFFD) is kept as it is.  Lines end in LF,
 * CRLF or a bare CR (old Mac exports, mixed in some files); each counts as
 * one line so that messages name the line an editor shows.
 */
#include "internal.h"
#include "matfit/bigalloc.h"

#include <assert.h>
#include <errno.h>
#include <iconv.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* CP1252's 0x80-0x9F as Unicode; 0 where undefined (then U+FFFD), and
 * 0x9B as the degree sign (NETZSCH, see above). */
static const uint16_t cp1252_hi[32] = {
    0x20AC, 0, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021,
    0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0, 0x017D, 0,
    0, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014,
    0x02DC, 0x2122, 0x0161, 0x00B0, 0x0153, 0, 0x017E, 0x0178};

static size_t put_utf8(char *o, uint32_t c)
{
    if (c < 0x80) {
        o[0] = (char)c;
        return 1;
    }
    if (c < 0x800) {
        o[0] = (char)(0xC0 | (c >> 6));
        o[1] = (char)(0x80 | (c & 0x3F));
        return 2;
    }
    if (c < 0x10000) {
        o[0] = (char)(0xE0 | (c >> 12));
        o[1] = (char)(0x80 | ((c >> 6) & 0x3F));
        o[2] = (char)(0x80 | (c & 0x3F));
        return 3;
    }
    o[0] = (char)(0xF0 | (c >> 18));
    o[1] = (char)(0x80 | ((c >> 12) & 0x3F));
    o[2] = (char)(0x80 | ((c >> 6) & 0x3F));
    o[3] = (char)(0x80 | (c & 0x3F));
    return 4;
}

static int valid_utf8(const unsigned char *s, size_t n)
{
    size_t i = 0;
    /* ASCII, eight bytes at a time: most files are, and are read on every
     * command (the byte loop below starts at the first byte over 0x7F) */
    while (i + 8 <= n) {
        uint64_t w;
        memcpy(&w, s + i, 8);
        if (w & UINT64_C(0x8080808080808080))
            break;
        i += 8;
    }
    while (i < n) {
        unsigned char c = s[i];
        size_t k;
        if (c < 0x80) {
            i++;
            continue;
        }
        if ((c & 0xE0) == 0xC0 && c >= 0xC2)
            k = 1;
        else if ((c & 0xF0) == 0xE0)
            k = 2;
        else if ((c & 0xF8) == 0xF0 && c <= 0xF4)
            k = 3;
        else
            return 0;
        if (i + k >= n)
            return 0;
        for (size_t j = 1; j <= k; j++)
            if ((s[i + j] & 0xC0) != 0x80)
                return 0;
        i += k + 1;
    }
    return 1;
}

/* UTF-16 (le: little-endian) to UTF-8; unpaired surrogates become U+FFFD. */
static char *from_utf16(const unsigned char *s, size_t n, int le, size_t *olen)
{
    char *o = malloc(n / 2 * 3 + 4), *p = o;
    if (!o)
        return NULL;
    for (size_t i = 0; i + 1 < n; i += 2) {
        uint32_t c = le ? (uint32_t)(s[i] | s[i + 1] << 8)
                        : (uint32_t)(s[i] << 8 | s[i + 1]);
        if (c >= 0xD800 && c < 0xDC00 && i + 3 < n) {
            uint32_t d = le ? (uint32_t)(s[i + 2] | s[i + 3] << 8)
                            : (uint32_t)(s[i + 2] << 8 | s[i + 3]);
            if (d >= 0xDC00 && d < 0xE000) {
                c = 0x10000 + ((c - 0xD800) << 10) + (d - 0xDC00);
                i += 2;
            } else {
                c = 0xFFFD;
            }
        } else if (c >= 0xD800 && c < 0xE000) {
            c = 0xFFFD;
        }
        p += put_utf8(p, c);
    }
    *olen = (size_t)(p - o);
    return o;
}

int mf_text_is_utf8(const char *s, size_t n)
{
    return valid_utf8((const unsigned char *)s, n);
}

/* DOS-era exports (TA Universal Analysis under CP437) write the degree
 * sign as 0xF8 and µ as 0xE6: in a file with no Latin-1 degree sign (0xB0)
 * where 0xF8 stands before C, F or K, those two bytes are read as CP437. */
static int cp437_signs(const unsigned char *s, size_t n)
{
    int f8 = 0;
    for (size_t i = 0; i < n; i++) {
        if (s[i] == 0xB0)
            return 0;
        if (s[i] == 0xF8 && i + 1 < n && (s[i + 1] == 'C' || s[i + 1] == 'F' || s[i + 1] == 'K'))
            f8 = 1;
    }
    return f8;
}

static char *from_cp1252(const unsigned char *s, size_t n, size_t *olen)
{
    char *o = malloc(n * 3 + 1), *p = o;
    if (!o)
        return NULL;
    int dos = cp437_signs(s, n);
    for (size_t i = 0; i < n; i++) {
        uint32_t c = s[i];
        if (c >= 0x80 && c < 0xA0)
            c = cp1252_hi[c - 0x80] ? cp1252_hi[c - 0x80] : 0xFFFD;
        else if (dos && c == 0xF8)
            c = 0x00B0;
        else if (dos && c == 0xE6)
            c = 0x00B5;
        p += put_utf8(p, c);
    }
    *olen = (size_t)(p - o);
    return o;
}

void mf_text_free(struct mf_text *t)
{
    free(t->own);
    free(t->line);
    free(t->len);
    memset(t, 0, sizeof *t);
}

/* The one choice of encoding: UTF-16 by its byte-order mark (converted),
 * UTF-8 as it is (*out NULL, *skip its BOM), NUL bytes without a BOM
 * (*out NULL, *nul set), else 8-bit CP1252/CP437 (converted).  MF_OK or
 * MF_ENOMEM. */
static int convert(const unsigned char *b, size_t len, char **out, size_t *n,
                   size_t *skip, const char **enc, int *nul)
{
    *out = NULL;
    *n = *skip = 0;
    *nul = 0;
    if (len >= 2 && ((b[0] == 0xFF && b[1] == 0xFE) || (b[0] == 0xFE && b[1] == 0xFF))) {
        int le = b[0] == 0xFF;
        *enc = le ? "UTF-16LE" : "UTF-16BE";
        /* UTF-16 comes in whole two-byte units: an odd count is a file
         * that lost a byte, and every character after the loss decodes as
         * another (the rows turn to CJK and the table silently ends) */
        if ((len - 2) % 2)
            return MF_EINPUT;
        *out = from_utf16(b + 2, len - 2, le, n);
        return *out ? MF_OK : MF_ENOMEM;
    }
    *skip = len >= 3 && b[0] == 0xEF && b[1] == 0xBB && b[2] == 0xBF ? 3 : 0;
    *enc = "UTF-8";
    if (memchr(b, '\0', len)) {
        *nul = 1;
        return MF_OK;
    }
    if (valid_utf8(b + *skip, len - *skip))
        return MF_OK;
    *skip = 0;
    *enc = cp437_signs(b, len) ? "CP437 (DOS degree and micro signs)" : "Latin-1/CP1252";
    *out = from_cp1252(b, len, n);
    return *out ? MF_OK : MF_ENOMEM;
}

/* mf_text_decode and mf_text_decode_scratch.
 * Inputs:  name for messages; bytes, len the file; scratch NULL, or bytes
 *          itself, writable with a NUL's room after len (cut into lines in
 *          place when it needs no conversion)
 * Outputs: *t the lines (mf_text_free)
 * Returns: MF_OK, MF_EINPUT (NUL bytes, damaged UTF-16), MF_ENOMEM. */
static int decode(const char *name, const char *bytes, size_t len, char *scratch,
                  struct mf_text *t, mf_error *err)
{
    memset(t, 0, sizeof *t);
    const unsigned char *b = (const unsigned char *)bytes;
    size_t n, skip;
    char *d;
    int nul;
    int crc = convert(b, len, &d, &n, &skip, &t->encoding, &nul);
    if (crc == MF_EINPUT)
        return mf_text_damaged(name, len, err);
    if (crc != MF_OK)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    if (nul)
        return mf_fail(err, MF_EINPUT,
                       "%s: the file holds NUL bytes and no UTF-16 byte-order "
                       "mark; expected text (a binary instrument file must "
                       "be exported as text first)",
                       name);

    if (d) {
        t->own = d; /* the conversion's */
    } else if (scratch) { /* UTF-8 already, in the caller's scratch: cut in place */
        n = len - skip;
        d = scratch + skip;
    } else { /* UTF-8 already: a copy to cut into lines */
        n = len - skip;
        d = t->own = mf_big_realloc(NULL, n + 1);
        if (!d)
            return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
        memcpy(d, b + skip, n);
    }
    d[n] = '\0';
    t->buf = d;
    /* the lines counted first (an LF, or a CR not before one, ends each),
     * so that their index is allocated once */
    size_t cap = 1;
    for (const char *q = d; (q = memchr(q, '\n', (size_t)(d + n - q))); q++)
        cap++;
    for (const char *q = d; (q = memchr(q, '\r', (size_t)(d + n - q))); q++)
        cap += q + 1 < d + n && q[1] != '\n';
    t->line = mf_big_realloc(NULL, cap * sizeof *t->line);
    t->len = mf_big_realloc(NULL, cap * sizeof *t->len);
    if (!t->line || !t->len)
        goto nomem;
    size_t i = 0;
    while (i < n) {
        size_t a = i;
        /* the line's end: the first LF, or a CR before it */
        const char *lf = memchr(d + i, '\n', n - i);
        size_t e = lf ? (size_t)(lf - d) : n;
        const char *cr = memchr(d + i, '\r', e - i);
        i = cr ? (size_t)(cr - d) : e;
        assert(t->nlines < cap);
        t->line[t->nlines] = d + a;
        t->len[t->nlines] = i - a;
        t->nlines++;
        if (i < n && d[i] == '\r' && i + 1 < n && d[i + 1] == '\n')
            d[i++] = '\0';
        if (i < n)
            d[i++] = '\0';
    }
    for (size_t k = 0; k < t->nlines; k++)
        if (memchr(t->line[k], '\0', t->len[k])) {
            mf_text_free(t);
            return mf_fail(err, MF_EINPUT, "%s:%zu: line holds a NUL character",
                           name, k + 1);
        }
    return MF_OK;
nomem:
    mf_text_free(t);
    return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
}

int mf_text_decode(const char *name, const char *bytes, size_t len,
                   struct mf_text *t, mf_error *err)
{
    return decode(name, bytes, len, NULL, t, err);
}

int mf_text_decode_scratch(const char *name, char *bytes, size_t len, struct mf_text *t,
                           mf_error *err)
{
    return decode(name, bytes, len, bytes, t, err);
}

int mf_text_damaged(const char *name, size_t len, mf_error *err)
{
    return mf_fail(err, MF_EINPUT, "%s: UTF-16 text of an odd number of bytes (%zu): a byte "
                   "is missing, the file is damaged; expected whole two-byte characters "
                   "(export it again)", name, len);
}

int mf_text_to_utf8(const char *bytes, size_t len, char **out, size_t *olen,
                    const char **encoding)
{
    *out = NULL; /* on any failure too */
    size_t skip;
    int nul;
    return convert((const unsigned char *)bytes, len, out, olen, &skip, encoding, &nul);
}

int mf_text_iconv(const char *name, const char *bytes, size_t len, const char *encoding,
                  char **out, size_t *olen, mf_error *err)
{
    *out = NULL;
    iconv_t cd = iconv_open("UTF-8", encoding);
    if (cd == (iconv_t)-1)
        return mf_fail(err, MF_EINPUT, "%s: --encoding %s: not an encoding this system "
                       "converts (iconv's names: GBK, SHIFT_JIS, CP1252, ISO-8859-1, "
                       "UTF-16LE, ...)", name, encoding);
    /* a character is at most four bytes of UTF-8 per input byte */
    size_t cap = 4 * len + 1;
    char *buf = malloc(cap);
    if (!buf) {
        iconv_close(cd);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    }
    char *in = (char *)bytes, *o = buf;
    size_t inleft = len, outleft = cap - 1;
    int rc = MF_OK;
    if (iconv(cd, &in, &inleft, &o, &outleft) == (size_t)-1) {
        /* the line of the first byte the encoding does not hold */
        size_t at = (size_t)(in - bytes);
        long line = 1;
        for (size_t k = 0; k < at; k++)
            line += bytes[k] == '\n';
        rc = mf_fail(err, MF_EINPUT, "%s:%ld: byte 0x%02X is not %s (%s); expected text in "
                     "the encoding --encoding names", name, line,
                     at < len ? (unsigned char)bytes[at] : 0, encoding,
                     errno == EINVAL ? "a character cut at the end" : "an invalid sequence");
    }
    iconv_close(cd);
    if (rc != MF_OK) {
        free(buf);
        return rc;
    }
    *o = '\0';
    *out = buf;
    *olen = (size_t)(o - buf);
    return MF_OK;
}
