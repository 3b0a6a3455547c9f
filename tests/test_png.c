/* test_png.c — PNG writer/reader (png.c), the frame encoder (framepng.c) and the background
 * frame writer (framewriter.c). */
#include "test.h"

#include <dirent.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libpng16/png.h>   /* libpng itself, to make a file our writer refuses to write */

#include "base/pngio.h"     /* ours: "png.h" alone would find libpng's through -I */
#include "base/error.h"
#include "render/framepng.h"
#include "render/framewriter.h"
#include "base/mem.h"

/* A w x h RGBA test pattern (top row first) that every filter predicts imperfectly. */
static unsigned char *pattern(int w, int h, int seed) {
    unsigned char *p = malloc((size_t)w * h * 4);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char *q = p + 4 * (y * w + x);
            q[0] = (unsigned char)(x * 7 + seed);
            q[1] = (unsigned char)(y * 13 + 3 * seed);
            q[2] = (unsigned char)((x * y) ^ seed);
            q[3] = (unsigned char)(255 - ((x + y) & 31));
        }
    return p;
}

static int file_exists(const char *path) {
    struct stat st;
    return stat(path, &st) == 0;
}

/* Number of entries in dir other than . and .. */
static int dir_entries(const char *dir) {
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *de;
    if (!d) return -1;
    while ((de = readdir(d)) != NULL)
        if (strcmp(de->d_name, ".") && strcmp(de->d_name, "..")) n++;
    closedir(d);
    return n;
}

/* 1 if path reads back as exactly the w x h RGBA image img (size and every byte); else 0,
 * with what differed on stderr. */
static int png_same(const char *path, const unsigned char *img, int w, int h) {
    error e = {0, {0}};
    int rw = 0, rh = 0;
    unsigned char *back = png_read_rgba(path, &rw, &rh, &e);
    int same = back && rw == w && rh == h && memcmp(back, img, (size_t)w * h * 4) == 0;
    if (!same) fprintf(stderr, "  %s: %s\n", path, back ? "differs" : e.msg);
    mem_free(back);
    return same;
}

TEST(png_roundtrip_rgba_default) {
    int w = 37, h = 23;
    unsigned char *img = pattern(w, h, 5);
    char path[1024];
    snprintf(path, sizeof path, "%s/a.png", test_tmpdir());
    error e = {0, {0}};
    REQUIRE(png_write_rgba(path, img, w, h, 0, 0, NULL, &e));
    CHECK(png_same(path, img, w, h));                    /* lossless: exact */
    CHECK(dir_entries(test_tmpdir()) == 1);               /* no temporary file left */
    free(img);
}

TEST(png_roundtrip_every_level_and_filter) {
    int w = 41, h = 17;
    unsigned char *img = pattern(w, h, 9);
    char path[1024];
    snprintf(path, sizeof path, "%s/f.png", test_tmpdir());
    static const int levels[] = {0, 1, 6, 9};
    for (int li = 0; li < 4; li++)
        for (int f = PNG_OPTS_FILTER_NONE; f <= PNG_OPTS_FILTER_ADAPTIVE; f++) {
            png_opts o = png_opts_default();
            o.level = levels[li];
            o.filter = f;
            o.sync = 0;
            error e = {0, {0}};
            REQUIRE(png_write_rgba(path, img, w, h, 0, 0, &o, &e));
            CHECK(png_same(path, img, w, h));
        }
    free(img);
}

/* Bottom-up rows with padding (as glReadPixels gives them) and flip_y = 1 read back top-down. */
TEST(png_stride_and_flip) {
    int w = 19, h = 11, stride = 4 * w + 12;
    unsigned char *img = pattern(w, h, 1);
    unsigned char *up = calloc((size_t)stride * h, 1);
    for (int y = 0; y < h; y++)
        memcpy(up + (size_t)(h - 1 - y) * stride, img + 4 * w * y, 4 * (size_t)w);
    char path[1024];
    snprintf(path, sizeof path, "%s/s.png", test_tmpdir());
    error e = {0, {0}};
    REQUIRE(png_write_rgba(path, up, w, h, stride, 1, NULL, &e));
    CHECK(png_same(path, img, w, h));
    free(up);
    free(img);
}

/* opaque = 1 writes RGB: colours survive, alpha reads back as 255; png_write_rgb likewise. */
TEST(png_opaque_and_rgb) {
    int w = 13, h = 7;
    unsigned char *img = pattern(w, h, 3);
    unsigned char *rgb = malloc((size_t)w * h * 3);
    for (int i = 0; i < w * h; i++) memcpy(rgb + 3 * i, img + 4 * i, 3);
    char p1[1024], p2[1024];
    snprintf(p1, sizeof p1, "%s/o.png", test_tmpdir());
    snprintf(p2, sizeof p2, "%s/r.png", test_tmpdir());
    png_opts o = png_opts_default();
    o.opaque = 1;
    error e = {0, {0}};
    REQUIRE(png_write_rgba(p1, img, w, h, 0, 0, &o, &e));
    REQUIRE(png_write_rgb(p2, rgb, w, h, 0, 0, NULL, &e));
    for (int k = 0; k < 2; k++) {
        int rw, rh;
        unsigned char *back = png_read_rgba(k ? p2 : p1, &rw, &rh, &e);
        REQUIRE(back);
        int bad = 0;
        for (int i = 0; i < w * h; i++)
            bad += memcmp(back + 4 * i, img + 4 * i, 3) != 0 || back[4 * i + 3] != 255;
        CHECK(bad == 0);
        mem_free(back);
    }
    free(rgb);
    free(img);
}

TEST(png_size_zero_is_error) {
    unsigned char px[16] = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/z.png", test_tmpdir());
    error e = {0, {0}};
    CHECK(png_write_rgba(path, px, 0, 1, 0, 0, NULL, &e) == 0);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "0x1");
    CHECK_STR_HAS(e.msg, "[1, 8192]");
    error_clear(&e);
    CHECK(png_write_rgb(path, px, 1, 0, 0, 0, NULL, &e) == 0);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK(!file_exists(path));
}

TEST(png_size_above_limit_is_error) {
    unsigned char px[16] = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/big.png", test_tmpdir());
    error e = {0, {0}};
    /* the size is checked before the pixels are touched, so a tiny buffer is safe here */
    CHECK(png_write_rgba(path, px, 8193, 1, 0, 0, NULL, &e) == 0);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "8193x1");
    CHECK(!file_exists(path));
}

TEST(png_bad_options_are_errors) {
    unsigned char px[16] = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/o.png", test_tmpdir());
    png_opts o = png_opts_default();
    o.level = 10;
    error e = {0, {0}};
    CHECK(png_write_rgba(path, px, 2, 2, 0, 0, &o, &e) == 0);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "level 10");
    error_clear(&e);
    CHECK(png_write_rgba(path, px, 2, 2, 4, 0, NULL, &e) == 0);   /* stride < 4 w */
    CHECK_STR_HAS(e.msg, "stride");
}

/* Reading a file wider than the limit (written with libpng directly) is a clear error. */
TEST(png_read_above_limit_is_error) {
    char path[1024];
    snprintf(path, sizeof path, "%s/wide.png", test_tmpdir());
    int w = PNG_MAX_DIM + 1;
    unsigned char *row = calloc((size_t)w, 1);
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    im.width = (png_uint_32)w;
    im.height = 1;
    im.format = PNG_FORMAT_GRAY;
    REQUIRE(png_image_write_to_file(&im, path, 0, row, 0, NULL));
    free(row);
    error e = {0, {0}};
    int rw, rh;
    CHECK(png_read_rgba(path, &rw, &rh, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "8193x1");
}

TEST(png_read_rejects_garbage_and_truncation) {
    error e = {0, {0}};
    int rw, rh;
    const char *txt = test_write_file("t.png", "this is not a png file at all");
    CHECK(png_read_rgba(txt, &rw, &rh, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "not a PNG");

    /* a real PNG cut in half */
    int w = 64, h = 64;
    unsigned char *img = pattern(w, h, 2);
    char path[1024];
    snprintf(path, sizeof path, "%s/cut.png", test_tmpdir());
    error_clear(&e);
    REQUIRE(png_write_rgba(path, img, w, h, 0, 0, NULL, &e));
    struct stat st;
    REQUIRE(stat(path, &st) == 0);
    REQUIRE(truncate(path, st.st_size / 2) == 0);
    CHECK(png_read_rgba(path, &rw, &rh, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "cut.png");

    error_clear(&e);
    CHECK(png_read_rgba("/nonexistent/x.png", &rw, &rh, &e) == NULL);
    CHECK_STR_HAS(e.msg, "/nonexistent/x.png");
    free(img);
}

TEST(png_unwritable_folder_is_io_error) {
    unsigned char px[16] = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/no/such/dir/x.png", test_tmpdir());
    error e = {0, {0}};
    CHECK(png_write_rgba(path, px, 2, 2, 0, 0, NULL, &e) == 0);
    CHECK(e.code == EXIT_IO);
    CHECK_STR_HAS(e.msg, "no/such/dir/x.png");
}

/* A disk that fills up mid-file (simulated with a file size limit, which makes write() fail
 * with EFBIG): the error is reported, no temporary is left, and the file already at the
 * destination is kept intact. */
TEST(png_write_failure_keeps_old_file) {
    int w = 256, h = 256;
    unsigned char *small = pattern(8, 8, 4);
    unsigned char *noise = malloc((size_t)w * h * 4);
    unsigned s = 12345;   /* fixed-seed LCG: incompressible pixels */
    for (int i = 0; i < w * h * 4; i++) {
        s = s * 1103515245u + 12345u;
        noise[i] = (unsigned char)(s >> 24);
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/keep.png", test_tmpdir());
    error e = {0, {0}};
    REQUIRE(png_write_rgba(path, small, 8, 8, 0, 0, NULL, &e));

    signal(SIGXFSZ, SIG_IGN);
    struct rlimit lim = {20000, 20000};   /* bytes; the noise image needs ~260 kB */
    REQUIRE(setrlimit(RLIMIT_FSIZE, &lim) == 0);
    png_opts o = png_opts_default();
    o.level = 0;
    CHECK(png_write_rgba(path, noise, w, h, 0, 0, &o, &e) == 0);
    CHECK(e.code == EXIT_IO);
    CHECK_STR_HAS(e.msg, "keep.png");
    CHECK(dir_entries(test_tmpdir()) == 1);

    CHECK(png_same(path, small, 8, 8));
    free(noise);
    free(small);
}

/* ---- frame writer ---------------------------------------------------------------------- */

TEST(framewriter_writes_numbered_files) {
    int w = 64, h = 48, n = 7;
    error e = {0, {0}};
    framewriter *fw = framewriter_create(w, h, 2, &e);   /* fewer buffers than frames: blocks */
    REQUIRE(fw);
    unsigned char *img[7];
    for (int i = 0; i < n; i++) {
        img[i] = pattern(w, h, 17 * i);
        for (int p = 0; p < w * h; p++) img[i][4 * p + 3] = 255;   /* renders are opaque */
        char path[1024];
        snprintf(path, sizeof path, "%s/frame_%05d.png", test_tmpdir(), i);
        CHECK(framewriter_submit(fw, path, img[i], 0, &e));
    }
    CHECK(framewriter_finish(fw, &e));
    CHECK(e.code == 0);
    CHECK(dir_entries(test_tmpdir()) == n);
    for (int i = 0; i < n; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/frame_%05d.png", test_tmpdir(), i);
        CHECK(png_same(path, img[i], w, h));
        free(img[i]);
    }
}

/* A padded source stride is honoured. */
TEST(framewriter_stride) {
    int w = 10, h = 6, stride = 4 * w + 8;
    unsigned char *img = pattern(w, h, 6);
    for (int p = 0; p < w * h; p++) img[4 * p + 3] = 255;
    unsigned char *src = calloc((size_t)stride * h, 1);
    for (int y = 0; y < h; y++) memcpy(src + (size_t)y * stride, img + 4 * w * y, 4 * (size_t)w);
    error e = {0, {0}};
    framewriter *fw = framewriter_create(w, h, 1, &e);
    REQUIRE(fw);
    char path[1024];
    snprintf(path, sizeof path, "%s/s.png", test_tmpdir());
    CHECK(framewriter_submit(fw, path, src, stride, &e));
    CHECK(framewriter_finish(fw, &e));
    CHECK(png_same(path, img, w, h));
    free(src);
    free(img);
}

/* Writing below a path whose parent is a plain file is an error, not a crash; once it has
 * happened, submit refuses further frames with the same error, and finish reports it. */
TEST(framewriter_unwritable_folder_is_error) {
    int w = 16, h = 16;
    unsigned char *img = pattern(w, h, 1);
    const char *file = test_write_file("plain", "x");
    error e = {0, {0}};
    framewriter *fw = framewriter_create(w, h, 2, &e);
    REQUIRE(fw);
    /* keep submitting (2 ms apart, at most 2 s) until the writer's failure shows */
    int refused = 0;
    for (int i = 0; i < 1000 && !refused; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/frame_%05d.png", file, i);
        refused = !framewriter_submit(fw, path, img, 0, &e);
        usleep(2000);
    }
    CHECK(refused);
    CHECK(e.code == EXIT_IO);
    error e2 = {0, {0}};
    CHECK(framewriter_finish(fw, &e2) == 0);
    CHECK(e2.code == EXIT_IO);
    CHECK_STR_HAS(e2.msg, "plain/frame_00000.png");
    free(img);
}

TEST(framewriter_bad_sizes) {
    error e = {0, {0}};
    CHECK(framewriter_create(0, 10, 2, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    error_clear(&e);
    CHECK(framewriter_create(10, 9000, 2, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    error_clear(&e);
    CHECK(framewriter_create(10, 10, 0, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK(framewriter_finish(NULL, &e) == 1);
}

/* Allocation failures in the reader and the frame writer are errors, not crashes. */
TEST(png_and_framewriter_survive_allocation_failures) {
    unsigned char *img = pattern(16, 16, 8);
    char path[1024];
    snprintf(path, sizeof path, "%s/m.png", test_tmpdir());
    error e = {0, {0}};
    REQUIRE(png_write_rgba(path, img, 16, 16, 0, 0, NULL, &e));
    int failures = 0;
    for (long n = 0; n < 6; n++) {
        int rw, rh;
        error_clear(&e);
        mem_fail_after(n);
        unsigned char *back = png_read_rgba(path, &rw, &rh, &e);
        framewriter *fw = framewriter_create(16, 16, 2, &e);
        mem_fail_after(-1);
        if (!back || !fw) {
            failures++;
            CHECK(e.code == EXIT_INTERNAL);
        }
        mem_free(back);
        CHECK(framewriter_finish(fw, &e));
    }
    CHECK(failures >= 3);
    free(img);
}

/* ---- framepng.c: the frame encoder (ISA-L igzip, Sub filter) ---------------------------- */

/* A w x h RGBA frame like a render: flat areas, gradients, edges, and noise where noise != 0
 * (every byte random: incompressible). */
static unsigned char *frame_like(int w, int h, int noise, unsigned seed) {
    unsigned char *p = malloc((size_t)w * h * 4);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char *q = p + 4 * ((size_t)y * w + x);
            seed = seed * 1103515245u + 12345u;
            if (noise) {
                q[0] = (unsigned char)(seed >> 24); q[1] = (unsigned char)(seed >> 16); q[2] = (unsigned char)(seed >> 8);
            } else if (((x / 8) ^ (y / 8)) & 1) {
                q[0] = 200; q[1] = 200; q[2] = 205;                  /* checker */
            } else {
                q[0] = (unsigned char)x; q[1] = (unsigned char)(x + y); q[2] = (unsigned char)(3 * y);
            }
            q[3] = (unsigned char)(seed >> 4);                       /* alpha: ignored */
        }
    return p;
}

static long file_size(const char *path) {
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static uint32_t be32(const unsigned char *p) {
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* CRC-32 (ISO 3309, as PNG uses it), bit by bit: independent of the encoder's. */
static uint32_t crc_bits(const unsigned char *p, size_t n) {
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xffffffffu;
}

/* 1 if the file at path is signature, IHDR (w x h, RGB 8-bit), one IDAT and IEND, every chunk
 * CRC right, and the IDAT's zlib stream (header 0x78 ..., multiple of 31) ends with the
 * Adler-32 of the Sub-filtered rows of img computed here by the definitions. */
static int framepng_container_ok(const char *path, const unsigned char *img, int w, int h) {
    size_t n = 0;
    unsigned char *f = (unsigned char *)test_read_file(path, &n);
    static const unsigned char sig[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
    int ok = f && n >= 57 && memcmp(f, sig, 8) == 0 && be32(f + 8) == 13 && memcmp(f + 12, "IHDR", 4) == 0 &&
             be32(f + 16) == (uint32_t)w && be32(f + 20) == (uint32_t)h && f[24] == 8 && f[25] == 2 &&
             f[26] == 0 && f[27] == 0 && f[28] == 0 && be32(f + 29) == crc_bits(f + 12, 17) &&
             memcmp(f + 37, "IDAT", 4) == 0;
    size_t z = ok ? be32(f + 33) : 0;
    ok = ok && 41 + z + 4 + 12 == n && be32(f + 41 + z) == crc_bits(f + 37, 4 + z) &&
         be32(f + 45 + z) == 0 && memcmp(f + 49 + z, "IEND", 4) == 0 && be32(f + 53 + z) == crc_bits(f + 49 + z, 4);
    ok = ok && z >= 6 && (f[41] & 0x0f) == 8 && ((unsigned)f[41] << 8 | f[42]) % 31 == 0;
    if (ok) {
        uint32_t a = 1, b = 0;   /* Adler-32 of the rows: filter byte 1, then Sub of R G B */
        for (int y = 0; y < h; y++)
            for (int i = -1; i < 3 * w; i++) {
                const unsigned char *r = img + 4 * (size_t)w * y;
                int v = i < 0 ? 1 : r[i / 3 * 4 + i % 3] - (i < 3 ? 0 : r[(i / 3 - 1) * 4 + i % 3]);
                a = (a + (unsigned char)v) % 65521u;
                b = (b + a) % 65521u;
            }
        ok = be32(f + 41 + z - 4) == (b << 16 | a);
    }
    free(f);
    return ok;
}

/* Every pixel of the frame read back (libpng, through pngio) as written; alpha reads 255. */
static int framepng_pixels_ok(const char *path, const unsigned char *img, int w, int h) {
    error e = {0, {0}};
    int rw = 0, rh = 0;
    unsigned char *back = png_read_rgba(path, &rw, &rh, &e);
    long bad = back && rw == w && rh == h ? 0 : -1;
    for (size_t i = 0; bad >= 0 && i < (size_t)w * h * 4; i++)
        bad += back[i] != (i % 4 == 3 ? 255 : img[i]);
    if (bad) fprintf(stderr, "  %s %dx%d: %s (%ld bytes differ)\n", path, w, h, back ? "differs" : e.msg, bad);
    mem_free(back);
    return bad == 0;
}

TEST(framepng_frames_decode_to_exactly_their_pixels) {
    /* odd widths (every tail of the 16-byte filter step), heights across the 16-row chunks,
     * compressible and incompressible frames, through one encoder reused */
    static const int sizes[][2] = {{1, 1}, {2, 3}, {5, 16}, {17, 17}, {33, 47}, {101, 40}, {1279, 33}, {1280, 720}};
    error e = {0, {0}};
    framepng *p = framepng_create(1280, 720, &e);
    REQUIRE(p);
    char path[1024];
    snprintf(path, sizeof path, "%s/enc.png", test_tmpdir());
    for (int s = 0; s < (int)(sizeof sizes / sizeof sizes[0]); s++)
        for (int noise = 0; noise < 2; noise++) {
            int w = sizes[s][0], h = sizes[s][1];
            unsigned char *img = frame_like(w, h, noise, 7u + (unsigned)s);
            REQUIRE(framepng_write(p, path, img, w, h, 0, &e));
            CHECK(framepng_pixels_ok(path, img, w, h));
            CHECK(framepng_container_ok(path, img, w, h));
            CHECK(framepng_last_bytes(p) == file_size(path));
            if (w == 1280) {   /* compresses a frame-like image, no more than stores noise */
                long raw = (long)framepng_rows_size(w, h);
                if (noise) CHECK(framepng_last_bytes(p) < raw + raw / 64 + 1024);
                else CHECK(framepng_last_bytes(p) < raw / 8);
            }
            free(img);
        }
    framepng_free(p);
}

TEST(framepng_same_frame_same_bytes) {
    /* a fresh encoder and one that has written other frames give byte-identical files */
    int w = 333, h = 77;
    unsigned char *img = frame_like(w, h, 0, 3), *other = frame_like(400, 90, 1, 4);
    error e = {0, {0}};
    framepng *a = framepng_create(400, 90, &e), *b = framepng_create_rows(400, 90, &e);
    REQUIRE(a && b);
    unsigned char *rows = malloc(framepng_rows_size(w, h));
    framepng_rows(rows, img, w, h, 4 * (size_t)w);
    char p1[1024], p2[1024], p3[1024];
    snprintf(p1, sizeof p1, "%s/d1.png", test_tmpdir());
    snprintf(p2, sizeof p2, "%s/d2.png", test_tmpdir());
    snprintf(p3, sizeof p3, "%s/d3.png", test_tmpdir());
    REQUIRE(framepng_write(a, p1, img, w, h, 0, &e));
    REQUIRE(framepng_write(a, p3, other, 400, 90, 0, &e));
    REQUIRE(framepng_write(a, p2, img, w, h, 0, &e));
    size_t n1 = 0, n2 = 0, n3 = 0;
    char *f1 = test_read_file(p1, &n1), *f2 = test_read_file(p2, &n2);
    REQUIRE(framepng_write_rows(b, p3, rows, w, h, &e));   /* the frame writer's path */
    char *f3 = test_read_file(p3, &n3);
    CHECK(f1 && f2 && f3 && n1 == n2 && n1 == n3 && memcmp(f1, f2, n1) == 0 && memcmp(f1, f3, n1) == 0);
    free(f1); free(f2); free(f3);
    free(rows); free(img); free(other);
    framepng_free(a);
    framepng_free(b);
}

TEST(framepng_create_survives_allocation_failures) {
    int failures = 0;
    for (long n = 0; n < 8; n++) {
        error e = {0, {0}};
        mem_fail_after(n);
        framepng *p = framepng_create(64, 48, &e);
        mem_fail_after(-1);
        if (!p) {
            failures++;
            CHECK(e.code == EXIT_INTERNAL);
        }
        framepng_free(p);
    }
    CHECK(failures >= 5);   /* the encoder, stream, level buffer, chunk, rows, file buffers */
}
