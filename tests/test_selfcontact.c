/* test_selfcontact.c — the head–chest self contact of the shipped bodies (F05, M50, M95).
 *
 * Self contact is primitive against primitive (src/engine/sim.c): the head's fitted sphere
 * against the upper trunk's fitted capsule (src/user/body.c), and a pair that overlaps at the
 * start is skipped. These tests hold the fits to the meshes they stand for:
 *   - the pair is active in every size, with a start clearance near the meshes' own chin-to-notch
 *     distance;
 *   - turned about C7/T1, the primitives meet where the meshes' chin meets the exposed chest (a
 *     head vertex inside the upper trunk's mesh and not inside the neck's);
 *   - bent sideways about C7/T1, the head's sphere meets the shoulder where the head's mesh does;
 *   - a head driven into flexion by a known moment on a welded trunk comes to rest with its chin
 *     on the chest and the meshes at most a few mm into each other; with the pair disabled the
 *     same head goes through the chest (the control that shows the test can fail).
 * Geometry here is in the body frame of the standing reference posture (x forward, y left, z up). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rot.h"
#include "engine/sim.h"
#include "fixture.h"
#include "test.h"
#include "user/model.h"

static const char *const body_ids[3] = {"f05", "m50", "m95"};

/* ---- world geometry of a segment ------------------------------------------------------------ */

/* A segment's mesh in the world at pose (R, t): xyz[3·nv] (caller frees). */
static double *world_mesh(const segment_model *sm, const double R[9], const double t[3]) {
    double *w = malloc((size_t)sm->surf.nv * 3 * sizeof *w);
    for (int i = 0; w && i < sm->surf.nv; i++) {
        rot_apply(R, sm->surf.v + 3 * i, w + 3 * i);
        vec_add(w + 3 * i, t, w + 3 * i);
    }
    return w;
}

/* Ray o + s·d against triangle (a, b, c): s, or -1 when missed (Möller–Trumbore). */
static double ray_tri(const double o[3], const double d[3], const double *a, const double *b, const double *c) {
    double e1[3], e2[3], h[3], s[3], q[3];
    vec_sub(b, a, e1);
    vec_sub(c, a, e2);
    vec_cross(d, e2, h);
    double det = vec_dot(e1, h);
    if (fabs(det) < 1e-18) return -1;
    vec_sub(o, a, s);
    double u = vec_dot(s, h) / det;
    if (u < 0 || u > 1) return -1;
    vec_cross(s, e1, q);
    double v = vec_dot(d, q) / det;
    if (v < 0 || u + v > 1) return -1;
    return vec_dot(e2, q) / det;
}

/* 1 if p is inside the closed mesh (tri of sm, vertices w): parity along a skewed ray. */
static int inside(const segment_model *sm, const double *w, const double p[3]) {
    static const double d[3] = {0.3127, 0.4713, 0.8251};
    int n = 0;
    for (int i = 0; i < sm->surf.nt; i++) {
        const int *t = sm->surf.tri + 3 * i;
        if (ray_tri(p, d, w + 3 * t[0], w + 3 * t[1], w + 3 * t[2]) > 0) n++;
    }
    return n & 1;
}

/* Farthest hit of the ray o + s·d with the mesh (s > 0), or -1. */
static double ray_far(const segment_model *sm, const double *w, const double o[3], const double d[3]) {
    double best = -1;
    for (int i = 0; i < sm->surf.nt; i++) {
        const int *t = sm->surf.tri + 3 * i;
        double s = ray_tri(o, d, w + 3 * t[0], w + 3 * t[1], w + 3 * t[2]);
        if (s > best) best = s;
    }
    return best;
}

/* Distance from p to the mesh's surface (closest point on any triangle, by projection). */
static double pt_tri(const double p[3], const double *a, const double *b, const double *c) {
    /* Ericson, Real-Time Collision Detection 5.1.5 */
    double ab[3], ac[3], ap[3], bp[3], cp[3], x[3];
    vec_sub(b, a, ab); vec_sub(c, a, ac); vec_sub(p, a, ap);
    double d1 = vec_dot(ab, ap), d2 = vec_dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) { vec_sub(p, a, x); return vec_norm(x); }
    vec_sub(p, b, bp);
    double d3 = vec_dot(ab, bp), d4 = vec_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return vec_norm(bp);
    double vc = d1 * d4 - d3 * d2, q[3];
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        double v = d1 / (d1 - d3);
        for (int k = 0; k < 3; k++) q[k] = a[k] + v * ab[k];
        vec_sub(p, q, x); return vec_norm(x);
    }
    vec_sub(p, c, cp);
    double d5 = vec_dot(ab, cp), d6 = vec_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return vec_norm(cp);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        double w = d2 / (d2 - d6);
        for (int k = 0; k < 3; k++) q[k] = a[k] + w * ac[k];
        vec_sub(p, q, x); return vec_norm(x);
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int k = 0; k < 3; k++) q[k] = b[k] + w * (c[k] - b[k]);
        vec_sub(p, q, x); return vec_norm(x);
    }
    double den = 1 / (va + vb + vc), v = vb * den, w = vc * den;
    for (int k = 0; k < 3; k++) q[k] = a[k] + ab[k] * v + ac[k] * w;
    vec_sub(p, q, x);
    return vec_norm(x);
}

static double surf_dist(const segment_model *sm, const double *w, const double p[3]) {
    double best = 1e30;
    for (int i = 0; i < sm->surf.nt; i++) {
        const int *t = sm->surf.tri + 3 * i;
        double d = pt_tri(p, w + 3 * t[0], w + 3 * t[1], w + 3 * t[2]);
        if (d < best) best = d;
    }
    return best;
}

/* ---- the primitives ------------------------------------------------------------------------- */

/* A sphere or capsule in the world: the core segment a–b (a = b for a sphere) and the radius. */
typedef struct core { double a[3], b[3], r; } core;

static void core_of(const segment_model *sm, const double R[9], const double t[3], core *c) {
    double ctr[3], Rg[9], half = sm->prim == GEOM_CAPSULE ? 0.5 * sm->geom_dims[1] : 0;
    rot_apply(R, sm->geom_pos, ctr);
    vec_add(ctr, t, ctr);
    rot_mul(R, sm->geom_R, Rg);
    for (int k = 0; k < 3; k++) {
        c->a[k] = ctr[k] - half * Rg[3 * k + 2];
        c->b[k] = ctr[k] + half * Rg[3 * k + 2];
    }
    c->r = sm->geom_dims[0];
}

static double seg_point(const double a[3], const double b[3], const double p[3]) {
    double ab[3], ap[3], q[3];
    vec_sub(b, a, ab);
    vec_sub(p, a, ap);
    double l2 = vec_dot(ab, ab), s = l2 > 0 ? vec_dot(ap, ab) / l2 : 0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    for (int k = 0; k < 3; k++) q[k] = a[k] + s * ab[k] - p[k];
    return vec_norm(q);
}

/* Gap between a sphere (a.a = a.b) and a capsule, m (< 0: overlap). */
static double sphere_capsule_gap(const core *sph, const core *cap) {
    return seg_point(cap->a, cap->b, sph->a) - sph->r - cap->r;
}

/* Rotates p in the sagittal plane about the y axis through c by th (rad; > 0 flexes: front down). */
static void flex_about(double p[3], const double c[3], double th) {
    double x = p[0] - c[0], z = p[2] - c[2];
    p[0] = c[0] + x * cos(th) + z * sin(th);
    p[2] = c[2] - x * sin(th) + z * cos(th);
}

/* Rotates p about the x axis through c by th (rad; > 0 bends the head to its right, toward −y). */
static void bend_about(double p[3], const double c[3], double th) {
    double y = p[1] - c[1], z = p[2] - c[2];
    p[1] = c[1] + y * cos(th) - z * sin(th);
    p[2] = c[2] + y * sin(th) + z * cos(th);
}

/* ---- a body standing, with its meshes in the world ------------------------------------------ */

typedef struct standing {
    model *m;
    const segment_model *head, *neck, *trunk;
    double *wh, *wn, *wt;        /* world meshes (reference posture) */
    double c0[3], c7[3];         /* occipital condyles, C7/T1, m */
    double menton[3], notch[3];  /* lowest head point in front of C0; top of the exposed chest front */
    double trunk_lo[3], trunk_hi[3];   /* the upper trunk mesh's bounding box (world), m */
    core sph, cap;
} standing;

/* The repository root (fixture_materials is its configs/materials.yaml). */
static const char *repo_root(void) {
    static char root[1024];
    snprintf(root, sizeof root, "%s", fixture_materials());
    char *c = strstr(root, "/configs/materials.yaml");
    if (c) *c = 0;
    return root;
}

static const char *stand_case(const char *id) {
    char text[2048], file[64];
    snprintf(text, sizeof text,
             "name: stand_%s\nmaterials: %s\nenvironment:\n  surfaces:\n    - {name: floor, shape: plane}\n"
             "occupants:\n  - name: %s\n    body: %s/configs/bodies/%s.yaml\n    position_m: [0, 0, 0]\n",
             id, fixture_materials(), id, repo_root(), id);
    snprintf(file, sizeof file, "stand_%s.yaml", id);
    return test_write_file(file, text);
}

static void seg_pose_ref(const segment_model *sm, double t[3]) { memcpy(t, sm->pos_ref, sizeof sm->pos_ref); }

static int standing_load(const char *id, standing *b) {
    memset(b, 0, sizeof *b);
    b->m = fixture_model(stand_case(id), NULL, 0, NULL);
    if (!b->m) return 0;
    b->head = &b->m->seg[SEG_HEAD];
    b->neck = &b->m->seg[SEG_NECK];
    b->trunk = &b->m->seg[SEG_UPPER_TRUNK];
    double t[3], I[9];
    rot_identity(I);
    seg_pose_ref(b->head, t);
    b->wh = world_mesh(b->head, I, t);
    core_of(b->head, I, t, &b->sph);
    seg_pose_ref(b->neck, t);
    b->wn = world_mesh(b->neck, I, t);
    seg_pose_ref(b->trunk, t);
    b->wt = world_mesh(b->trunk, I, t);
    core_of(b->trunk, I, t, &b->cap);
    for (int k = 0; k < 3; k++) b->trunk_lo[k] = 1e30, b->trunk_hi[k] = -1e30;
    for (int i = 0; b->wt && i < b->trunk->surf.nv; i++)
        for (int k = 0; k < 3; k++) {
            b->trunk_lo[k] = fmin(b->trunk_lo[k], b->wt[3 * i + k]);
            b->trunk_hi[k] = fmax(b->trunk_hi[k], b->wt[3 * i + k]);
        }
    memcpy(b->c0, b->m->joint[JNT_HEAD_NECK].center0, sizeof b->c0);
    memcpy(b->c7, b->m->joint[JNT_NECK_UPPER_TRUNK].center0, sizeof b->c7);
    /* menton: the lowest head vertex in front of the condyles */
    b->menton[2] = 1e30;
    for (int i = 0; i < b->head->surf.nv; i++) {
        const double *p = b->wh + 3 * i;
        if (p[0] > b->c0[0] && p[2] < b->menton[2]) memcpy(b->menton, p, 3 * sizeof *p);
    }
    /* the notch: going up the midline front of the upper trunk, the last point not in the neck */
    for (double z = b->c7[2] - 0.15; z < b->c7[2] + 0.05; z += 0.001) {
        double o[3] = {b->c7[0], 0, z}, fwd[3] = {1, 0, 0};
        double s = ray_far(b->trunk, b->wt, o, fwd);
        double q[3] = {o[0] + s - 0.001, 0, z};
        if (s > 0 && !inside(b->neck, b->wn, q)) vec_set(b->notch, o[0] + s, 0, z);
    }
    return b->wh && b->wn && b->wt;
}

static void standing_free(standing *b) {
    free(b->wh);
    free(b->wn);
    free(b->wt);
    model_free(b->m);
}

/* A head vertex that counts for the mesh meeting (p0 before the turn, p after it). */
typedef int (*vertex_counts)(const standing *b, const double p0[3], const double p[3]);

/* Smallest turn (deg, 0.5° steps to 90°, head and neck about C7/T1 by `turn`) at which the
 * primitives meet (prim) and a counted head vertex enters the upper trunk's mesh outside the
 * neck's (mesh). -1: none by 90°. */
static void turn_angles(const standing *b, void (*turn)(double p[3], const double c[3], double th),
                        vertex_counts counts, double *prim, double *mesh_deg) {
    *prim = *mesh_deg = -1;
    for (double deg = 0; deg <= 90 && (*prim < 0 || *mesh_deg < 0); deg += 0.5) {
        double th = deg * M_PI / 180;
        core s = b->sph;
        turn(s.a, b->c7, th);
        memcpy(s.b, s.a, sizeof s.a);
        if (*prim < 0 && sphere_capsule_gap(&s, &b->cap) <= 0) *prim = deg;
        for (int i = 0; *mesh_deg < 0 && i < b->head->surf.nv; i++) {
            double p[3];
            memcpy(p, b->wh + 3 * i, sizeof p);
            turn(p, b->c7, th);
            if (counts(b, b->wh + 3 * i, p) && inside(b->trunk, b->wt, p) && !inside(b->neck, b->wn, p))
                *mesh_deg = deg;
        }
    }
}

/* Flexion: the face below the condyles, ending no higher than 30 mm above C7/T1. */
static int face_counts(const standing *b, const double p0[3], const double p[3]) {
    return !(p0[2] > b->c0[2] || p0[0] < b->c7[0]) && p[2] <= b->c7[2] + 0.03;
}

/* Smallest forward flexion (deg; head and neck turned about C7/T1 alone, as in the NBDL run
 * where C0–C2 stays near 0° until the contact) at which the primitives meet and the meshes'
 * chin meets the exposed chest (turn_angles). */
static void meeting_angles(const standing *b, double *prim, double *mesh_deg) {
    turn_angles(b, flex_about, face_counts, prim, mesh_deg);
}

/* Lateral bend: any head vertex within the upper trunk mesh's bounding box (a cheap reject). */
static int box_counts(const standing *b, const double p0[3], const double p[3]) {
    (void)p0;
    for (int k = 0; k < 3; k++)
        if (p[k] < b->trunk_lo[k] || p[k] > b->trunk_hi[k]) return 0;
    return 1;
}

/* Smallest lateral bend (deg, to the right) at which the primitives and the meshes meet. */
static void bending_angles(const standing *b, double *prim, double *mesh_deg) {
    turn_angles(b, bend_about, box_counts, prim, mesh_deg);
}

/* The head–upper-trunk pair is active in every size (not among the pairs sim.c skips because
 * they overlap at the start), and its start clearance is positive and at most 10 mm more than
 * the meshes' own chin-to-notch distance: a clearance much larger than the meshes' would let
 * the chin into the chest before the primitives touch. Measured (session 7): F05 27.2 mm
 * (chin–notch 30.6 mm), M50 46.9 mm (48.8), M95 56.6 mm (51.5); before, F05 overlapped by
 * 9.7 mm and the pair was skipped, M50 54.3 mm, M95 65.2 mm. */
TEST(selfcontact_head_chest_pair_active_with_clearance) {
    for (int k = 0; k < 3; k++) {
        standing b;
        REQUIRE(standing_load(body_ids[k], &b));
        error e = {0};
        state *s = sim_create(b.m, &e);
        REQUIRE(s);
        int skipped = 0;
        for (int i = 0; i < s->nexcluded; i++) {
            int a = b.m->seg[s->excluded[i][0]].seg, c = b.m->seg[s->excluded[i][1]].seg;
            if ((a == SEG_HEAD && c == SEG_UPPER_TRUNK) || (c == SEG_HEAD && a == SEG_UPPER_TRUNK)) skipped = 1;
        }
        double gap = sphere_capsule_gap(&b.sph, &b.cap), dv[3];
        vec_sub(b.menton, b.notch, dv);
        double chin_notch = vec_norm(dv);
        printf("  %s: head sphere r %.4f at x %.4f z %.4f, trunk capsule r %.4f; menton x %.4f z %.4f, notch x %.4f z %.4f; "
               "start gap %.1f mm, chin-notch %.1f mm%s\n", body_ids[k], b.sph.r, b.sph.a[0], b.sph.a[2], b.cap.r,
               b.menton[0], b.menton[2], b.notch[0], b.notch[2], 1000 * gap, 1000 * chin_notch, skipped ? " (SKIPPED)" : "");
        CHECK(!skipped);
        CHECK(gap > 0);
        CHECK(gap < chin_notch + 0.010);
        sim_free(s);
        standing_free(&b);
    }
}

/* Turned about C7/T1, the primitives meet no more than 2° before and 5° after the meshes'
 * chin meets the exposed chest (at the notch). 5° at the chin's 0.1 m from C7/T1 is 9 mm of
 * chin in the chest. Measured (session 7): primitives / meshes F05 25.0° / 23.5°, M50 35.5° /
 * 34.5°, M95 38.5° / 34.0°; before: F05 skipped (overlapping at 0°), M50 40.5°, M95 44.0°. */
TEST(selfcontact_head_chest_meet_where_the_meshes_do) {
    for (int k = 0; k < 3; k++) {
        standing b;
        REQUIRE(standing_load(body_ids[k], &b));
        double prim, mdeg;
        meeting_angles(&b, &prim, &mdeg);
        printf("  %s: turned about C7/T1, the primitives meet at %.1f deg, the meshes at %.1f deg\n", body_ids[k], prim, mdeg);
        CHECK(mdeg > 15 && mdeg < 50);
        CHECK(prim >= mdeg - 2);
        CHECK(prim <= mdeg + 5);
        standing_free(&b);
    }
}

/* Bent sideways about C7/T1, the head's sphere meets the shoulder (the trunk's capsule) at most
 * 6° before and at most 3° after the head's mesh meets the trunk's: the sphere reaches as far
 * sideways as the head. Measured (session 7): primitives / meshes F05 52.5° / 58.0°, M50 62.5° /
 * 66.5°, M95 66.5° / 68.0°; with the session-6 sphere (radius the mean half-extent, 17–20 mm
 * wider than the head) F05 overlapping at 0°, M50 59.5°, M95 63.5°. */
TEST(selfcontact_head_meets_shoulder_where_the_meshes_do) {
    for (int k = 0; k < 3; k++) {
        standing b;
        REQUIRE(standing_load(body_ids[k], &b));
        double prim, mdeg;
        bending_angles(&b, &prim, &mdeg);
        printf("  %s: bent about C7/T1, the primitives meet at %.1f deg, the meshes at %.1f deg\n", body_ids[k], prim, mdeg);
        CHECK(mdeg > 40 && mdeg < 80);
        CHECK(prim >= mdeg - 6);
        CHECK(prim <= mdeg + 3);
        standing_free(&b);
    }
}

/* ---- a forced flexion ----------------------------------------------------------------------- */

/* The standing body with its upper trunk welded to a fixed rig, only the two neck joints free
 * (placeholder resistance 2 N·m/rad, 1 N·m·s/rad, no range stops) and gravity 2 g forward (none
 * down): head and neck are pulled into flexion by a known moment, Σ m·2g·(z_com − z_C7/T1) at
 * the start (F05 5.8, M50 11.2, M95 15.6 N·m); the springs alone hold it only at 49–60°, the face
 * through the chest (the pair-off runs below). Nothing but the chin on the chest stops the head. disable: the pair switched off. */
static const char *flex_case(const char *id, int disable) {
    char text[4096], file[64], dis[256] = "";
    if (disable) snprintf(dis, sizeof dis, "contact:\n  disable:\n    - {a: %s.head, b: %s.upper_trunk}\n", id, id);
    snprintf(text, sizeof text,
             "name: flex_%s\nsim: {duration_s: 1.0, dt_s: 0.0005, gravity_m_s2: [19.62, 0, 0]}\nmaterials: %s\n"
             "vehicle: {name: rig, mass_kg: 40, com_m: [0, 0, 1.0], inertia_kg_m2: [5, 5, 5]}\nmotion: {mode: fixed}\n%s"
             "occupants:\n  - name: %s\n    body: %s/configs/bodies/%s.yaml\n    position_m: [0, 0, 0]\n"
             "    fixed_segments: [upper_trunk]\n    free_joints: [head_neck, neck_upper_trunk]\n"
             "    placeholder_joints: {stiffness_Nm_per_rad: 2, damping_Nms_per_rad: 1}\noutput: {frames: false}\n",
             id, fixture_materials(), dis, id, repo_root(), id);
    snprintf(file, sizeof file, "flex_%s_%d.yaml", id, disable);
    return test_write_file(file, text);
}

typedef struct flex_result {
    double flex_deg;      /* head relative to the upper trunk, about y, deg (> 0 flexion) */
    double prim_depth;    /* sphere–capsule overlap, m (< 0: apart) */
    double mesh_depth;    /* deepest head vertex inside the trunk's exposed mesh, m */
    double chin_gap;      /* nearest head vertex outside the trunk to its surface, m (0 if inside) */
    double moment0;       /* the forward load's flexion moment about C7/T1 at the start, N·m */
    double ke;            /* kinetic energy at the end, J */
} flex_result;

static void pose(const state *s, int i, double R[9], double t[3]) {
    double q[4];
    sim_segment_pose(s, i, t, q);
    rot_from_quat(q, R);
}

static int run_flexion(const char *id, int disable, flex_result *r) {
    model *m = NULL;
    state *s = fixture_sim(flex_case(id, disable), NULL, 0, &m, NULL);
    if (!s) return 0;
    memset(r, 0, sizeof *r);
    const double *c7 = m->joint[JNT_NECK_UPPER_TRUNK].center0;
    for (int i = SEG_HEAD; i <= SEG_NECK; i++) r->moment0 += m->seg[i].mass * 19.62 * (m->seg[i].pos0[2] - c7[2]);
    int n = (int)lround(1.0 / 0.0005), ok = 1;
    for (int i = 0; i < n && ok; i++) ok = sim_step(s);
    r->ke = sim_kinetic_energy(s);
    double Rh[9], th[3], Rn[9], tn[3], Rt[9], tt[3], Rrel[9];
    pose(s, SEG_HEAD, Rh, th);
    pose(s, SEG_NECK, Rn, tn);
    pose(s, SEG_UPPER_TRUNK, Rt, tt);
    rot_mul_tn(Rt, Rh, Rrel);
    r->flex_deg = atan2(-Rrel[6], Rrel[0]) * 180 / M_PI;
    const segment_model *hd = &m->seg[SEG_HEAD], *nk = &m->seg[SEG_NECK], *ut = &m->seg[SEG_UPPER_TRUNK];
    core sph, cap;
    core_of(hd, Rh, th, &sph);
    core_of(ut, Rt, tt, &cap);
    r->prim_depth = -sphere_capsule_gap(&sph, &cap);
    double *wh = world_mesh(hd, Rh, th), *wn = world_mesh(nk, Rn, tn), *wt = world_mesh(ut, Rt, tt);
    r->chin_gap = 1e30;
    for (int i = 0; wh && wn && wt && i < hd->surf.nv; i++) {
        const double *p = wh + 3 * i;
        double d = seg_point(cap.a, cap.b, p) - cap.r;
        if (d > 0.03) continue;   /* far from the chest */
        int in = inside(ut, wt, p);
        if (in && inside(nk, wn, p)) continue;   /* under the neck, not in the exposed chest */
        double dist = surf_dist(ut, wt, p);
        if (in && dist > r->mesh_depth) r->mesh_depth = dist;
        if (in) r->chin_gap = 0;
        else if (dist < r->chin_gap) r->chin_gap = dist;
    }
    free(wh);
    free(wn);
    free(wt);
    fixture_free(s, m);
    return ok;
}

/* With the pair on, the head comes to rest on the chest: the primitives touching (at most 5 mm
 * into each other: the head-on-trunk contact's stiffness carries the load), the meshes' chin
 * within 10 mm of the chest and at most 5 mm into it, and the head flexed 20–75° on the trunk (a
 * neck's passive flexion range plus the contact's give). With the pair disabled the same load
 * puts the head through the chest (the meshes more than 20 mm into each other). Measured
 * (session 7), pair on: F05 / M50 / M95 at rest at 24.4° / 35.4° / 35.7°, primitives 0.4–0.5 mm
 * into each other, the meshes touching (< 0.1 mm); pair off: 48.6° / 55.0° / 59.5°, the face
 * 27 / 35 / 48 mm into the chest. */
TEST(selfcontact_forced_flexion_stops_chin_on_chest) {
    for (int k = 0; k < 3; k++) {
        flex_result on, off;
        REQUIRE(run_flexion(body_ids[k], 0, &on));
        REQUIRE(run_flexion(body_ids[k], 1, &off));
        printf("  %s: moment %.1f N·m; pair on: flexion %.1f deg, primitives %.1f mm in, meshes %.1f mm in, chin gap %.1f mm, "
               "KE %.2g J; pair off: flexion %.1f deg, meshes %.1f mm in\n", body_ids[k], on.moment0, on.flex_deg,
               1000 * on.prim_depth, 1000 * on.mesh_depth, 1000 * on.chin_gap, on.ke, off.flex_deg, 1000 * off.mesh_depth);
        CHECK(on.prim_depth > -0.001 && on.prim_depth < 0.005);
        CHECK(on.mesh_depth < 0.005);
        CHECK(on.chin_gap < 0.010);
        CHECK(on.flex_deg > 20 && on.flex_deg < 75);
        CHECK(off.mesh_depth > 0.020 || off.flex_deg > 90);
    }
}
