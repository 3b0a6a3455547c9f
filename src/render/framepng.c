/* framepng.c — see framepng.h (why an own PNG writer: ISA-L's igzip compresses our frames
 * two to five times faster than libdeflate level 1, itself twice as fast as zlib, and libpng
 * can only use zlib; measurements there).
 *
 * A PNG file is the 8-byte signature followed by chunks, each
 *     length (4 bytes, big-endian, of the data only) | type (4 ASCII) | data | CRC-32 of type+data
 * and we write exactly three: IHDR (width, height, bit depth 8, colour type 2 = RGB,
 * compression 0, filter method 0, interlace 0), one IDAT holding the zlib stream of the
 * filtered rows and an empty IEND. Every row is filtered with Sub (filter type 1):
 *     Sub(x) = Raw(x) - Raw(x - 3)   (mod 256; Raw(x - 3) = 0 for the row's first pixel),
 * byte by byte, so each colour channel is predicted by the same channel of the pixel to the
 * left. The rows are filtered FRAMEPNG_CHUNK_ROWS at a time into a small buffer and fed to one
 * stateful igzip stream (its history carries over between chunks, so matches reach back into
 * earlier rows), which writes the zlib header and the Adler-32 of the filtered rows itself.
 */
#include "render/framepng.h"

#include <isa-l/crc.h>
#include <isa-l/igzip_lib.h>

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "base/mem.h"

#define FRAMEPNG_MAX_DIM 8192
#define FRAMEPNG_LEVEL 1          /* igzip level: 0 fastest (static codes) .. 3 smallest */
#define FRAMEPNG_LEVEL_BUF ISAL_DEF_LVL1_DEFAULT  /* igzip's working memory for level 1 */
#define FRAMEPNG_CHUNK_ROWS 16    /* rows filtered and compressed at a time (61 kB at 1280 wide) */
#define FRAMEPNG_SLACK 64         /* zeroed bytes after the chunk (should igzip read past its input) */
#define FRAMEPNG_HEAD 41          /* signature 8 + IHDR chunk 25 + IDAT length and type 8 */
#define FRAMEPNG_TAIL 16          /* IDAT CRC 4 + IEND chunk 12 */

struct framepng {
    int max_w, max_h;
    struct isal_zstream *z;  /* the compression stream, reset for every frame */
    unsigned char *level_buf;  /* its FRAMEPNG_LEVEL_BUF bytes of hash tables and tokens */
    unsigned char *chunk;  /* FRAMEPNG_CHUNK_ROWS Sub-filtered rows (+ FRAMEPNG_SLACK) */
    unsigned char *raw;    /* framepng_write's rows: max_h * (1 + 3 max_w) bytes (NULL: rows only) */
    unsigned char *out;    /* the whole file */
    size_t out_cap;
    long last_bytes;
};

static void put_u32(unsigned char *p, uint32_t v) {
    p[0] = (unsigned char)(v >> 24); p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8); p[3] = (unsigned char)v;
}

/* CRC-32 of a chunk's type and data (n bytes from p, the type first), written after them. */
static void put_crc(unsigned char *p, size_t n) {
    put_u32(p + n, crc32_gzip_refl(0, p, n));   /* ISA-L's CRC-32 (IEEE, reflected, as PNG's) */
}

/* Largest zlib stream of n input bytes: igzip falls back to stored blocks (5 bytes of header
 * per at most 65,535 bytes) when its codes would be longer; a generous n/64 + 1 KiB more covers
 * that, the zlib header and Adler-32, and any partial block (untouched pages cost no memory). */
static size_t framepng_zlib_bound(size_t n) { return n + n / 64 + 1024; }

/* An encoder; with_rows: also a buffer for framepng_write's rows. */
static framepng *framepng_new(int max_w, int max_h, int with_rows, error *e) {
    if (max_w < 1 || max_h < 1 || max_w > FRAMEPNG_MAX_DIM || max_h > FRAMEPNG_MAX_DIM) {
        error_set(e, EXIT_BAD_INPUT, "frame PNG: %dx%d: expected sizes in [1, %d]", max_w, max_h, FRAMEPNG_MAX_DIM);
        return NULL;
    }
    framepng *p = mem_calloc(1, sizeof *p);
    size_t raw = framepng_rows_size(max_w, max_h);
    if (p) {
        p->max_w = max_w;
        p->max_h = max_h;
        p->z = mem_calloc(1, sizeof *p->z);
        p->level_buf = mem_alloc(FRAMEPNG_LEVEL_BUF);
        p->chunk = mem_calloc(1, framepng_rows_size(max_w, FRAMEPNG_CHUNK_ROWS) + FRAMEPNG_SLACK);
        p->raw = with_rows ? mem_alloc(raw) : NULL;
        p->out_cap = FRAMEPNG_HEAD + framepng_zlib_bound(raw) + FRAMEPNG_TAIL;
        p->out = mem_alloc(p->out_cap);
    }
    if (!p || !p->z || !p->level_buf || !p->chunk || (with_rows && !p->raw) || !p->out) {
        framepng_free(p);
        error_set(e, EXIT_INTERNAL, "frame PNG: out of memory for %dx%d frames", max_w, max_h);
        return NULL;
    }
    return p;
}

framepng *framepng_create(int max_w, int max_h, error *e) { return framepng_new(max_w, max_h, 1, e); }
framepng *framepng_create_rows(int max_w, int max_h, error *e) { return framepng_new(max_w, max_h, 0, e); }

void framepng_free(framepng *p) {
    if (!p) return;
    mem_free(p->z);
    mem_free(p->level_buf);
    mem_free(p->chunk);
    mem_free(p->raw);
    mem_free(p->out);
    mem_free(p);
}

long framepng_last_bytes(const framepng *p) { return p->last_bytes; }

size_t framepng_rows_size(int w, int h) { return (size_t)h * (1 + 3 * (size_t)w); }

/* RGBA to RGB, four pixels per step as 32-bit words on a little-endian machine: with pixel k
 * the word Rk | Gk << 8 | Bk << 16 | Ak << 24, the 12 output bytes are the words
 *     R0 G0 B0 R1 = p0 & 0xffffff | p1 << 24,   G1 B1 R2 G2 = p1 >> 8 & 0xffff | p2 << 16,
 *     B2 R3 G3 B3 = p2 >> 16 & 0xff | p3 << 8.
 * (A byte loop costs 3-5 ms per 1280x720 frame at -O2; this about 1 ms.) */
static void framepng_rgb_row(unsigned char *d, const unsigned char *s, int w) {
    int x = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    for (; x + 4 <= w; x += 4, s += 16, d += 12) {
        uint32_t p[4], o[3];
        memcpy(p, s, 16);
        o[0] = (p[0] & 0xffffffu) | p[1] << 24;
        o[1] = (p[1] >> 8 & 0xffffu) | p[2] << 16;
        o[2] = (p[2] >> 16 & 0xffu) | p[3] << 8;
        memcpy(d, o, 12);
    }
#endif
    for (; x < w; x++, s += 4, d += 3) {
        d[0] = s[0]; d[1] = s[1]; d[2] = s[2];
    }
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
/* The same with SSSE3, 16 pixels per step: PSHUFB packs the 12 colour bytes of each 4 pixels
 * (16 bytes in) to the low 12 bytes, and byte shifts join four such quarters into three 16-byte
 * words. About 0.5 ms per 1280x720 frame against 2 ms for the word loop (perf, make run's case:
 * the conversion was 5 % of the run's CPU, on the simulation thread). */
__attribute__((target("ssse3"))) static void framepng_rgb_row_ssse3(unsigned char *d, const unsigned char *s, int w) {
    const __m128i pick = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    int x = 0;
    for (; x + 16 <= w; x += 16, s += 64, d += 48) {
        __m128i a = _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)s), pick);
        __m128i b = _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(s + 16)), pick);
        __m128i c = _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(s + 32)), pick);
        __m128i q = _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(s + 48)), pick);
        _mm_storeu_si128((__m128i *)d, _mm_or_si128(a, _mm_slli_si128(b, 12)));
        _mm_storeu_si128((__m128i *)(d + 16), _mm_or_si128(_mm_srli_si128(b, 4), _mm_slli_si128(c, 8)));
        _mm_storeu_si128((__m128i *)(d + 32), _mm_or_si128(_mm_srli_si128(c, 8), _mm_slli_si128(q, 4)));
    }
    framepng_rgb_row(d, s, w - x);
}
#endif

void framepng_rows(unsigned char *dst, const unsigned char *rgba, int w, int h, size_t stride) {
#if defined(__x86_64__) && defined(__GNUC__)
    int simd = __builtin_cpu_supports("ssse3");
#endif
    for (int y = 0; y < h; y++) {
        *dst++ = 0;   /* filter type None */
#if defined(__x86_64__) && defined(__GNUC__)
        if (simd) framepng_rgb_row_ssse3(dst, rgba + (size_t)y * stride, w);
        else
#endif
            framepng_rgb_row(dst, rgba + (size_t)y * stride, w);
        dst += 3 * (size_t)w;
    }
}

/* Sub-filters the n colour bytes of one row (R G B per pixel, s) into d: the first pixel as it
 * is, then each byte minus the one 3 before it. d and s do not overlap. */
static void framepng_sub_row(unsigned char *restrict d, const unsigned char *restrict s, size_t n) {
    size_t i = n < 3 ? n : 3;
    memcpy(d, s, i);
#if defined(__SSE2__) && defined(__x86_64__) && defined(__GNUC__)
    for (; i + 16 <= n; i += 16) {
        __m128i a = _mm_loadu_si128((const __m128i *)(s + i));
        __m128i b = _mm_loadu_si128((const __m128i *)(s + i - 3));
        _mm_storeu_si128((__m128i *)(d + i), _mm_sub_epi8(a, b));
    }
#endif
    for (; i < n; i++) d[i] = (unsigned char)(s[i] - s[i - 3]);
}

/* Compresses the w x h prepared rows (filter byte 0, unfiltered) as Sub-filtered rows into one
 * zlib stream at dst (at most cap bytes); returns its size, 0 when it does not fit or igzip
 * fails (neither happens with framepng_zlib_bound's buffer). */
static size_t framepng_deflate(framepng *p, const unsigned char *rows, int w, int h,
                               unsigned char *dst, size_t cap) {
    struct isal_zstream *z = p->z;
    size_t row = 1 + 3 * (size_t)w;
    isal_deflate_init(z);
    z->level = FRAMEPNG_LEVEL;
    z->level_buf = p->level_buf;
    z->level_buf_size = FRAMEPNG_LEVEL_BUF;
    z->gzip_flag = IGZIP_ZLIB;
    z->next_out = dst;
    z->avail_out = (uint32_t)(cap < UINT32_MAX ? cap : UINT32_MAX);
    for (int y = 0; y < h; y += FRAMEPNG_CHUNK_ROWS) {
        int k = h - y < FRAMEPNG_CHUNK_ROWS ? h - y : FRAMEPNG_CHUNK_ROWS;
        unsigned char *d = p->chunk;
        for (int j = 0; j < k; j++, d += row) {
            d[0] = 1;   /* filter type Sub */
            framepng_sub_row(d + 1, rows + (size_t)(y + j) * row + 1, row - 1);
        }
        z->next_in = p->chunk;
        z->avail_in = (uint32_t)(d - p->chunk);
        z->end_of_stream = y + k == h;
        if (isal_deflate(z) != COMP_OK || z->avail_in != 0) return 0;
    }
    return z->internal_state.state == ZSTATE_END ? z->total_out : 0;
}

/* The whole file of the prepared rows into p->out; returns its size (0: compression failed,
 * cannot happen with the bound's buffer). */
static size_t framepng_encode(framepng *p, const unsigned char *rows, int w, int h) {
    static const unsigned char sig[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
    unsigned char *o = p->out;
    memcpy(o, sig, 8);
    put_u32(o + 8, 13);
    memcpy(o + 12, "IHDR", 4);
    put_u32(o + 16, (uint32_t)w);
    put_u32(o + 20, (uint32_t)h);
    o[24] = 8; o[25] = 2; o[26] = 0; o[27] = 0; o[28] = 0;
    put_crc(o + 12, 17);
    size_t n = framepng_deflate(p, rows, w, h, o + FRAMEPNG_HEAD, p->out_cap - FRAMEPNG_HEAD - FRAMEPNG_TAIL);
    if (n == 0) return 0;
    put_u32(o + 33, (uint32_t)n);
    memcpy(o + 37, "IDAT", 4);
    put_crc(o + 37, 4 + n);
    unsigned char *t = o + FRAMEPNG_HEAD + n + 4;
    put_u32(t, 0);
    memcpy(t + 4, "IEND", 4);
    put_crc(t + 4, 4);
    return FRAMEPNG_HEAD + n + FRAMEPNG_TAIL;
}

/* Writes n bytes to a fresh temporary file next to path and renames it into place. */
static int framepng_store(const char *path, const unsigned char *buf, size_t n, error *e) {
    static atomic_ulong counter;
    char tmp[4096 + 64];
    int len = snprintf(tmp, sizeof tmp, "%s.%ld.%lu.tmp", path, (long)getpid(), atomic_fetch_add(&counter, 1));
    if (len < 0 || (size_t)len >= sizeof tmp) return error_set(e, EXIT_IO, "%.200s...: path too long", path);
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) return error_set(e, EXIT_IO, "%s: cannot create file: %s", path, strerror(errno));
    int ok = 1;
    for (size_t done = 0; ok && done < n;) {
        ssize_t k = write(fd, buf + done, n - done);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) ok = error_set(e, EXIT_IO, "%s: writing failed: %s", path, strerror(k < 0 ? errno : EIO));
        else done += (size_t)k;
    }
    if (close(fd) != 0 && ok) ok = error_set(e, EXIT_IO, "%s: closing failed: %s", path, strerror(errno));
    if (ok && rename(tmp, path) != 0)
        ok = error_set(e, EXIT_IO, "%s: cannot rename the temporary file into place: %s", path, strerror(errno));
    if (!ok) unlink(tmp);
    return ok;
}

int framepng_write_rows(framepng *p, const char *path, const unsigned char *rows, int w, int h, error *e) {
    if (w < 1 || h < 1 || w > p->max_w || h > p->max_h)
        return error_set(e, EXIT_BAD_INPUT, "%s: frame %dx%d: the encoder takes up to %dx%d", path, w, h, p->max_w, p->max_h);
    size_t n = framepng_encode(p, rows, w, h);
    if (n == 0) return error_set(e, EXIT_INTERNAL, "%s: compression failed", path);
    if (!framepng_store(path, p->out, n, e)) return 0;
    p->last_bytes = (long)n;
    return 1;
}

int framepng_write(framepng *p, const char *path, const unsigned char *rgba, int w, int h,
                   int stride_bytes, error *e) {
    assert(p->raw);
    if (w < 1 || h < 1 || w > p->max_w || h > p->max_h)
        return error_set(e, EXIT_BAD_INPUT, "%s: frame %dx%d: the encoder takes up to %dx%d", path, w, h, p->max_w, p->max_h);
    framepng_rows(p->raw, rgba, w, h, stride_bytes > 0 ? (size_t)stride_bytes : 4 * (size_t)w);
    return framepng_write_rows(p, path, p->raw, w, h, e);
}
