/* test_contact_ripple.c — is the head-contact force steady when the load on the head is steady?
 * A mesh head (the 1280-triangle icosphere of test_head_contact_step, the M50 head's semi-axes)
 * is pressed by a constant force onto a box (the B-pillar trim, the foam head restraint), face
 * or edge, held by a slider on a carrier that slides it along the box; the contact force is read
 * per step as a run writes it (contact_geom_sum, the head_contact.csv force).
 *
 * Why (issue 14, "no numerical spikes"; session 6's note: the B-pillar/head-restraint force
 * ripples from step to step by 250–600 N). Measured here with ODE's points (mesh_box_segments = 0,
 * the law before): ODE's trimesh–box collider picks per triangle the axis of least overlap, which
 * near a box edge flips between the two faces (the deepest points of a head 27 mm into the foam
 * switch from the face normal (1, 0, 0) to the top face's (0, 0, 1) from one step to the next),
 * and the deepest share then sends an eighth of the pair's force along the other face: under a
 * steady 400 N the force changed by up to 130–150 N in one step. With the mesh–box pair law
 * (contact.h, MESH ON A BOX: one contact from the clipped intersection, normal and depth
 * continuous in the pose) the largest step change is 0.1 N on the face and 14 N on the edge
 * (a faceted mesh sliding over an edge). */
#include "fixture.h"
#include "test.h"

#include "base/mem.h"
#include "engine/contact.h"
#include "engine/material.h"

#include <math.h>
#include <ode/ode.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HEAD_KG 3.984    /* configs/bodies/m50.yaml */
#define HEAD_AX 0.098    /* ellipsoid semi-axes, m (head length 0.197, breadth 0.152, height 0.232, halved) */
#define HEAD_AY 0.076
#define HEAD_AZ 0.116

/* One press: the box (0 pillar trim, 1 foam head restraint), face (0) or edge (1), the head a mesh
 * of `level` (or its sphere of radius HEAD_AX when level < 0), the load in N, the slide speed
 * along the box (m/s, from 0.1 s), the segments that take the pair law, the step h. */
typedef struct press_case {
    int foam, edge, level;
    double load_N, slide_m_s;
    uint64_t mesh_box_segments;
    double h;
    int frictionless;   /* 1: μ = 0 on both sides (the slider alone takes the tangential load) */
} press_case;

typedef struct press_result {
    double mean_fu_N;     /* mean contact force against the load direction over 0.15–0.3 s */
    double max_step_N;    /* largest |ΔF| between consecutive steps (F = |force|) */
    double rms_step_N;    /* rms of ΔF */
    double mean_depth_m;  /* mean deepest depth of the head's contacts */
    double mean_f_N;      /* mean |F| */
    double mean_fn_N;     /* mean force along the pair's normal(s) (contact_pair_sum.normal_N) */
    int nmin, nmax;       /* contact points per step */
    long allocs;          /* allocations by the contact functions over the window (ODE's counted) */
    int ok;               /* in contact at every step of the window */
} press_result;

static press_result press(const press_case *pc) {
    press_result res = {.nmin = 1 << 30};
    mem_hook_ode();
    dInitODE2(0);
    dRandSetSeed(12345);
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, 0);
    dWorldSetQuickStepNumIterations(w, 30);
    dWorldSetContactSurfaceLayer(w, 0.001);
    dSpaceID sp = dHashSpaceCreate(0);
    /* the case's materials (configs/materials.yaml), as in test_head_contact_step */
    material m[2];
    m[0] = (material){.law = MATERIAL_LINEAR, .k = 3.7e6, .c = 1230, .mu = 0.4};
    snprintf(m[0].name, sizeof m[0].name, "scalp");
    m[1] = pc->foam ? (material){.law = MATERIAL_LINEAR, .k = 1.5e4, .c = 330, .mu = 0.5}
                    : (material){.law = MATERIAL_LINEAR, .k = 2.0e5, .c = 570, .mu = 0.3};
    snprintf(m[1].name, sizeof m[1].name, "%s", pc->foam ? "foam" : "trim");
    if (pc->frictionless) m[0].mu = m[1].mu = 0;
    error e = {0};
    material_table *mt = material_table_create(m, 2, NULL, 0, &e);
    contact_config cfg;
    contact_config_default(&cfg);
    cfg.mesh_box_segments = pc->mesh_box_segments;
    contact_sys *cs = mt ? contact_sys_create(w, mt, &cfg, &e) : NULL;
    if (!cs) {
        test_fail(__FILE__, __LINE__, "%s", e.msg);
        return res;
    }
    /* the box, its long axis t (the slide), the load direction u (into the box) and the aim */
    const double a = 23 * M_PI / 180;
    double size[3], rx, u[3], aim[3];
    if (!pc->foam) {
        size[0] = 0.1, size[1] = 0.08, size[2] = 0.46, rx = a;
        if (pc->edge) {   /* the bisector of the x face and the rotated y face */
            u[0] = -M_SQRT1_2, u[1] = -M_SQRT1_2 * cos(a), u[2] = -M_SQRT1_2 * sin(a);
            aim[0] = 0.05, aim[1] = 0.04 * cos(a), aim[2] = 0.04 * sin(a);
        } else {
            u[0] = -1, u[1] = 0, u[2] = 0, aim[0] = 0.05, aim[1] = 0.01, aim[2] = 0.03;
        }
    } else {
        size[0] = 0.1, size[1] = 0.26, size[2] = 0.2, rx = 0;
        if (pc->edge) {   /* obliquely onto the inboard edge, as in the aware rollover at 0.14 s */
            double l = sqrt(0.09 + 0.954 * 0.954);
            u[0] = -0.3 / l, u[1] = 0.954 / l, u[2] = 0, aim[0] = 0.05, aim[1] = -0.13, aim[2] = 0.05;
        } else {
            u[0] = -1, u[1] = 0, u[2] = 0, aim[0] = 0.05, aim[1] = 0.01, aim[2] = 0.03;
        }
    }
    const double t_dir[3] = {0, -sin(rx), cos(rx)};
    dGeomID bx = dCreateBox(sp, size[0], size[1], size[2]);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 1, 0, 0, rx);
    dGeomSetRotation(bx, R);
    contact_geom db = {.kind = CONTACT_SURFACE, .owner = 0, .material = 1};
    snprintf(db.name, sizeof db.name, "box");
    int bi = contact_add_geom(cs, bx, &db, &e);
    /* the head, touching 0.5 mm deep at the aim */
    fixture_tmesh tm = {0};
    dGeomID g;
    double sup = HEAD_AX;
    if (pc->level >= 0) {
        fixture_icosphere(&tm, pc->level, HEAD_AX, HEAD_AY, HEAD_AZ);
        g = dCreateTriMesh(sp, tm.data, NULL, NULL, NULL);
        sup = -1e9;
        for (int i = 0; i < tm.nv; i++)
            sup = fmax(sup, tm.v[3 * i] * u[0] + tm.v[3 * i + 1] * u[1] + tm.v[3 * i + 2] * u[2]);
    } else {
        g = dCreateSphere(sp, HEAD_AX);
    }
    dBodyID b = dBodyCreate(w);
    dMass ms;
    dMassSetSphereTotal(&ms, HEAD_KG, HEAD_AX);
    dBodySetMass(b, &ms);
    double p0[3];
    for (int k = 0; k < 3; k++) p0[k] = aim[k] - (sup - 0.0005) * u[k];
    dBodySetPosition(b, p0[0], p0[1], p0[2]);
    dGeomSetBody(g, b);
    contact_geom dh = {.kind = CONTACT_SEGMENT, .owner = 0, .occupant = 0, .material = 0};
    snprintf(dh.name, sizeof dh.name, "head");
    int hi = contact_add_geom(cs, g, &dh, &e);
    /* the carrier (kinematic) and the slider: the head moves only along u relative to it */
    dBodyID carrier = dBodyCreate(w);
    dBodySetKinematic(carrier);
    dBodySetPosition(carrier, p0[0], p0[1], p0[2]);
    dJointID sl = dJointCreateSlider(w, 0);
    dJointAttach(sl, b, carrier);
    dJointSetSliderAxis(sl, u[0], u[1], u[2]);
    double prev = NAN, s_fu = 0, s_f = 0, s_fn = 0, s_d = 0, s_df2 = 0;
    int cnt = 0, cntd = 0, steady = 1;
    int n_steps = (int)(0.3 / pc->h + 0.5);
    for (int i = 0; i < n_steps; i++) {
        double t = i * pc->h, load = pc->load_N * (t < 0.02 ? t / 0.02 : 1);
        double vs = t >= 0.1 ? pc->slide_m_s : 0;
        dBodySetLinearVel(carrier, vs * t_dir[0], vs * t_dir[1], vs * t_dir[2]);
        dBodyAddForce(b, load * u[0], load * u[1], load * u[2]);
        long a0 = mem_count();
        contact_collide(cs, sp, pc->h);
        long a1 = mem_count();
        dWorldQuickStep(w, pc->h);
        long a2 = mem_count();
        contact_measure(cs);
        contact_geom_sum s;
        contact_geom_sum_get(cs, hi, &s);
        const contact_pair_sum *ps = contact_pair_find(cs, hi, bi);
        double fn = ps ? ps->normal_N : 0;
        contact_clear(cs);
        if (t >= 0.15) res.allocs += (a1 - a0) + (mem_count() - a2);
        double f = sqrt(s.force_w[0] * s.force_w[0] + s.force_w[1] * s.force_w[1] + s.force_w[2] * s.force_w[2]);
        double fu = -(s.force_w[0] * u[0] + s.force_w[1] * u[1] + s.force_w[2] * u[2]);
        if (t >= 0.15) {
            if (!isnan(prev)) {
                double df = f - prev;
                s_df2 += df * df;
                res.max_step_N = fmax(res.max_step_N, fabs(df));
                cntd++;
            }
            s_fu += fu;
            s_f += f;
            s_fn += fn;
            s_d += s.max_depth_m;
            cnt++;
            if (s.n < res.nmin) res.nmin = s.n;
            if (s.n > res.nmax) res.nmax = s.n;
            steady &= s.n > 0;
            prev = f;
        }
    }
    res.mean_fu_N = s_fu / cnt;
    res.mean_f_N = s_f / cnt;
    res.mean_fn_N = s_fn / cnt;
    res.mean_depth_m = s_d / cnt;
    res.rms_step_N = sqrt(s_df2 / cntd);
    res.ok = steady && cnt > 0 && cntd > 0;
    contact_sys_free(cs);
    dSpaceDestroy(sp);   /* destroys the geoms before their mesh data */
    dWorldDestroy(w);
    material_table_free(mt);
    dCloseODE();
    if (pc->level >= 0) fixture_tmesh_free(&tm);
    return res;
}

static const char *press_name(const press_case *pc) {
    static const char *names[2][2] = {{"pillar face", "pillar edge"}, {"head restraint face", "head restraint edge"}};
    return names[pc->foam][pc->edge];
}

static void press_note(const press_case *pc, const press_result *r) {
    printf("  note: %s %s, %.0f N sliding at %.1f m/s, %s, h %.3g ms: mean force against the load %.1f N, "
           "step change rms %.2f N, largest %.2f N, %d..%d points, depth %.2f mm\n",
           pc->level >= 0 ? "mesh head on the" : "sphere head on the", press_name(pc), pc->load_N,
           pc->slide_m_s, pc->mesh_box_segments ? "pair law" : "ODE's points", 1e3 * pc->h,
           r->mean_fu_N, r->rms_step_N, r->max_step_N, r->nmin, r->nmax, 1e3 * r->mean_depth_m);
}

/* The bound: under a steady load the force should not change at all. A step change of 5 % of the
 * load is what a faceted mesh (1 cm facets) sliding over a box edge was measured to stay under
 * with the pair law (3.5 % on the foam's edge; 0.03 % on faces), and what ODE's points exceed
 * by 3–7 times on the foam (130–150 N at 400 N). The mean must carry the load within 2 %
 * (sliding over the edge moves the head along the load by the mesh's facets). */
#define RIPPLE_STEP_MAX 0.05

TEST(contact_ripple_mesh_head_steady_press_pair_law) {
    for (int foam = 0; foam < 2; foam++)
        for (int edge = 0; edge < 2; edge++) {
            press_case pc = {.foam = foam, .edge = edge, .level = 3, .load_N = foam ? 400 : 1000,
                             .slide_m_s = 0.3, .mesh_box_segments = CONTACT_MESH_BOX_HEAD, .h = 5e-4};
            press_result r = press(&pc);
            press_note(&pc, &r);
            REQUIRE(r.ok);
            CHECK(r.nmax == 1);
            CHECK(r.allocs == 0);   /* the pair law allocates nothing per step */
            CHECK_REL(r.mean_fu_N, pc.load_N, 0.02);
            CHECK(r.max_step_N < RIPPLE_STEP_MAX * pc.load_N);
        }
}

/* The rig can fail: with ODE's points (the law before) the foam head restraint's face and edge
 * ripple beyond the bound under the same steady press. */
TEST(contact_ripple_ode_points_exceed_the_bound) {
    for (int edge = 0; edge < 2; edge++) {
        press_case pc = {.foam = 1, .edge = edge, .level = 3, .load_N = 400, .slide_m_s = 0.3,
                         .mesh_box_segments = 0, .h = 5e-4};
        press_result r = press(&pc);
        press_note(&pc, &r);
        REQUIRE(r.ok);
        CHECK(r.nmax > 1);
        CHECK(r.max_step_N > RIPPLE_STEP_MAX * pc.load_N);
    }
}

/* The closed form of the pair law under a known load, at rest (no slide, frictionless: the
 * slider alone takes what is not along the pair normal): the force along the normal is the
 * spring's, F_n = k·δ within 0.5 % (linear pair, k the series scalp–trim or scalp–foam stiffness
 * of material_pair_params), for the mesh and for the sphere (ODE's sphere–box, the control); on a
 * face the depth is the deepest vertex's and F_n carries the load, k·δ = load within 0.5 %. At h
 * and h/2: the rest does not depend on the step, and it is still (step changes below 0.1 %). */
TEST(contact_ripple_press_at_rest_closed_form) {
    for (int foam = 0; foam < 2; foam++)
        for (int edge = 0; edge < 2; edge++)
            for (int level = -1; level <= 3; level += 4)
                for (int half = 0; half < 2; half++) {
                    press_case pc = {.foam = foam, .edge = edge, .level = level, .load_N = foam ? 400 : 1000,
                                     .slide_m_s = 0, .mesh_box_segments = CONTACT_MESH_BOX_HEAD,
                                     .h = half ? 2.5e-4 : 5e-4, .frictionless = 1};
                    /* the pair's series stiffness (material_pair_params of the same materials) */
                    material m[2];
                    m[0] = (material){.law = MATERIAL_LINEAR, .k = 3.7e6, .c = 1230};
                    m[1] = (material){.law = MATERIAL_LINEAR, .k = foam ? 1.5e4 : 2.0e5, .c = foam ? 330 : 570};
                    snprintf(m[0].name, sizeof m[0].name, "a");
                    snprintf(m[1].name, sizeof m[1].name, "b");
                    error e = {0};
                    material_table *mt = material_table_create(m, 2, NULL, 0, &e);
                    REQUIRE(mt);
                    double k = material_pair_params(mt, 0, 1)->k;
                    material_table_free(mt);
                    press_result r = press(&pc);
                    press_note(&pc, &r);
                    printf("  note:   k delta %.2f N, normal force %.2f N, |F| %.2f N\n", k * r.mean_depth_m,
                           r.mean_fn_N, r.mean_f_N);
                    REQUIRE(r.ok);
                    CHECK_REL(r.mean_fu_N, pc.load_N, 0.005);
                    CHECK_REL(k * r.mean_depth_m, r.mean_fn_N, 0.005);
                    if (!edge) CHECK_REL(k * r.mean_depth_m, pc.load_N, 0.005);
                    CHECK(r.max_step_N < 1e-3 * pc.load_N);
                }
}

/* The case key reaches the engine: the shipped rig's trailing head on door_front_r (first touch
 * 0.2815 s, a 1040 N pulse) with `contact.head_on_box` points and pair, written every 0.25 ms
 * step. Measured: the largest second difference of force_N inside the pulse (the first touch's
 * damper jump c·v excluded: all of the five samples around it in contact) is 210.5 N with ODE's
 * points and 6.8 N with the pair law; the peaks are 1039.9 and 1046.0 N. */
static double rig_ripple_N(const char *mode, const char *out, double *peak_N) {
    char set[64];
    snprintf(set, sizeof set, "contact.head_on_box=%s", mode);
    *peak_N = NAN;
    if (fixture_run_case("cases/rig_pure_roll_aware.yaml", out, set, "sim.duration_s=0.32",
                         "sim.output_rate_hz=4000", NULL) != 0)
        return NAN;
    /* force_N is the second column; the last (surface) is text, so the file is read by line */
    char path[1200], line[512];
    snprintf(path, sizeof path, "%s/%s/head_contact_trailing.csv", test_tmpdir(), out);
    FILE *fp = fopen(path, "r");
    if (!fp) return NAN;
    static double f[4096];
    int n = 0;
    if (fgets(line, sizeof line, fp))
        while (n < 4096 && fgets(line, sizeof line, fp)) {
            const char *c = strchr(line, ',');
            f[n++] = c ? atof(c + 1) : NAN;
        }
    fclose(fp);
    double d2max = -1, peak = 0;
    for (int i = 0; i < n; i++) {
        if (f[i] > peak) peak = f[i];
        if (i < 3 || i + 1 >= n) continue;
        int inside = 1;
        for (int j = i - 3; j <= i + 1; j++) inside &= f[j] > 0;
        double d2 = fabs(f[i + 1] - 2 * f[i] + f[i - 1]);
        if (inside && d2 > d2max) d2max = d2;
    }
    *peak_N = peak;
    return d2max;
}

TEST(contact_ripple_case_key_smooths_the_rig_head_pulse) {
    double peak_points, peak_pair;
    double r_points = rig_ripple_N("points", "ripple_points", &peak_points);
    double r_pair = rig_ripple_N("pair", "ripple_pair", &peak_pair);
    printf("  note:   rig trailing head: second difference %.1f N (points), %.1f N (pair); peaks %.1f, %.1f N\n",
           r_points, r_pair, peak_points, peak_pair);
    REQUIRE(peak_points > 500 && peak_pair > 500);   /* the pulse is there in both */
    CHECK(r_points > 100);     /* ODE's points ripple (so the check below can fail) */
    CHECK(r_pair < 30);        /* the pair law: under 3 % of the pulse */
    CHECK_REL(peak_pair, peak_points, 0.05);
}
