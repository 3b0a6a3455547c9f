/* body.c — the human body model: 15 segments from meshes, 14 joints, the initial posture.
 *
 * Meshes and joint centres are given in the body frame in the standing reference posture
 * (x forward, y left, z up, origin on the floor between the heels). Each segment becomes a
 * rigid body at its centre of mass, with the mesh's inertia scaled to the segment mass and the
 * body's local axes parallel to the body frame's in the reference posture.
 *
 * Initial posture: each joint's angles [flexion, lateral, axial] (deg in the config) rotate the
 * child about the joint centre relative to its parent, R_child = R_parent · R_rel(q), with R_rel
 * the joint module's swing-twist rotation and anatomical signs (joint.h), so the angles the run
 * measures at t = 0 are exactly the posture given.
 */
#include <math.h>
#include <string.h>

#include "base/mem.h"
#include "user/model.h"
#include "user/jointcfg.h"
#include "user/placement.h"
#include "base/rot.h"

/* Joints in an order where every parent segment is placed before its child. */
static const int joint_order[ANATOMY_NJOINT] = {3, 2, 1, 0, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};

static const float skin_color[4] = {0.86f, 0.70f, 0.60f, 1.0f};

int body_segment_index(const char *name) {
    for (int i = 0; i < ANATOMY_NSEG; i++)
        if (strcmp(anatomy_segment_names[i], name) == 0) return i;
    return -1;
}

int body_joint_index(const char *name) {
    for (int i = 0; i < ANATOMY_NJOINT; i++)
        if (strcmp(anatomy_joint_names[i], name) == 0) return i;
    return -1;
}

void body_joint_rotation(int joint, const double q[3], double R[9]) {
    joint_def d;
    static const double origin[3] = {0, 0, 0};
    joint_def_init(&d, joint_info_find(anatomy_joint_names[joint]), origin);
    joint_rotation_from_angles(&d, q, R);
}

/* A contact capsule follows the surface, not its envelope: the enclosing fit (largest distance
 * from the axis) reaches through the buttock and calf bulges by centimetres, so the radius is
 * the mean distance of the surface's vertices from the axis, and the length keeps the two tips
 * at the surface's extremes along the axis. */
static void capsule_mean_radius(const mesh *m, mesh_fit *f) {
    const double ax[3] = {f->rot[2], f->rot[5], f->rot[8]};
    double sum = 0, lo = 1e30, hi = -1e30;
    for (int i = 0; i < m->nv; i++) {
        double d[3] = {m->v[3 * i] - f->centre[0], m->v[3 * i + 1] - f->centre[1], m->v[3 * i + 2] - f->centre[2]};
        double a = vec_dot(d, ax), r2 = vec_dot(d, d) - a * a;
        sum += sqrt(r2 > 0 ? r2 : 0);
        if (a < lo) lo = a;
        if (a > hi) hi = a;
    }
    double r = m->nv ? sum / m->nv : f->radius;
    f->radius = r;
    f->length = hi - lo - 2 * r > 0 ? hi - lo - 2 * r : 0;
    for (int k = 0; k < 3; k++) f->centre[k] += 0.5 * (hi + lo) * ax[k];
}

/* The thorax's capsule runs across the shoulders. mesh_fit_capsule lays a capsule along the
 * axis of least inertia, which for a thorax flips with its proportions: M50's and M95's upper
 * trunks are broader than tall (least inertia about the body's y: a capsule across the
 * shoulders, its top at the jugular notch, its front on the sternum), F05's is about as tall as
 * broad (least inertia 19° from the vertical), so her capsule stood upright, its top cap 1.31 m
 * high, 50 mm above the notch, reaching the chin (the head's sphere overlapped it in the
 * standing posture by 9.7 mm, so the head–chest pair was skipped), while its 95 mm radius fell
 * 31 mm short of her half chest breadth (126 mm). The law: the capsule lies along the principal
 * axis nearest the body's left–right axis (y of the reference posture), through the centre of
 * the principal box; its radius and length follow the surface (capsule_mean_radius). For M50
 * and M95 that is the least-inertia axis itself (their fit is unchanged). */
static void capsule_across_shoulders(const mesh *m, mesh_fit *f) {
    mesh_fit box;
    if (!mesh_fit_box(m, &box)) return;
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (fabs(box.rot[3 + i]) > fabs(box.rot[3 + k])) k = i;
    /* local (x, y, z) = (e_{k+1}, e_{k+2}, e_k): a cyclic permutation keeps det +1 */
    for (int j = 0; j < 3; j++) {
        f->rot[3 * j] = box.rot[3 * j + (k + 1) % 3];
        f->rot[3 * j + 1] = box.rot[3 * j + (k + 2) % 3];
        f->rot[3 * j + 2] = box.rot[3 * j + k];
    }
    memcpy(f->centre, box.centre, sizeof box.centre);
}

/* The head's sphere touches the chin and reaches as far sideways as the head. The fitted sphere
 * (centre of the principal box, radius the mean half-extent: 0.094 / 0.105 / 0.111 m for F05 /
 * M50 / M95) left the chin (menton) 8.5–9.8 mm outside it, so it met the trunk's capsule 6–10°
 * (turned about C7/T1) after the meshes' chin met the chest, and it reached 17–20 mm beyond the
 * sides of the head, so in lateral flexion it met the shoulder 4.5–7° before the head's mesh did
 * (M95, M50; F05's overlapped her capsule) (tests/test_selfcontact.c). The law: the radius is the head's half-breadth (half its extent
 * along y, the ears included), r = (y_max − y_min)/2, and the centre lies on the line from the
 * box centre c to the menton m, one radius from m: c' = m + r·(c − m)/|c − m|, so the sphere
 * passes through the menton. The menton is the lowest vertex in front of the occipital
 * condyles (oc, local coordinates of the head; x forward, y left, z up in the reference
 * posture). The sphere then leaves the top and back of the cranium uncovered (6–7 cm and 2–3 cm
 * for M50): self contact there (the head on its own upper back in extension) is not reached
 * within 120° of extension by either the meshes or the primitives. */
static void sphere_through_chin(const mesh *m, const double oc[3], mesh_fit *f) {
    int lo = -1;
    for (int i = 0; i < m->nv; i++)
        if (m->v[3 * i] > oc[0] && (lo < 0 || m->v[3 * i + 2] < m->v[3 * lo + 2])) lo = i;
    if (lo < 0) return;
    double ylo = m->v[1], yhi = m->v[1];
    for (int i = 1; i < m->nv; i++) {
        ylo = fmin(ylo, m->v[3 * i + 1]);
        yhi = fmax(yhi, m->v[3 * i + 1]);
    }
    f->radius = 0.5 * (yhi - ylo);
    double d[3];
    vec_sub(f->centre, m->v + 3 * lo, d);
    double n = vec_norm(d);
    if (!(n > 0)) return;
    for (int k = 0; k < 3; k++) f->centre[k] = m->v[3 * lo + k] + f->radius * d[k] / n;
}

static void read_color(const cfg_node *n, const char *key, const float def[4], float out[4]) {
    const cfg_node *c = cfg_get(n, key);
    for (int i = 0; i < 4; i++) out[i] = def[i];
    if (!c) return;
    for (int i = 0; i < c->n && i < 4; i++) out[i] = (float)cfg_node_num(cfg_item(c, i));
}

/* Loads one segment's mesh (reference posture, m) into out. */
static int load_segment_mesh(const cfg_node *body, const cfg_node *sn, const char *segname, mesh *out, error *e) {
    mesh_load_opts opts = {0};
    const cfg_node *sc = cfg_get(sn, "mesh_scale");
    opts.scale = sc ? cfg_node_num(sc) : cfg_num(body, "mesh_scale");
    const cfg_node *path = cfg_get(sn, "mesh");
    if (!path) path = cfg_get(body, "mesh");
    if (!path) return cfg_error(e, sn, NULL, "no mesh: give segments.%s.mesh or a whole-body mesh", segname);
    cfg_vec3(sn, "mesh_rotation_deg", opts.rpy_deg);
    cfg_vec3(sn, "mesh_translation_m", opts.translate_m);
    const cfg_node *mn = cfg_get(sn, "mesh_name");
    const char *name = mn ? mn->str : (cfg_get(sn, "mesh") ? NULL : segname);
    error me = {0};
    if (!mesh_load_one(path->str, name, &opts, out, &me)) {
        return cfg_error(e, path, NULL, "%s", me.msg);
    }
    return 1;
}

int body_build(model *m, int k, const cfg_node *occ, error *e) {
    occupant_model *o = &m->occ[k];
    const cfg_node *body = cfg_get(occ, "body");
    const cfg_node *segs = cfg_get(body, "segments");
    const cfg_node *joints = cfg_get(body, "joints");
    snprintf(o->name, sizeof o->name, "%s", cfg_str(occ, "name"));
    snprintf(o->body_name, sizeof o->body_name, "%s", cfg_str(body, "name"));
    o->seg0 = m->nseg;
    o->joint0 = m->njoint;
    if (m->nseg + ANATOMY_NSEG > MODEL_MAX_SEGMENTS) return cfg_error(e, occ, NULL, "too many segments");

    /* Every segment and joint must be given (names were checked by validation). */
    for (int s = 0; s < ANATOMY_NSEG; s++)
        if (!cfg_get(segs, anatomy_segment_names[s]))
            return cfg_error(e, segs, NULL, "segment '%s' is missing (a body has all 15 segments)", anatomy_segment_names[s]);
    for (int j = 0; j < ANATOMY_NJOINT; j++)
        if (!cfg_get(joints, anatomy_joint_names[j]))
            return cfg_error(e, joints, NULL, "joint '%s' is missing (a body has all 14 joints)", anatomy_joint_names[j]);

    /* Meshes, mass properties (reference posture) and contact geoms. */
    double com_ref[ANATOMY_NSEG][3];
    double density = cfg_num(body, "density_kg_m3");
    for (int s = 0; s < ANATOMY_NSEG; s++) {
        segment_model *sm = &m->seg[o->seg0 + s];
        const cfg_node *sn = cfg_get(segs, anatomy_segment_names[s]);
        memset(sm, 0, sizeof *sm);
        m->nseg++;   /* counted now so model_free frees a partly built segment */
        snprintf(sm->name, sizeof sm->name, "%s.%s", cfg_str(occ, "name"), anatomy_segment_names[s]);
        sm->occupant = k;
        sm->seg = s;
        if (!load_segment_mesh(body, sn, anatomy_segment_names[s], &sm->surf, e)) return 0;
        char what[600];
        const cfg_node *mp = cfg_get(sn, "mesh") ? cfg_get(sn, "mesh") : cfg_get(body, "mesh");
        snprintf(what, sizeof what, "segment %s (%s)", anatomy_segment_names[s], mp ? mp->str : "?");
        error me = {0};
        if (!mesh_require_solid(&sm->surf, what, &me)) return cfg_error(e, sn, NULL, "%s", me.msg);
        mesh_props p;
        if (!mesh_mass_props(&sm->surf, density, &p) || !(p.volume > 0))
            return cfg_error(e, sn, NULL, "the mesh of %s has no positive volume", anatomy_segment_names[s]);
        const cfg_node *mk = cfg_get(sn, "mass_kg");
        if (mk) mesh_props_scale_to_mass(&p, cfg_node_num(mk));
        sm->mass = p.mass;
        /* a segment lighter than 50 g (e.g. a mesh scaled to nothing) makes the joint
         * equations singular: refused here with its position, not by an assertion later */
        if (!(sm->mass >= 0.05) || !(sm->mass <= 200))
            return cfg_error(e, mk ? mk : sn, mk ? NULL : "mesh", "segment %s has a mass of %g kg (%s): expected 0.05 to 200 kg",
                             anatomy_segment_names[s], sm->mass, mk ? "given" : "its mesh volume times density_kg_m3");
        memcpy(sm->inertia, p.inertia, sizeof p.inertia);
        memcpy(com_ref[s], p.com, sizeof p.com);
        /* Local surface: origin at the COM, axes of the body frame. */
        for (int i = 0; i < sm->surf.nv; i++)
            for (int c = 0; c < 3; c++) sm->surf.v[3 * i + c] -= p.com[c];
        sm->geom = (geom_kind)cfg_enum(sn, "geom");
        if (sm->geom == GEOM_MESH && s != SEG_HEAD && cfg_enum(occ, "mesh_geoms") == 1)
            sm->geom = (s == SEG_FOOT_L || s == SEG_FOOT_R) ? GEOM_BOX : GEOM_CAPSULE;
        /* the primitive: the geom itself, or for a mesh geom a sphere (head) or capsule */
        sm->prim = sm->geom != GEOM_MESH ? sm->geom : s == SEG_HEAD ? GEOM_SPHERE : GEOM_CAPSULE;
        mesh_fit fit;
        rot_identity(sm->geom_R);
        int ok = 1;
        switch (sm->prim) {
        case GEOM_MESH: break;
        case GEOM_SPHERE:
            ok = mesh_fit_sphere(&sm->surf, &fit);
            if (ok && s == SEG_HEAD) {
                double oc[3];
                cfg_vec3(cfg_get(joints, anatomy_joint_names[JNT_HEAD_NECK]), "center_m", oc);
                vec_sub(oc, p.com, oc);
                sphere_through_chin(&sm->surf, oc, &fit);
            }
            sm->geom_dims[0] = fit.radius;
            break;
        case GEOM_CAPSULE:
            ok = mesh_fit_capsule(&sm->surf, &fit);
            if (ok && s == SEG_UPPER_TRUNK) capsule_across_shoulders(&sm->surf, &fit);
            if (ok) capsule_mean_radius(&sm->surf, &fit);
            sm->geom_dims[0] = fit.radius;
            sm->geom_dims[1] = fit.length;
            break;
        case GEOM_BOX: ok = mesh_fit_box(&sm->surf, &fit); memcpy(sm->geom_dims, fit.size, sizeof fit.size); break;
        }
        if (!ok) return cfg_error(e, sn, "geom", "could not fit a primitive to the mesh of %s", anatomy_segment_names[s]);
        memcpy(sm->geom_pos, fit.centre, sizeof fit.centre);
        memcpy(sm->geom_R, fit.rot, sizeof fit.rot);
        snprintf(sm->material, sizeof sm->material, "%s", cfg_str(sn, "material"));
        read_color(sn, "color", skin_color, sm->color);
        o->mass += sm->mass;
    }

    /* body.mass_kg, when given, must be what the segments add up to (it is not applied) */
    const cfg_node *bm = cfg_get(body, "mass_kg");
    if (bm && fabs(cfg_node_num(bm) - o->mass) > 0.05 * o->mass)
        return cfg_error(e, bm, NULL, "expected the sum of the segment masses, %.1f kg (within 5 %%), found %g kg: "
                         "body.mass_kg describes the body, the segments' masses and meshes define it", o->mass,
                         cfg_node_num(bm));

    /* Initial posture: world transform (R, t) of each segment, world = R·p_ref + t. */
    double Rw[ANATOMY_NSEG][9], tw[ANATOMY_NSEG][3], Rocc[9], pocc[3];
    double rpy[3];
    cfg_vec3(occ, "rotation_deg", rpy);
    if (!placement_origin(m->cfg->root, occ, pocc, e)) return 0;   /* seat or position_m (user/placement.h) */
    /* the placement is in the vehicle frame, which starts at the vehicle's initial pose */
    double Rl[9], pl[3];
    rot_from_rpy_deg(rpy, Rl);
    rot_mul(m->veh.R0, Rl, Rocc);
    rot_apply(m->veh.R0, pocc, pl);
    vec_add(pl, m->veh.pos0, pocc);
    memcpy(Rw[SEG_LOWER_TRUNK], Rocc, sizeof Rocc);
    memcpy(tw[SEG_LOWER_TRUNK], pocc, sizeof pocc);
    const cfg_node *posture = cfg_get(occ, "posture");
    const cfg_node *ph = cfg_get(occ, "placeholder_joints");
    const cfg_node *free_list = cfg_get(occ, "free_joints");
    o->active_joints = cfg_get(occ, "joint_model") != NULL;
    const cfg_node *fixed = cfg_get(occ, "fixed_segments");
    o->fixed_mask = 0;
    for (int i = 0; i < cfg_len(fixed); i++) {
        int si = body_segment_index(cfg_item(fixed, i)->str);
        if (si < 0) return cfg_error(e, cfg_item(fixed, i), NULL, "unknown segment \"%s\"", cfg_item(fixed, i)->str);
        o->fixed_mask |= 1u << si;
    }
    if (!jointcfg_awareness(occ, &o->aw, e)) return 0;
    for (int oi = 0; oi < ANATOMY_NJOINT; oi++) {
        int j = joint_order[oi];
        joint_model *jm = &m->joint[o->joint0 + j];
        memset(jm, 0, sizeof *jm);
        int p = anatomy_joint_parent[j], c = anatomy_joint_child[j];
        double cj[3];
        cfg_vec3(cfg_get(joints, anatomy_joint_names[j]), "center_m", cj);
        const cfg_node *pn = posture ? cfg_get(posture, anatomy_joint_names[j]) : NULL;
        if (pn && pn->n > anatomy_joint_ndof[j])
            return cfg_error(e, pn, NULL, "joint %s has %d degree(s) of freedom, found %d angles",
                             anatomy_joint_names[j], anatomy_joint_ndof[j], pn->n);
        for (int d = 0; d < 3; d++)
            jm->posture_rad[d] = pn && d < pn->n ? cfg_node_num(cfg_item(pn, d)) * ROT_DEG : 0.0;
        double Rrel[9], a[3], b[3];
        body_joint_rotation(j, jm->posture_rad, Rrel);
        rot_mul(Rw[p], Rrel, Rw[c]);
        rot_apply(Rw[p], cj, a);
        rot_apply(Rw[c], cj, b);
        for (int d = 0; d < 3; d++) tw[c][d] = a[d] + tw[p][d] - b[d];
        snprintf(jm->name, sizeof jm->name, "%s.%s", cfg_str(occ, "name"), anatomy_joint_names[j]);
        jm->occupant = k;
        jm->joint = j;
        jm->parent = o->seg0 + p;
        jm->child = o->seg0 + c;
        jm->ndof = anatomy_joint_ndof[j];
        for (int d = 0; d < 3; d++) jm->center0[d] = a[d] + tw[p][d];
        memcpy(jm->axes0, Rw[p], sizeof jm->axes0);
        jm->k_placeholder = cfg_num(ph, "stiffness_Nm_per_rad");
        jm->c_placeholder = cfg_num(ph, "damping_Nms_per_rad");
        /* The joint frame in the reference posture, placed in the world. */
        double cw[3];
        rot_apply(Rocc, cj, cw);
        vec_add(cw, pocc, cw);
        joint_def_init(&jm->def, joint_info_find(anatomy_joint_names[j]), cw);
        for (int ax = 0; ax < 3; ax++)
            for (int r = 0; r < 3; r++) jm->def.axes[ax][r] = Rocc[3 * r + ax];
        jm->def.parent = jm->parent;
        jm->def.child = jm->child;
        jm->group = awareness_group_of(anatomy_joint_names[j]);
        if (o->active_joints) {
            jm->active = 1;
            if (!jointcfg_read(occ, j, &jm->props, e)) return 0;
        } else {
            /* the placeholder: a linear spring-damper about the posture at every DOF, through
             * the passive module so that stiff values stay stable (semi-implicit, passive.h) */
            jm->props.ndof = jm->ndof;
            for (int d = 0; d < jm->ndof; d++) {
                passive_dof *pd = &jm->props.passive[d];
                memset(pd, 0, sizeof *pd);
                pd->k = jm->k_placeholder;
                pd->neutral = jm->posture_rad[d];
                pd->c_tensed[0] = pd->c_tensed[1] = pd->c_relaxed[0] = pd->c_relaxed[1] = jm->c_placeholder;
                pd->lo = -M_PI;
                pd->hi = M_PI;
                char what[64];
                snprintf(what, sizeof what, "%s placeholder", anatomy_joint_names[j]);
                error pe = {0};
                if (!passive_dof_prepare(pd, what, &pe)) return cfg_error(e, ph, NULL, "%s", pe.msg);
            }
        }
        if (free_list) {
            jm->locked = 1;
            for (int i = 0; i < cfg_len(free_list); i++)
                if (!strcmp(cfg_item(free_list, i)->str, anatomy_joint_names[j])) jm->locked = 0;
        }
    }
    m->njoint += ANATOMY_NJOINT;
    for (int i = 0; free_list && i < cfg_len(free_list); i++)
        if (body_joint_index(cfg_item(free_list, i)->str) < 0)
            return cfg_error(e, cfg_item(free_list, i), NULL, "unknown joint \"%s\"", cfg_item(free_list, i)->str);
    for (int s = 0; s < ANATOMY_NSEG; s++) {
        segment_model *sm = &m->seg[o->seg0 + s];
        memcpy(sm->R0, Rw[s], sizeof sm->R0);
        rot_apply(Rw[s], com_ref[s], sm->pos0);
        vec_add(sm->pos0, tw[s], sm->pos0);
        memcpy(sm->R_ref, Rocc, sizeof sm->R_ref);
        rot_apply(Rocc, com_ref[s], sm->pos_ref);
        vec_add(sm->pos_ref, pocc, sm->pos_ref);
    }

    placement_finish(m, k, occ, Rocc, pocc);   /* H-point and heel gaps (user/placement.h) */
    o->allow_overlap = cfg_num(occ, "allow_initial_overlap_m");

    /* Landmarks: local coordinates of their segment. */
    const cfg_node *lms = cfg_get(body, "landmarks");
    o->nlandmark = 0;
    for (int i = 0; lms && i < cfg_len(lms); i++) {
        if (o->nlandmark >= (int)(sizeof o->landmark / sizeof o->landmark[0]))
            return cfg_error(e, lms, NULL, "at most %d landmarks", (int)(sizeof o->landmark / sizeof o->landmark[0]));
        landmark_model *lm = &o->landmark[o->nlandmark++];
        const cfg_node *ln = cfg_item(lms, i);
        int s = cfg_enum(ln, "segment");
        double pt[3];
        cfg_vec3(ln, "point_m", pt);
        snprintf(lm->name, sizeof lm->name, "%s", cfg_key_at(lms, i));
        lm->segment = o->seg0 + s;
        vec_sub(pt, com_ref[s], lm->local);
    }
    return 1;
}
