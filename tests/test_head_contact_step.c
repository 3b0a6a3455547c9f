/* test_head_contact_step.c — does a head contact itself converge with the step? A head thrown at
 * a known speed against interior trim, alone on raw ODE with the case's contact system (deepest
 * share, midpoint spring, QuickStep at 30 iterations), at h = 0.5, 0.25 and 0.125 ms.
 *
 * Why (issue 14, point 2): in the rollovers the early head contacts move by 7 % (head restraint
 * at 0.14 s) and 10-60 % (B-pillar at 0.3 s) when h is halved. Measured in the case (README
 * "Step convergence"), the contact force at first touch is the damper's c·v_n and the approach
 * rate v_n at the contact point already differs by those amounts before the contact; these
 * tests show that with the approach held fixed the contact converges: the mesh head on a box
 * edge and on a face, and the fitted sphere on a face against the Kelvin–Voigt closed form.
 * The mesh head on a box also with the mesh–box pair law (contact.h, MESH ON A BOX: one contact
 * from the clipped intersection, where ODE's trimesh–box points flip normals at the edges;
 * tests/test_contact_ripple.c; off by default). Measured with it (h, h/2, h/4): pillar edge
 * 1305, 1287, 1278 N (ODE's points: 1511, 1505, 1502), pillar face 1449, 1430, 1422 N (the
 * sphere's 1448, 1430, 1421; closed form 1413), head restraint edge 694, 704, 709 N (as with
 * ODE's points: the foam's damper at first touch). */
#include "fixture.h"
#include "test.h"

#include "engine/contact.h"
#include "engine/material.h"

#include <ode/ode.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- rig: scalp against one static box of trim or foam, no gravity -------------------------- */

typedef struct hrig {
    dWorldID w;
    dSpaceID sp;
    material_table *mt;
    contact_sys *cs;
    int head;        /* geom index of the head */
} hrig;

/* The segments whose mesh–box pairs take the pair law (contact.h, MESH ON A BOX): the case's
 * default, or the head for the tests that say so. */
static uint64_t hrig_mesh_box = CONTACT_MESH_BOX_DEFAULT;

/* The case's materials (configs/materials.yaml): scalp 3.7e6 N/m, 1230 N·s/m; interior_trim
 * 2e5, 570; seat_foam 1.5e4, 330. The pair law is the table's series combination, as in a run. */
static int hrig_init(hrig *r, int foam) {
    memset(r, 0, sizeof *r);
    dInitODE2(0);
    dRandSetSeed(12345);
    r->w = dWorldCreate();
    dWorldSetGravity(r->w, 0, 0, 0);
    dWorldSetQuickStepNumIterations(r->w, 30);
    r->sp = dHashSpaceCreate(0);
    material m[2];
    m[0] = (material){.law = MATERIAL_LINEAR, .k = 3.7e6, .c = 1230, .mu = 0.4};
    snprintf(m[0].name, sizeof m[0].name, "scalp");
    m[1] = foam ? (material){.law = MATERIAL_LINEAR, .k = 1.5e4, .c = 330, .mu = 0.5}
                : (material){.law = MATERIAL_LINEAR, .k = 2.0e5, .c = 570, .mu = 0.3};
    snprintf(m[1].name, sizeof m[1].name, "%s", foam ? "foam" : "trim");
    error e = {0};
    r->mt = material_table_create(m, 2, NULL, 0, &e);
    if (!r->mt) { test_fail(__FILE__, __LINE__, "%s", e.msg); return 0; }
    contact_config cfg;
    contact_config_default(&cfg);
    cfg.mesh_box_segments = hrig_mesh_box;
    r->cs = contact_sys_create(r->w, r->mt, &cfg, &e);
    if (!r->cs) { test_fail(__FILE__, __LINE__, "%s", e.msg); return 0; }
    return 1;
}

static void hrig_free(hrig *r) {
    contact_sys_free(r->cs);
    dSpaceDestroy(r->sp);
    dWorldDestroy(r->w);
    material_table_free(r->mt);
    dCloseODE();
}

/* A static box (the pillar trim), centre at the origin, rotated rx about x (rad). */
static void hrig_box(hrig *r, double lx, double ly, double lz, double rx) {
    dGeomID g = dCreateBox(r->sp, lx, ly, lz);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 1, 0, 0, rx);
    dGeomSetRotation(g, R);
    contact_geom d = {.kind = CONTACT_SURFACE, .owner = 0, .material = 1};
    snprintf(d.name, sizeof d.name, "pillar");
    error e = {0};
    if (contact_add_geom(r->cs, g, &d, &e) < 0) test_fail(__FILE__, __LINE__, "%s", e.msg);
}

/* ---- a head-sized ellipsoid mesh (icosphere, 20·4^level triangles) -------------------------- */

typedef fixture_tmesh tmesh;   /* fixture.h */

/* ---- one throw -------------------------------------------------------------------------------- */

#define HEAD_KG 3.984    /* configs/bodies/m50.yaml */
#define HEAD_AX 0.098    /* ellipsoid semi-axes, m: head length 0.197, breadth 0.152, height 0.232 / 2 */
#define HEAD_AY 0.076
#define HEAD_AZ 0.116

typedef struct throw_result {
    double peak_N;       /* largest contact force on the head */
    double first_N;      /* force of the first step in contact */
    double impulse_Ns;   /* ∫|F| dt over the contact */
    double rebound_m_s;  /* speed after the contact */
    double touch_s;      /* time of the first contact */
    int ok;
} throw_result;

/* The head (mesh of `level`, or its sphere of radius HEAD_AX when level < 0) starts at p0 with
 * velocity v0 and no spin, the box is hrig_box(size, rx); stepped at h until it has left. */
static throw_result head_throw(int foam, int level, const double size[3], double rx, const double p0[3],
                               const double v0[3], double h) {
    throw_result res = {0};
    hrig r;
    if (!hrig_init(&r, foam)) return res;
    hrig_box(&r, size[0], size[1], size[2], rx);
    tmesh tm = {0};
    dBodyID b = dBodyCreate(r.w);
    dMass ms;
    dMassSetSphereTotal(&ms, HEAD_KG, HEAD_AX);
    dBodySetMass(b, &ms);
    dBodySetPosition(b, p0[0], p0[1], p0[2]);
    dBodySetLinearVel(b, v0[0], v0[1], v0[2]);
    dGeomID g;
    if (level >= 0) {
        fixture_icosphere(&tm, level, HEAD_AX, HEAD_AY, HEAD_AZ);
        g = dCreateTriMesh(r.sp, tm.data, NULL, NULL, NULL);
    } else {
        g = dCreateSphere(r.sp, HEAD_AX);
    }
    dGeomSetBody(g, b);
    contact_geom d = {.kind = CONTACT_SEGMENT, .owner = 0, .occupant = 0, .material = 0};
    snprintf(d.name, sizeof d.name, "head");
    error e = {0};
    r.head = contact_add_geom(r.cs, g, &d, &e);
    int touched = 0, left = 0;
    for (int i = 0; i < (int)(0.2 / h) && !left; i++) {
        contact_collide(r.cs, r.sp, h);
        dWorldQuickStep(r.w, h);
        contact_measure(r.cs);
        contact_geom_sum s;
        contact_geom_sum_get(r.cs, r.head, &s);
        double f = sqrt(s.force_w[0] * s.force_w[0] + s.force_w[1] * s.force_w[1] + s.force_w[2] * s.force_w[2]);
        contact_clear(r.cs);
        if (s.n > 0 && !touched) { res.first_N = f; res.touch_s = i * h; }
        touched |= s.n > 0;
        left = touched && s.n == 0;
        if (f > res.peak_N) res.peak_N = f;
        res.impulse_Ns += f * h;
    }
    const dReal *v = dBodyGetLinearVel(b);
    res.rebound_m_s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    res.ok = touched && left && res.touch_s > 0.005;   /* thrown from outside the box */
    hrig_free(&r);   /* destroys the geoms (space cleanup) before their mesh data */
    if (level >= 0) fixture_tmesh_free(&tm);
    return res;
}

/* Kelvin–Voigt closed form: m ẍ = −k x − c ẋ from x = 0, ẋ = v0; the largest k x + c ẋ while in
 * contact (sampled finely on the exact solution). */
static double kelvin_voigt_peak(double m, double k, double c, double v0) {
    double wn = sqrt(k / m), z = c / (2 * sqrt(k * m)), wd = wn * sqrt(1 - z * z), peak = 0;
    for (int i = 0; i <= 200000; i++) {
        double t = (M_PI / wd) * i / 200000.0, ex = exp(-z * wn * t);
        double x = v0 / wd * ex * sin(wd * t);
        double xd = v0 * ex * (cos(wd * t) - z * wn / wd * sin(wd * t));
        double f = k * x + c * xd;
        if (x < 0) break;
        if (f > peak) peak = f;
    }
    return peak;
}

static void report(const char *what, const throw_result r[3]) {
    printf("  note: %s: peak %.1f / %.1f / %.1f N (h, h/2, h/4), first step %.1f / %.1f / %.1f N, "
           "impulse %.3f / %.3f / %.3f N s, rebound %.3f / %.3f / %.3f m/s\n",
           what, r[0].peak_N, r[1].peak_N, r[2].peak_N, r[0].first_N, r[1].first_N, r[2].first_N,
           r[0].impulse_Ns, r[1].impulse_Ns, r[2].impulse_Ns, r[0].rebound_m_s, r[1].rebound_m_s,
           r[2].rebound_m_s);
}

/* Checks the step convergence of a throw aimed at point e (world) along unit direction u from
 * 0.18 m away at `speed`: every value at h and h/2 within 5 % of h/4, and h against h/2 within
 * 2 % (issue 14's measure: halving the step). */
static void throw_converges(const char *what, int foam, int level, const double size[3], double rx,
                            const double e[3], const double u[3], double speed) {
    double p0[3], v0[3];
    for (int k = 0; k < 3; k++) {
        p0[k] = e[k] - 0.18 * u[k];
        v0[k] = speed * u[k];
    }
    throw_result r[3];
    for (int i = 0; i < 3; i++) r[i] = head_throw(foam, level, size, rx, p0, v0, 5e-4 / (1 << i));
    report(what, r);
    for (int i = 0; i < 3; i++) REQUIRE(r[i].ok);
    for (int i = 0; i < 2; i++) {
        CHECK_REL(r[i].peak_N, r[2].peak_N, 0.05);
        CHECK_REL(r[i].impulse_Ns, r[2].impulse_Ns, 0.05);
        CHECK_REL(r[i].rebound_m_s, r[2].rebound_m_s, 0.05);
    }
    CHECK_REL(r[0].peak_N, r[1].peak_N, 0.02);
    CHECK_REL(r[0].impulse_Ns, r[1].impulse_Ns, 0.02);
    CHECK_REL(r[0].rebound_m_s, r[1].rebound_m_s, 0.02);
}

/* The fitted sphere on a trim face at 2 m/s against the closed form of the pair's series spring
 * and damper (material_pair_params, Kelvin–Voigt from first touch): the peak within 3 % at h,
 * h/2 and h/4 (measured +2.5, +1.1, +0.6 %). The first step in contact reads the damper's jump
 * c·v0 plus the spring over the part of the step already inside, which is where the step
 * shows; the peak comes later in the pulse and converges. */
TEST(head_sphere_on_trim_face_closed_form) {
    const double size[3] = {0.1, 0.6, 0.6}, p0[3] = {0.05 + HEAD_AX + 0.012, 0.0, 0.0}, v0[3] = {-2.0, 0, 0};
    hrig r;
    REQUIRE(hrig_init(&r, 0));
    const material_params *mp = material_pair_params(r.mt, 0, 1);
    double k = mp->k, c = mp->c;
    hrig_free(&r);
    double cf = kelvin_voigt_peak(HEAD_KG, k, c, 2.0);
    for (int i = 0; i < 3; i++) {
        double h = 5e-4 / (1 << i);
        throw_result t = head_throw(0, -1, size, 0, p0, v0, h);
        printf("  note: sphere on a trim face, h %.3g ms, k %.4g N/m, c %.1f N s/m: peak %.1f N (closed form %.1f), "
               "first step %.1f N (c v0 %.1f)\n", 1e3 * h, k, c, t.peak_N, cf, t.first_N, c * 2.0);
        REQUIRE(t.ok);
        CHECK_REL(t.peak_N, cf, 0.03);
    }
}

/* The mesh head (1280 triangles) at 2 m/s on the B-pillar trim box (0.1 × 0.08 × 0.46 m, 23°
 * about x), aimed at 45° at its vertical edge, where ODE's trimesh–box points jump (README
 * "Step convergence"): peak, impulse and rebound converge within 2 % from h to h/2. */
TEST(head_mesh_on_pillar_edge_converges) {
    const double size[3] = {0.1, 0.08, 0.46}, a = 23 * M_PI / 180;
    const double e[3] = {0.05, 0.04 * cos(a), 0.04 * sin(a)}, u[3] = {-M_SQRT1_2, -M_SQRT1_2, 0};
    throw_converges("mesh head on the pillar edge", 0, 3, size, a, e, u, 2.0);
}

/* The same head square onto the pillar's face at 2 m/s, a little off its centre. */
TEST(head_mesh_on_pillar_face_converges) {
    const double size[3] = {0.1, 0.08, 0.46}, e[3] = {0.05, 0.01, 0.03}, u[3] = {-1, 0, 0};
    throw_converges("mesh head on the pillar face", 0, 3, size, 23 * M_PI / 180, e, u, 2.0);
}

/* The mesh head striking the inboard edge of the foam head restraint (0.1 × 0.26 × 0.2 m) at
 * 2 m/s, obliquely as in the aware rollover at 0.14 s (normal about (0.26, -0.84, 0.48)). */
TEST(head_mesh_on_head_restraint_edge_converges) {
    const double size[3] = {0.1, 0.26, 0.2}, e[3] = {0.05, -0.13, 0.05};
    const double u[3] = {-0.3, 0.954, 0};
    throw_converges("mesh head on the head restraint's edge", 1, 3, size, 0, e, u, 2.0);
}

/* The fitted sphere (radius: the mesh's x semi-axis) on the same edges, for comparison. */
TEST(head_sphere_on_pillar_edge_converges) {
    const double size[3] = {0.1, 0.08, 0.46}, a = 23 * M_PI / 180;
    const double e[3] = {0.05, 0.04 * cos(a), 0.04 * sin(a)}, u[3] = {-M_SQRT1_2, -M_SQRT1_2, 0};
    throw_converges("sphere head on the pillar edge", 0, -1, size, a, e, u, 2.0);
}

/* The same throws with the mesh–box pair law for the head (contact.h, MESH ON A BOX): the B-pillar
 * edge and face and the head restraint's edge converge within 2 % from h to h/2. */
TEST(head_mesh_pair_law_throws_converge) {
    hrig_mesh_box = CONTACT_MESH_BOX_HEAD;
    const double size[3] = {0.1, 0.08, 0.46}, a = 23 * M_PI / 180;
    const double e[3] = {0.05, 0.04 * cos(a), 0.04 * sin(a)}, u[3] = {-M_SQRT1_2, -M_SQRT1_2, 0};
    throw_converges("pair law: mesh head on the pillar edge", 0, 3, size, a, e, u, 2.0);
    const double ef[3] = {0.05, 0.01, 0.03}, uf[3] = {-1, 0, 0};
    throw_converges("pair law: mesh head on the pillar face", 0, 3, size, a, ef, uf, 2.0);
    const double sr[3] = {0.1, 0.26, 0.2}, er[3] = {0.05, -0.13, 0.05}, ur[3] = {-0.3, 0.954, 0};
    throw_converges("pair law: mesh head on the head restraint's edge", 1, 3, sr, 0, er, ur, 2.0);
    hrig_mesh_box = CONTACT_MESH_BOX_DEFAULT;
}
