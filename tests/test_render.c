/* test_render.c — pixel checks on real offscreen renders (render.c, render_gl.c, font.c).
 *
 * Scene convention for these tests: z up, the camera 5 m back on -y looking at the origin
 * along +y, so world +x is image right and world +z is image up. Images are 160 x 120
 * (fast; every check below is about which pixels are covered, not fine detail).
 */
#include "test.h"

#include <string.h>

#include "base/error.h"
#include "render/font.h"
#include "base/mem.h"
#include "render/render.h"

#define W 160
#define H 120

static const float RED[4] = {0.9f, 0.1f, 0.1f, 1};
static const float BLUE[4] = {0.1f, 0.2f, 0.9f, 1};

/* Axis-aligned box [x0,x1]x[y0,y1]x[z0,z1]: 8 vertices, 12 triangles counter-clockwise
 * seen from outside. */
static void box_mesh(double x0, double x1, double y0, double y1, double z0, double z1,
                     double v[24], int t[36]) {
    for (int i = 0; i < 8; i++) {
        v[3 * i + 0] = (i & 1) ? x1 : x0;
        v[3 * i + 1] = (i & 2) ? y1 : y0;
        v[3 * i + 2] = (i & 4) ? z1 : z0;
    }
    static const int f[36] = {
        0, 2, 3, 0, 3, 1,   /* z0 (bottom, normal -z) */
        4, 5, 7, 4, 7, 6,   /* z1 (top, +z) */
        0, 1, 5, 0, 5, 4,   /* y0 (front, -y) */
        2, 6, 7, 2, 7, 3,   /* y1 (back, +y) */
        0, 4, 6, 0, 6, 2,   /* x0 (-x) */
        1, 3, 7, 1, 7, 5,   /* x1 (+x) */
    };
    memcpy(t, f, sizeof f);
}

/* A renderer with a unit cube (centred on its origin) as mesh 0. */
static render *setup(void) {
    error e = {0, {0}};
    render *r = render_create(W, H, &e);
    if (!r) {
        test_fail(__FILE__, __LINE__, "render_create: %s", e.msg);
        return NULL;
    }
    double v[24];
    int t[36];
    box_mesh(-0.5, 0.5, -0.5, 0.5, -0.5, 0.5, v, t);
    if (render_add_mesh(r, v, 8, t, 12, &e) != 0) test_fail(__FILE__, __LINE__, "%s", e.msg);
    return r;
}

static render_camera front_camera(void) {
    const double eye[3] = {0, -5, 0}, target[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    return render_camera_look_at(eye, target, up, 40);
}

static const unsigned char *px(const unsigned char *img, int x, int y) {
    return img + 4 * (y * W + x);
}

static int is_red(const unsigned char *p) { return p[0] > 90 && p[1] < 60 && p[2] < 60; }
static int is_blue(const unsigned char *p) { return p[2] > 90 && p[0] < 60 && p[1] < 80; }

/* Counts pixels satisfying pred and their mean position. */
static int find(const unsigned char *img, int (*pred)(const unsigned char *), double *cx,
                double *cy) {
    int n = 0;
    double sx = 0, sy = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            if (pred(px(img, x, y))) { n++; sx += x; sy += y; }
    if (cx) *cx = n ? sx / n : -1;
    if (cy) *cy = n ? sy / n : -1;
    return n;
}

/* Renders mesh 0 once per (pos, colour) pair, then returns the pixels. */
static const unsigned char *draw_cubes(render *r, int n, const double pos[][3],
                                       const float *const rgba[]) {
    error e = {0, {0}};
    render_camera cam = front_camera();
    if (!render_begin(r, &cam, &e)) { test_fail(__FILE__, __LINE__, "%s", e.msg); return NULL; }
    for (int i = 0; i < n; i++) render_draw_mesh(r, 0, pos[i], NULL, rgba[i]);
    if (!render_end(r, &e)) { test_fail(__FILE__, __LINE__, "%s", e.msg); return NULL; }
    int stride = 0;
    const unsigned char *img = render_pixels(r, &stride);
    if (stride != 4 * W) test_fail(__FILE__, __LINE__, "stride %d", stride);
    return img;
}

/* One red cube centred at (x, y, z) drawn alone; the image as draw_cubes gives it. */
static const unsigned char *red_cube_at(render *r, double x, double y, double z) {
    const double pos[1][3] = {{x, y, z}};
    const float *col[1] = {RED};
    return draw_cubes(r, 1, pos, col);
}

/* Red pixels in the columns [x0, x1) and rows [y0, y1) of img. */
static int red_in(const unsigned char *img, int x0, int x1, int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) n += is_red(px(img, x, y));
    return n;
}

TEST(render_cube_at_centre_is_red) {
    render *r = setup();
    REQUIRE(r);
    const unsigned char *img = red_cube_at(r, 0, 0, 0);
    REQUIRE(img);
    double cx, cy;
    int n = find(img, is_red, &cx, &cy);
    /* a 1 m cube at 4.5 m with a 40 degree vertical fov spans ~0.3 of the image height:
     * ~36 px of 120; its front face alone is 1/5 of 120 / (2 tan 20°) ~ 33 px square */
    CHECK(n > 600);
    CHECK(is_red(px(img, W / 2, H / 2)));
    CHECK_NEAR(cx, W / 2.0, 3);
    CHECK_NEAR(cy, H / 2.0, 3);
    /* corners show the background (dark blue-grey by default), never red */
    CHECK(!is_red(px(img, 0, 0)) && !is_red(px(img, W - 1, H - 1)));
    CHECK(px(img, 0, 0)[3] == 255);
    render_destroy(r);
}

/* World -x is the camera's left: the cube lands in the left half of the image. */
TEST(render_cube_left_appears_left) {
    render *r = setup();
    REQUIRE(r);
    const unsigned char *img = red_cube_at(r, -1.2, 0, 0);
    REQUIRE(img);
    double cx, cy;
    int n = find(img, is_red, &cx, &cy);
    CHECK(n > 300);
    CHECK(cx < W / 2.0 - 20);
    CHECK_NEAR(cy, H / 2.0, 3);
    CHECK(red_in(img, W / 2, W, 0, H) == 0);   /* nothing in the right half */
    render_destroy(r);
}

/* Above the look-at point (world +z, the camera's up) appears in the top half: row 0 is the
 * top of the image, not the bottom as OpenGL stores it. */
TEST(render_not_upside_down) {
    render *r = setup();
    REQUIRE(r);
    const unsigned char *img = red_cube_at(r, 0, 0, 0.9);
    REQUIRE(img);
    double cx, cy;
    int n = find(img, is_red, &cx, &cy);
    CHECK(n > 300);
    CHECK(cy < H / 2.0 - 10);
    CHECK_NEAR(cx, W / 2.0, 3);
    CHECK(red_in(img, 0, W, H / 2 + 1, H) == 0);   /* nothing below the middle row */
    render_destroy(r);
}

/* A near blue cube hides a far red one, whichever is drawn first (the depth buffer works). */
TEST(render_depth_order) {
    render *r = setup();
    REQUIRE(r);
    for (int order = 0; order < 2; order++) {
        const double pos2[2][3] = {{0, -2, 0}, {0, 1, 0}};   /* blue near, red far */
        const double pos_r[2][3] = {{0, 1, 0}, {0, -2, 0}};
        const float *c_near_first[2] = {BLUE, RED};
        const float *c_far_first[2] = {RED, BLUE};
        const unsigned char *img = order == 0 ? draw_cubes(r, 2, pos2, c_near_first)
                                              : draw_cubes(r, 2, pos_r, c_far_first);
        REQUIRE(img);
        CHECK(is_blue(px(img, W / 2, H / 2)));
        /* the far cube (1 m at 6 m) subtends less than the near one (1 m at 3 m): no red */
        CHECK(find(img, is_red, NULL, NULL) == 0);
        CHECK(find(img, is_blue, NULL, NULL) > 1000);
    }
    render_destroy(r);
}

/* A half-transparent blue cube in front of an opaque red one lets the red through, even when
 * submitted first (translucent draws wait for render_end); the image stays opaque. */
TEST(render_translucent_blends) {
    render *r = setup();
    REQUIRE(r);
    const float half_blue[4] = {0.1f, 0.2f, 0.9f, 0.5f};
    const double pos[2][3] = {{0, -2, 0}, {0, 1, 0}};
    const float *col[2] = {half_blue, RED};
    const unsigned char *img = draw_cubes(r, 2, pos, col);
    REQUIRE(img);
    const unsigned char *c = px(img, W / 2, H / 2);
    /* lit red ~ (200, 20, 20) behind lit blue ~ (20, 45, 200) at alpha 0.5: both halves
     * show, roughly (110, 30, 110); require clearly more than either alone would give */
    CHECK(c[0] > 60 && c[2] > 60);
    CHECK(c[3] == 255);
    /* outside the red cube's silhouette but inside the blue one: blue over background */
    const unsigned char *edge = px(img, W / 2 + 22, H / 2);
    CHECK(edge[2] > edge[0] + 20);
    int alpha_bad = 0;
    for (int i = 0; i < W * H; i++) alpha_bad += img[4 * i + 3] != 255;
    CHECK(alpha_bad == 0);
    render_destroy(r);
}

/* Crease normals: the cube's front face is flat and lit by directional lights, so it is one
 * colour (smooth normals averaged across the 90 degree edges would shade it as a gradient). */
TEST(render_flat_faces_are_uniform) {
    render *r = setup();
    REQUIRE(r);
    const unsigned char *img = red_cube_at(r, 0, 0, 0);
    REQUIRE(img);
    int lo = 255, hi = 0;
    for (int y = H / 2 - 10; y <= H / 2 + 10; y++)
        for (int x = W / 2 - 10; x <= W / 2 + 10; x++) {
            int v = px(img, x, y)[0];
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
    CHECK(hi - lo <= 2);   /* 8-bit rounding of the interpolated colour */
    render_destroy(r);
}

/* rot is row-major body-to-world: a box sitting on the body's +x axis, rotated +90 degrees
 * about world y (x -> -z), must appear below the centre; the transpose would put it above. */
TEST(render_rotation_row_major) {
    error e = {0, {0}};
    render *r = render_create(W, H, &e);
    REQUIRE(r);
    double v[24];
    int t[36];
    box_mesh(0.8, 1.4, -0.3, 0.3, -0.3, 0.3, v, t);
    REQUIRE(render_add_mesh(r, v, 8, t, 12, &e) == 0);
    const double rot[9] = {0, 0, 1, 0, 1, 0, -1, 0, 0};   /* R_y(+90°) */
    const double pos[3] = {0, 0, 0};
    render_camera cam = front_camera();
    REQUIRE(render_begin(r, &cam, &e));
    render_draw_mesh(r, 0, pos, rot, RED);
    REQUIRE(render_end(r, &e));
    const unsigned char *img = render_pixels(r, NULL);
    double cx, cy;
    CHECK(find(img, is_red, &cx, &cy) > 100);
    CHECK(cy > H / 2.0 + 10);
    CHECK_NEAR(cx, W / 2.0, 3);
    render_destroy(r);
}

/* Ground seen from above shows the two checker colours; seen from below it is culled. */
TEST(render_ground_checker) {
    error e = {0, {0}};
    render *r = render_create(W, H, &e);
    REQUIRE(r);
    render_ground g = render_ground_default();
    g.color_a[0] = 1; g.color_a[1] = 1; g.color_a[2] = 1;
    g.color_b[0] = 0; g.color_b[1] = 0; g.color_b[2] = 0;
    g.tile_m = 1.0;
    REQUIRE(render_set_ground(r, &g, &e));
    const double eye[3] = {0.3, 0.2, 6}, target[3] = {0.3, 0.2, 0}, up[3] = {0, 1, 0};
    render_camera cam = render_camera_look_at(eye, target, up, 60);
    REQUIRE(render_begin(r, &cam, &e));
    render_draw_ground(r, 0.0);
    REQUIRE(render_end(r, &e));
    const unsigned char *img = render_pixels(r, NULL);
    int light = 0, dark = 0;
    for (int i = 0; i < W * H; i++) {
        light += img[4 * i] > 120;   /* white squares, lit: ~0.2 + 0.7 n.l */
        dark += img[4 * i] < 15;     /* black squares stay black */
    }
    /* 60° fov at 6 m sees ~7 x 5 m: ~35 squares, half of each colour */
    CHECK(light > W * H / 4 && dark > W * H / 4);

    const double eye2[3] = {0, 0, -3}, target2[3] = {0, 0, 0};
    cam = render_camera_look_at(eye2, target2, up, 60);
    REQUIRE(render_begin(r, &cam, &e));
    render_draw_ground(r, 0.0);
    REQUIRE(render_end(r, &e));
    img = render_pixels(r, NULL);
    const unsigned char bg[3] = {img[0], img[1], img[2]};
    int differ = 0;
    for (int i = 0; i < W * H; i++) differ += memcmp(img + 4 * i, bg, 3) != 0;
    CHECK(differ == 0);

    g.tile_m = 0;
    error_clear(&e);
    CHECK(render_set_ground(r, &g, &e) == 0);
    CHECK_STR_HAS(e.msg, "tile_m");
    render_destroy(r);
}

/* A belt line across the view is drawn unlit in its own colour, about width_m wide. */
TEST(render_lines_draw_ribbon) {
    render *r = setup();
    REQUIRE(r);
    error e = {0, {0}};
    const double pts[3 * 3] = {-2, 0, 0, 0, 0, 0, 2, 0, 0};
    const float green[4] = {0.2f, 0.8f, 0.2f, 1};
    render_camera cam = front_camera();
    REQUIRE(render_begin(r, &cam, &e));
    render_draw_lines(r, pts, 3, 0.2f, green);
    REQUIRE(render_end(r, &e));
    const unsigned char *img = render_pixels(r, NULL);
    const unsigned char *c = px(img, W / 2, H / 2);
    CHECK_NEAR(c[0], 51, 2);    /* 0.2 * 255 */
    CHECK_NEAR(c[1], 204, 2);   /* 0.8 * 255 */
    /* 0.2 m at 5 m with 120 px over 2 tan(20°) 5 m = 3.64 m: 6.6 px tall */
    int tall = 0;
    for (int y = 0; y < H; y++) tall += px(img, W / 2, y)[1] > 150;
    CHECK(tall >= 5 && tall <= 8);
    CHECK(px(img, W / 2 + 30, H / 2)[1] > 150);   /* it spans sideways too */
    render_destroy(r);
}

/* Text lands in its box (top-left at x, y; scale 2 => 14 px tall) and nowhere else. */
TEST(render_text_overlay) {
    render *r = setup();
    REQUIRE(r);
    error e = {0, {0}};
    const char *txt = "t=12.5 ms 20\xc2\xb0";
    int tw, th;
    font_text_size(txt, &tw, &th);
    CHECK(tw == 13 * FONT_ADVANCE_X - 1 && th == FONT_GLYPH_H);
    render_camera cam = front_camera();
    REQUIRE(render_begin(r, &cam, &e));
    render_text(r, 8, 10, txt, 2, NULL);
    REQUIRE(render_end(r, &e));
    const unsigned char *img = render_pixels(r, NULL);
    int inside = 0, outside = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const unsigned char *p = px(img, x, y);
            int white = p[0] > 240 && p[1] > 240 && p[2] > 240;
            if (x >= 8 && x < 8 + 2 * tw && y >= 10 && y < 10 + 2 * th) inside += white;
            else outside += white;
        }
    CHECK(inside > 100);
    CHECK(outside == 0);
    /* the shadow (black, offset 2 px) darkens pixels just outside the box's bottom edge */
    int shadow = 0, bg = px(img, W - 1, H - 1)[0];
    for (int x = 10; x < 8 + 2 * tw + 2; x++) shadow += px(img, x, 10 + 2 * th)[0] < bg - 15;
    CHECK(shadow > 3);
    render_destroy(r);
}

TEST(render_size_limits) {
    error e = {0, {0}};
    CHECK(render_create(0, 100, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "0x100");
    error_clear(&e);
    CHECK(render_create(100, RENDER_MAX_DIM + 1, &e) == NULL);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "[1, 8192]");
}

TEST(render_bad_mesh_and_camera) {
    render *r = setup();
    REQUIRE(r);
    error e = {0, {0}};
    double v[24];
    int t[36];
    box_mesh(0, 1, 0, 1, 0, 1, v, t);
    t[3 * 5 + 1] = 8;   /* triangle 5 points past the 8 vertices */
    CHECK(render_add_mesh(r, v, 8, t, 12, &e) == -1);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "triangle 5");
    CHECK(render_mesh_count(r) == 1);

    render_camera cam = front_camera();
    cam.target[1] = cam.eye[1];
    cam.target[0] = cam.eye[0];
    cam.target[2] = cam.eye[2];
    error_clear(&e);
    CHECK(render_begin(r, &cam, &e) == 0);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "target equals eye");
    cam = front_camera();
    cam.up[0] = 0; cam.up[1] = 1; cam.up[2] = 0;   /* along the line of sight */
    error_clear(&e);
    CHECK(render_camera_check(&cam, &e) == 0);
    CHECK_STR_HAS(e.msg, "up");
    render_destroy(r);
}

/* After the first frame, a frame with meshes, translucency, lines and text allocates
 * nothing. */
TEST(render_frames_do_not_allocate) {
    render *r = setup();
    REQUIRE(r);
    error e = {0, {0}};
    const double pts[6] = {-1, -1, 0, 1, -1, 0.5};
    const float glass[4] = {0.5f, 0.7f, 0.9f, 0.4f};
    long before = 0;
    for (int f = 0; f < 3; f++) {
        if (f == 1) before = mem_count();
        render_camera cam = front_camera();
        cam.eye[0] = 0.1 * f;
        REQUIRE(render_begin(r, &cam, &e));
        render_draw_ground(r, -0.5);
        const double p0[3] = {0, 0, 0}, p1[3] = {0, -1.5, 0.2};
        render_draw_mesh(r, 0, p0, NULL, RED);
        render_draw_mesh(r, 0, p1, NULL, glass);
        render_draw_lines(r, pts, 2, 0.05f, BLUE);
        render_draw_lines(r, pts, 2, 0.05f, glass);
        render_text(r, 2, 2, "frame 1", 1, NULL);
        REQUIRE(render_end(r, &e));
    }
    CHECK(mem_count() == before);
    render_destroy(r);
}

/* Every allocation failure while creating a renderer and uploading a mesh is reported as an
 * error (never a crash), and a later attempt without injected failures works. */
TEST(render_survives_allocation_failures) {
    double v[24];
    int t[36];
    box_mesh(-0.5, 0.5, -0.5, 0.5, -0.5, 0.5, v, t);
    int failures = 0;
    for (long n = 0; n < 40; n++) {
        error e = {0, {0}};
        mem_fail_after(n);
        render *r = render_create(32, 24, &e);
        int id = r ? render_add_mesh(r, v, 8, t, 12, &e) : -1;
        mem_fail_after(-1);
        if (!r || id < 0) {
            failures++;
            CHECK(e.code == EXIT_INTERNAL);
            CHECK_STR_HAS(e.msg, "out of memory");
        }
        render_destroy(r);
    }
    CHECK(failures > 5);   /* the loop did reach the allocations */
    error e = {0, {0}};
    render *r = render_create(32, 24, &e);
    CHECK(r != NULL);
    render_destroy(r);
}
