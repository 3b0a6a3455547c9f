/* bench_render.c — measures the frame pipeline: render (OSMesa llvmpipe) + read-back, PNG
 * encode+write at several settings, and render overlapped with the background frame writer.
 * Measured, never asserted. Not a test: it has its own main().
 *
 *   bench_render [--frames N] [--out DIR] [--csv FILE] [--keep]
 *
 * The scene stands in for a crash frame: 15 ellipsoid "segments" of ~2,660 triangles each
 * (~40k triangles), a seat (cushion + back boxes), a floor pan, two belt ribbons, the checker
 * ground and two lines of text; the camera orbits slightly from frame to frame. Frames go to
 * DIR (default: a fresh folder under $TMPDIR or /tmp, removed at the end unless --keep;
 * a folder given with --out is left as it is).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "base/pngio.h"
#include "base/error.h"
#include "render/framepng.h"
#include "render/framewriter.h"
#include "base/mem.h"
#include "render/render.h"

#define NSEG 15

static double now_ms(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

/* CPU time of the calling thread, ms (depends far less on the machine's load than wall time). */
static double cpu_ms(void) {
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* UV ellipsoid with semi-axes (a, b, c): nlat rings, nlon segments, poles shared:
 * 2 nlon (nlat - 1) triangles, counter-clockwise from outside. */
static int ellipsoid(double a, double b, double c, int nlat, int nlon, double **vout, int **tout,
                     int *nt) {
    int nv = 2 + (nlat - 1) * nlon;
    *nt = 2 * nlon * (nlat - 1);
    double *v = mem_alloc((size_t)nv * 3 * sizeof *v);
    int *t = mem_alloc((size_t)*nt * 3 * sizeof *t);
    if (!v || !t) exit(1);
    v[0] = 0; v[1] = 0; v[2] = c;                        /* north pole */
    v[3 * (nv - 1)] = 0; v[3 * (nv - 1) + 1] = 0; v[3 * (nv - 1) + 2] = -c;
    for (int i = 1; i < nlat; i++)
        for (int j = 0; j < nlon; j++) {
            double th = M_PI * i / nlat, ph = 2 * M_PI * j / nlon;
            double *p = v + 3 * (1 + (i - 1) * nlon + j);
            p[0] = a * sin(th) * cos(ph);
            p[1] = b * sin(th) * sin(ph);
            p[2] = c * cos(th);
        }
    int k = 0;
    for (int j = 0; j < nlon; j++) {   /* caps */
        int j1 = (j + 1) % nlon;
        t[k++] = 0; t[k++] = 1 + j; t[k++] = 1 + j1;
        int base = 1 + (nlat - 2) * nlon;
        t[k++] = nv - 1; t[k++] = base + j1; t[k++] = base + j;
    }
    for (int i = 1; i < nlat - 1; i++)
        for (int j = 0; j < nlon; j++) {
            int j1 = (j + 1) % nlon;
            int a0 = 1 + (i - 1) * nlon + j, a1 = 1 + (i - 1) * nlon + j1;
            int b0 = 1 + i * nlon + j, b1 = 1 + i * nlon + j1;
            t[k++] = a0; t[k++] = b0; t[k++] = b1;
            t[k++] = a0; t[k++] = b1; t[k++] = a1;
        }
    *vout = v;
    *tout = t;
    return nv;
}

static int box(render *r, double sx, double sy, double sz, error *e) {
    double v[24];
    for (int i = 0; i < 8; i++) {
        v[3 * i] = (i & 1 ? 0.5 : -0.5) * sx;
        v[3 * i + 1] = (i & 2 ? 0.5 : -0.5) * sy;
        v[3 * i + 2] = (i & 4 ? 0.5 : -0.5) * sz;
    }
    static const int f[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                              2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    return render_add_mesh(r, v, 8, f, 12, e);
}

/* Segment layout of a seated occupant (x forward, z up): centre, semi-axes. */
static const double seg_pos[NSEG][3] = {
    {0.00, 0, 0.95},  {0.00, 0, 0.80},  {0.00, 0, 0.62},  {0.02, 0, 0.45},   /* head neck thorax pelvis-ish */
    {0.00, 0, 0.30},  {0.22, 0.10, 0.35}, {0.22, -0.10, 0.35},              /* abdomen thighs */
    {0.45, 0.10, 0.15}, {0.45, -0.10, 0.15}, {0.50, 0.10, -0.02}, {0.50, -0.10, -0.02}, /* shanks feet */
    {0.05, 0.20, 0.60}, {0.05, -0.20, 0.60}, {0.20, 0.22, 0.45}, {0.20, -0.22, 0.45}, /* arms */
};
static const double seg_axes[NSEG][3] = {
    {0.09, 0.075, 0.11}, {0.05, 0.05, 0.06}, {0.12, 0.17, 0.16}, {0.11, 0.16, 0.10},
    {0.10, 0.15, 0.08},  {0.22, 0.07, 0.07}, {0.22, 0.07, 0.07},
    {0.05, 0.05, 0.20},  {0.05, 0.05, 0.20}, {0.12, 0.04, 0.03}, {0.12, 0.04, 0.03},
    {0.04, 0.04, 0.15},  {0.04, 0.04, 0.15}, {0.14, 0.035, 0.035}, {0.14, 0.035, 0.035},
};

typedef struct scene {
    int seg[NSEG], cushion, back, floor;
    long ntri;
} scene;

static int scene_load(render *r, scene *s, error *e) {
    s->ntri = 0;
    for (int i = 0; i < NSEG; i++) {
        double *v;
        int *t, nt;
        int nv = ellipsoid(seg_axes[i][0], seg_axes[i][1], seg_axes[i][2], 36, 38, &v, &t, &nt);
        s->seg[i] = render_add_mesh(r, v, nv, t, nt, e);
        s->ntri += nt;
        mem_free(v);
        mem_free(t);
        if (s->seg[i] < 0) return 0;
    }
    s->cushion = box(r, 0.5, 0.5, 0.12, e);
    s->back = box(r, 0.12, 0.5, 0.65, e);
    s->floor = box(r, 1.6, 1.2, 0.05, e);
    s->ntri += 36;
    return s->cushion >= 0 && s->back >= 0 && s->floor >= 0;
}

/* One frame at time index f. */
static int scene_draw(render *r, const scene *s, int f, error *e) {
    static const float skin[4] = {0.85f, 0.66f, 0.52f, 1}, seat[4] = {0.25f, 0.27f, 0.33f, 1};
    static const float floorc[4] = {0.35f, 0.35f, 0.35f, 1}, belt[4] = {0.12f, 0.12f, 0.14f, 1};
    static const float glass[4] = {0.6f, 0.8f, 0.9f, 0.35f};
    double ang = 0.9 + 0.01 * f;
    const double eye[3] = {2.6 * cos(ang), -2.6 * sin(ang), 1.3}, target[3] = {0.15, 0, 0.45},
                 up[3] = {0, 0, 1};
    render_camera cam = render_camera_look_at(eye, target, up, 40);
    if (!render_begin(r, &cam, e)) return 0;
    render_draw_ground(r, -0.3);
    const double fl[3] = {0.3, 0, -0.27}, cu[3] = {0.1, 0, 0.22}, ba[3] = {-0.18, 0, 0.55};
    render_draw_mesh(r, s->floor, fl, NULL, floorc);
    render_draw_mesh(r, s->cushion, cu, NULL, seat);
    render_draw_mesh(r, s->back, ba, NULL, seat);
    double lean = 0.002 * f;   /* the occupant pitches forward a little each frame */
    const double rot[9] = {cos(lean), 0, sin(lean), 0, 1, 0, -sin(lean), 0, cos(lean)};
    for (int i = 0; i < NSEG; i++) {
        double p[3] = {seg_pos[i][0] + lean * seg_pos[i][2], seg_pos[i][1], seg_pos[i][2] + 0.1};
        render_draw_mesh(r, s->seg[i], p, rot, skin);
    }
    double sash[3 * 12], lap[3 * 12];
    for (int k = 0; k < 12; k++) {
        double u = k / 11.0;
        sash[3 * k] = 0.13 + 0.03 * sin(M_PI * u) + lean;
        sash[3 * k + 1] = 0.22 - 0.44 * u;
        sash[3 * k + 2] = 0.95 - 0.5 * u;
        lap[3 * k] = 0.16 + 0.02 * sin(M_PI * u);
        lap[3 * k + 1] = 0.22 - 0.44 * u;
        lap[3 * k + 2] = 0.43;
    }
    render_draw_lines(r, sash, 12, 0.05f, belt);
    render_draw_lines(r, lap, 12, 0.05f, belt);
    const double gpos[3] = {0.9, 0, 0.9};
    render_draw_mesh(r, s->back, gpos, NULL, glass);   /* a translucent panel */
    char text[128];
    snprintf(text, sizeof text, "t = %.3f s  frame %05d\nroll 0.0\xc2\xb0  a = 9.81 m/s\xc2\xb2",
             0.001 * f, f);
    render_text(r, 12, 12, text, 2, NULL);
    return render_end(r, e);
}

typedef struct result {
    char what[96];
    int w, h;
    double ms;
    long bytes;
} result;

static result g_res[64];
static int g_nres;

static void report(const char *what, int w, int h, double ms, long bytes) {
    result *q = &g_res[g_nres++ % 64];
    snprintf(q->what, sizeof q->what, "%s", what);
    q->w = w;
    q->h = h;
    q->ms = ms;
    q->bytes = bytes;
    if (bytes > 0) printf("  %-44s %4dx%-4d %8.2f ms  %8ld bytes\n", what, w, h, ms, bytes);
    else printf("  %-44s %4dx%-4d %8.2f ms\n", what, w, h, ms);
    fflush(stdout);
}

static long file_size(const char *path) {
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Renders N frames and reports the median render + read-back time. */
static int bench_render(render *r, const scene *s, int w, int h, int nframes, error *e) {
    double t[256];
    int n = nframes < 256 ? nframes : 256;
    for (int f = -2; f < n; f++) {   /* two warm-up frames */
        double t0 = now_ms();
        if (!scene_draw(r, s, f + 2, e)) return 0;
        int stride;
        volatile unsigned char sink = render_pixels(r, &stride)[0];
        (void)sink;
        if (f >= 0) t[f] = now_ms() - t0;
    }
    char what[96];
    snprintf(what, sizeof what, "render+readback (%ld tris)", s->ntri);
    double ms = median(t, n);
    report(what, w, h, ms, 0);
    printf("  %-44s %4dx%-4d %8.1f frames/s\n", "render rate", w, h, ms > 0 ? 1000.0 / ms : 0);
    return 1;
}

typedef struct png_case {
    const char *name;
    png_opts o;
} png_case;

static int bench_png(const unsigned char *px, int w, int h, const char *dir, int reps, error *e) {
    const png_case cases[] = {
        {"png level 1 NONE rgba sync (png default)", {1, PNG_OPTS_FILTER_NONE, 0, 1}},
        {"png level 1 NONE rgb sync (framewriter before)", {1, PNG_OPTS_FILTER_NONE, 1, 1}},
        {"png level 1 NONE rgb nosync", {1, PNG_OPTS_FILTER_NONE, 1, 0}},
        {"png level 1 SUB rgba sync (field notes)", {1, PNG_OPTS_FILTER_SUB, 0, 1}},
        {"png level 1 SUB rgb nosync", {1, PNG_OPTS_FILTER_SUB, 1, 0}},
        {"png level 1 UP rgb nosync", {1, PNG_OPTS_FILTER_UP, 1, 0}},
        {"png level 1 PAETH rgb nosync", {1, PNG_OPTS_FILTER_PAETH, 1, 0}},
        {"png level 1 ADAPTIVE rgb nosync", {1, PNG_OPTS_FILTER_ADAPTIVE, 1, 0}},
        {"png level 3 SUB rgb nosync", {3, PNG_OPTS_FILTER_SUB, 1, 0}},
        {"png level 6 ADAPTIVE rgba sync (libpng)", {6, PNG_OPTS_FILTER_ADAPTIVE, 0, 1}},
        {"png level 6 ADAPTIVE rgba nosync", {6, PNG_OPTS_FILTER_ADAPTIVE, 0, 0}},
    };
    enum { NCASE = sizeof cases / sizeof cases[0], MAXREP = 64 };
    static double t[NCASE][MAXREP], tf[MAXREP], tfc[MAXREP];
    long bytes[NCASE], fbytes = 0;
    framepng *fp = framepng_create(w, h, e);   /* what the frame writer uses */
    if (!fp) return 0;
    int n = reps < MAXREP ? reps : MAXREP;
    char path[4096];
    snprintf(path, sizeof path, "%s/bench_png.png", dir);
    /* interleaved (every case once per round) so that machine noise spreads evenly */
    for (int i = 0; i < n; i++)
        for (int c = 0; c < NCASE; c++) {
            double t0 = now_ms();
            if (!png_write_rgba(path, px, w, h, 0, 0, &cases[c].o, e)) return 0;
            t[c][i] = now_ms() - t0;
            bytes[c] = file_size(path);
            if (c == 0) {
                t0 = now_ms();
                double c0 = cpu_ms();
                if (!framepng_write(fp, path, px, w, h, 0, e)) { framepng_free(fp); return 0; }
                tfc[i] = cpu_ms() - c0;
                tf[i] = now_ms() - t0;
                fbytes = file_size(path);
            }
        }
    for (int c = 0; c < NCASE; c++) report(cases[c].name, w, h, median(t[c], n), bytes[c]);
    report("framepng igzip level 1 SUB rgb nosync (framewriter)", w, h, median(tf, n), fbytes);
    report("  the same, thread CPU time (PNG ms/frame)", w, h, median(tfc, n), 0);
    framepng_free(fp);
    return 1;
}

/* Whole pipeline: render each frame and hand it to the frame writer (PNG on the other core);
 * ms per frame = wall time / frames, including the final drain. */
static int bench_pipeline(render *r, const scene *s, int w, int h, const char *dir, int nframes,
                          error *e) {
    framewriter *fw = framewriter_create(w, h, 4, e);
    if (!fw) return 0;
    double t0 = now_ms(), tsub = 0;
    for (int f = 0; f < nframes; f++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, f);
        if (!scene_draw(r, s, f, e)) { framewriter_finish(fw, NULL); return 0; }
        double ts = now_ms();
        if (!framewriter_submit(fw, path, render_pixels(r, NULL), 0, e)) {
            framewriter_finish(fw, NULL);
            return 0;
        }
        tsub += now_ms() - ts;
    }
    double tloop = now_ms() - t0;
    if (!framewriter_finish(fw, e)) return 0;
    report("pipeline render + framewriter (4 buffers)", w, h, (now_ms() - t0) / nframes, 0);
    /* what the writers cost the rendering thread: the copy into a buffer, plus any wait for a
       free one (a writer holding the loop shows here) */
    report("  of which submit (copy + wait for a buffer)", w, h, tsub / nframes, 0);
    report("  render loop before the final drain", w, h, tloop / nframes, 0);

    /* the same, serial: render then write on this thread */
    png_opts o = png_opts_default();
    o.opaque = 1;
    t0 = now_ms();
    for (int f = 0; f < nframes; f++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/serial_%05d.png", dir, f);
        if (!scene_draw(r, s, f, e) || !png_write_rgba(path, render_pixels(r, NULL), w, h, 0, 0, &o, e))
            return 0;
    }
    report("serial render + png write", w, h, (now_ms() - t0) / nframes, 0);
    return 1;
}

static int bench_size(int w, int h, const char *dir, int nframes, int keep, error *e) {
    render *r = render_create(w, h, e);
    if (!r) return 0;
    scene s;
    double t0 = now_ms();
    int ok = scene_load(r, &s, e);
    if (ok) report("upload meshes (normals + VBOs, once)", w, h, now_ms() - t0, 0);
    ok = ok && bench_render(r, &s, w, h, nframes, e);
    ok = ok && scene_draw(r, &s, 0, e);
    if (ok && keep) {
        char path[4096];
        snprintf(path, sizeof path, "%s/sample_%dx%d.png", dir, w, h);
        ok = png_write_rgba(path, render_pixels(r, NULL), w, h, 0, 0, NULL, e);
        if (ok) printf("  sample frame: %s\n", path);
    }
    if (ok) {
        unsigned char *copy = mem_alloc((size_t)w * h * 4);   /* the image stays put */
        if (!copy) return 0;
        memcpy(copy, render_pixels(r, NULL), (size_t)w * h * 4);
        ok = bench_png(copy, w, h, dir, nframes < 20 ? nframes : 20, e);
        mem_free(copy);
    }
    ok = ok && bench_pipeline(r, &s, w, h, dir, nframes, e);
    render_destroy(r);
    return ok;
}

static int write_csv(const char *path) {
    FILE *f = fopen(path, "w");
    if (!f) return 0;
    fprintf(f, "what,width,height,ms,bytes\n");
    for (int i = 0; i < g_nres && i < 64; i++)
        fprintf(f, "\"%s\",%d,%d,%.3f,%ld\n", g_res[i].what, g_res[i].w, g_res[i].h, g_res[i].ms,
                g_res[i].bytes);
    return fclose(f) == 0;
}

int main(int argc, char **argv) {
    int nframes = 30, keep = 0, made_tmp = 0;
    const char *dir = NULL, *csv = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) {
            printf("usage: bench_render [--frames N] [--out DIR] [--csv FILE] [--keep]\n");
            return 0;
        } else if (!strcmp(argv[i], "--frames") && i + 1 < argc) {
            nframes = atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--out") && i + 1 < argc) {
            dir = argv[++i];
        } else if (!strcmp(argv[i], "--csv") && i + 1 < argc) {
            csv = argv[++i];
        } else if (!strcmp(argv[i], "--keep")) {
            keep = 1;
        } else {
            fprintf(stderr, "bench_render: unknown argument %s (try --help)\n", argv[i]);
            return 2;
        }
    }
    if (nframes < 1) nframes = 1;
    char tmpl[1024];
    if (!dir) {
        const char *base = getenv("TMPDIR");
        snprintf(tmpl, sizeof tmpl, "%s/crashbox-bench-XXXXXX", base ? base : "/tmp");
        dir = mkdtemp(tmpl);
        if (!dir) { perror("bench_render: mkdtemp"); return 4; }
        made_tmp = 1;
    } else if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        perror(dir);
        return 4;
    }
    printf("bench_render: %d frames per measurement, output in %s\n", nframes, dir);
    error e = {0, {0}};
    int ok = bench_size(1280, 720, dir, nframes, keep, &e) && bench_size(640, 480, dir, nframes, keep, &e);
    if (!ok) fprintf(stderr, "bench_render: %s\n", e.msg);
    if (csv && !write_csv(csv)) fprintf(stderr, "bench_render: cannot write %s\n", csv);
    if (made_tmp && !keep) {   /* only a folder this program created */
        char cmd[1200];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd) != 0) fprintf(stderr, "bench_render: could not remove %s\n", dir);
    }
    return ok ? 0 : e.code ? e.code : 1;
}
