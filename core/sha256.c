/* SHA-256 as FIPS 180-4 specifies it (section 6.2). */
#include "matfit/sha256.h"

#include <errno.h>
#include <stdio.h>
#include <stdatomic.h>
#include <string.h>

static const uint32_t K[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1,
    0x923f82a4, 0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3,
    0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
    0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147,
    0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
    0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
    0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208,
    0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

#define ROR(x, n) (((x) >> (n)) | ((x) << (32 - (n))))

static void block_portable(uint32_t *hs, const unsigned char *p)
{
    uint32_t w[64];
    for (int t = 0; t < 16; t++)
        w[t] = (uint32_t)p[4 * t] << 24 | (uint32_t)p[4 * t + 1] << 16 |
               (uint32_t)p[4 * t + 2] << 8 | (uint32_t)p[4 * t + 3];
    for (int t = 16; t < 64; t++) {
        uint32_t s0 = ROR(w[t - 15], 7) ^ ROR(w[t - 15], 18) ^ (w[t - 15] >> 3);
        uint32_t s1 = ROR(w[t - 2], 17) ^ ROR(w[t - 2], 19) ^ (w[t - 2] >> 10);
        w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    uint32_t a = hs[0], b = hs[1], c = hs[2], d = hs[3], e = hs[4],
             f = hs[5], g = hs[6], h = hs[7];
    for (int t = 0; t < 64; t++) {
        uint32_t S1 = ROR(e, 6) ^ ROR(e, 11) ^ ROR(e, 25);
        uint32_t ch = (e & f) ^ (~e & g);
        uint32_t t1 = h + S1 + ch + K[t] + w[t];
        uint32_t S0 = ROR(a, 2) ^ ROR(a, 13) ^ ROR(a, 22);
        uint32_t mj = (a & b) ^ (a & c) ^ (b & c);
        uint32_t t2 = S0 + mj;
        h = g;
        g = f;
        f = e;
        e = d + t1;
        d = c;
        c = b;
        b = a;
        a = t1 + t2;
    }
    hs[0] += a;
    hs[1] += b;
    hs[2] += c;
    hs[3] += d;
    hs[4] += e;
    hs[5] += f;
    hs[6] += g;
    hs[7] += h;
}

/* The same compression with the x86 SHA extensions (Intel's SHA-NI: two
 * rounds per sha256rnds2, the schedule by sha256msg1/msg2), where the
 * processor has them: the provenance hash of every raw file is on the
 * batch's critical path, and this is several times faster.  The state is
 * held as the (ABEF, CDGH) pair the instructions use. */
#if defined(__x86_64__) && defined(__GNUC__)
#include <cpuid.h>
#include <immintrin.h>
#define HAVE_SHA_NI 1

__attribute__((target("sha,sse4.1"))) static void
blocks_shani(uint32_t *hs, const unsigned char *p, size_t nblocks)
{
    const __m128i MASK = _mm_set_epi64x(0x0c0d0e0f08090a0bULL, 0x0405060700010203ULL);
    __m128i tmp = _mm_loadu_si128((const __m128i *)&hs[0]);  /* DCBA */
    __m128i st1 = _mm_loadu_si128((const __m128i *)&hs[4]);  /* HGFE */
    tmp = _mm_shuffle_epi32(tmp, 0xB1);                      /* CDAB */
    st1 = _mm_shuffle_epi32(st1, 0x1B);                      /* EFGH */
    __m128i st0 = _mm_alignr_epi8(tmp, st1, 8);              /* ABEF */
    st1 = _mm_blend_epi16(st1, tmp, 0xF0);                   /* CDGH */
    for (; nblocks; nblocks--, p += 64) {
        __m128i save0 = st0, save1 = st1, w[4], m;
        for (int g = 0; g < 16; g++) {
            if (g < 4)
                w[g] = _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(p + 16 * g)), MASK);
            m = _mm_add_epi32(w[g & 3], _mm_loadu_si128((const __m128i *)&K[4 * g]));
            st1 = _mm_sha256rnds2_epu32(st1, st0, m);
            if (g >= 3 && g <= 14) {
                /* the schedule four words ahead */
                __m128i t = _mm_alignr_epi8(w[g & 3], w[(g + 3) & 3], 4);
                w[(g + 1) & 3] = _mm_sha256msg2_epu32(_mm_add_epi32(w[(g + 1) & 3], t),
                                                     w[g & 3]);
            }
            m = _mm_shuffle_epi32(m, 0x0E);
            st0 = _mm_sha256rnds2_epu32(st0, st1, m);
            if (g >= 1 && g <= 12)
                w[(g + 3) & 3] = _mm_sha256msg1_epu32(w[(g + 3) & 3], w[g & 3]);
        }
        st0 = _mm_add_epi32(st0, save0);
        st1 = _mm_add_epi32(st1, save1);
    }
    tmp = _mm_shuffle_epi32(st0, 0x1B);                      /* FEBA */
    st1 = _mm_shuffle_epi32(st1, 0xB1);                      /* DCHG */
    st0 = _mm_blend_epi16(tmp, st1, 0xF0);                   /* DCBA */
    st1 = _mm_alignr_epi8(st1, tmp, 8);                      /* HGFE */
    _mm_storeu_si128((__m128i *)&hs[0], st0);
    _mm_storeu_si128((__m128i *)&hs[4], st1);
}

static int cpu_has_sha(void)
{
    unsigned a, b, c, d;
    if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & bit_SSE4_1) || !(c & bit_SSSE3))
        return 0;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d))
        return 0;
    return (b >> 29) & 1; /* CPUID.(EAX=7,ECX=0):EBX.SHA[bit 29] */
}
#endif

/* −1: not yet probed; 0: portable; 1: SHA-NI.  Read and probed by the
 * batch's two threads at once: an atomic int (every thread that probes
 * finds the same answer, so a race between probes is harmless, but the
 * accesses themselves must not be a data race). */
static _Atomic int use_hw = -1;

int mf_sha256_set_hw(int on)
{
#ifdef HAVE_SHA_NI
    int cur = atomic_load(&use_hw);
    int was = cur < 0 ? cpu_has_sha() : cur;
    atomic_store(&use_hw, on && cpu_has_sha());
    return was;
#else
    (void)on;
    atomic_store(&use_hw, 0);
    return 0;
#endif
}

static void blocks(uint32_t *hs, const unsigned char *p, size_t nblocks)
{
#ifdef HAVE_SHA_NI
    int hw = atomic_load_explicit(&use_hw, memory_order_relaxed);
    if (hw < 0) {
        hw = cpu_has_sha();
        atomic_store_explicit(&use_hw, hw, memory_order_relaxed);
    }
    if (hw) {
        blocks_shani(hs, p, nblocks);
        return;
    }
#endif
    for (; nblocks; nblocks--, p += 64)
        block_portable(hs, p);
}

void mf_sha256_init(mf_sha256 *s)
{
    static const uint32_t h0[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372,
                                   0xa54ff53a, 0x510e527f, 0x9b05688c,
                                   0x1f83d9ab, 0x5be0cd19};
    memcpy(s->h, h0, sizeof h0);
    s->len = 0;
    s->nbuf = 0;
}

void mf_sha256_update(mf_sha256 *s, const void *data, size_t n)
{
    const unsigned char *p = data;
    s->len += n;
    if (s->nbuf) {
        size_t take = 64 - s->nbuf < n ? 64 - s->nbuf : n;
        memcpy(s->buf + s->nbuf, p, take);
        s->nbuf += take;
        p += take;
        n -= take;
        if (s->nbuf < 64)
            return;
        blocks(s->h, s->buf, 1);
        s->nbuf = 0;
    }
    /* whole blocks straight from the input */
    if (n >= 64) {
        blocks(s->h, p, n / 64);
        p += n / 64 * 64;
        n %= 64;
    }
    memcpy(s->buf, p, n);
    s->nbuf = n;
}

void mf_sha256_final(mf_sha256 *s, char hex[65])
{
    uint64_t bits = s->len * 8;
    unsigned char pad = 0x80;
    mf_sha256_update(s, &pad, 1);
    unsigned char zero = 0;
    while (s->nbuf != 56)
        mf_sha256_update(s, &zero, 1);
    unsigned char lenb[8];
    for (int i = 0; i < 8; i++)
        lenb[i] = (unsigned char)(bits >> (56 - 8 * i));
    mf_sha256_update(s, lenb, 8);
    static const char dig[] = "0123456789abcdef";
    for (int i = 0; i < 8; i++)
        for (int b = 0; b < 4; b++) {
            unsigned v = (s->h[i] >> (24 - 8 * b)) & 0xff;
            hex[8 * i + 2 * b] = dig[v >> 4];
            hex[8 * i + 2 * b + 1] = dig[v & 15];
        }
    hex[64] = '\0';
}

int mf_sha256_file(const char *path, char hex[65], mf_error *err)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return mf_fail(err, MF_EIO, "%s: cannot open: %s", path,
                       strerror(errno));
    mf_sha256 s;
    mf_sha256_init(&s);
    unsigned char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0)
        mf_sha256_update(&s, buf, n);
    int bad = ferror(fp);
    fclose(fp);
    if (bad)
        return mf_fail(err, MF_EIO, "%s: read error", path);
    mf_sha256_final(&s, hex);
    return MF_OK;
}
