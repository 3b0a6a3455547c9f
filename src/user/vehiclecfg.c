/* vehiclecfg.c — `vehicle`, `motion` and `ground` of a case → vehicle_model (see vehiclecfg.h). */
#include "user/vehiclecfg.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/rot.h"
#include "base/units.h"


static int pulse_read(vehicle_model *v, const cfg_node *pn, error *e) {
    const char *shape = cfg_str(pn, "shape");
    error pe = {0};
    double peak = cfg_get(pn, "peak_g") ? cfg_num(pn, "peak_g") * UNITS_G0 : 0;
    if (!strcmp(shape, "table")) {
        if (!cfg_get(pn, "table")) return cfg_error(e, pn, NULL, "a table pulse needs 'table' (a CSV of time_s and accel_g)");
        v->pulse = pulse_from_table(cfg_str(pn, "table"), cfg_num(pn, "time_scale"), &pe);
    } else {
        if (!cfg_get(pn, "peak_g")) return cfg_error(e, pn, NULL, "a %s pulse needs 'peak_g'", shape);
        if (!strcmp(shape, "trapezoid")) {
            if (!cfg_get(pn, "rise_s") || !cfg_get(pn, "plateau_s") || !cfg_get(pn, "fall_s"))
                return cfg_error(e, pn, NULL, "a trapezoid pulse needs rise_s, plateau_s and fall_s");
            v->pulse = pulse_trapezoid(peak, cfg_num(pn, "rise_s"), cfg_num(pn, "plateau_s"), cfg_num(pn, "fall_s"), &pe);
        } else {
            if (!cfg_get(pn, "duration_s")) return cfg_error(e, pn, NULL, "a %s pulse needs 'duration_s'", shape);
            v->pulse = !strcmp(shape, "half_sine") ? pulse_half_sine(peak, cfg_num(pn, "duration_s"), &pe)
                                                   : pulse_haversine(peak, cfg_num(pn, "duration_s"), &pe);
        }
    }
    if (!v->pulse) return cfg_error(e, pn, NULL, "%s", pe.msg);
    if (cfg_get(pn, "scale_to_delta_v_m_s") && !pulse_scale_to_delta_v(v->pulse, cfg_num(pn, "scale_to_delta_v_m_s"), &pe))
        return cfg_error(e, pn, "scale_to_delta_v_m_s", "%s", pe.msg);
    /* the initial velocity along the sled axis */
    double vx = v->v0[0] * v->R0[0] + v->v0[1] * v->R0[3] + v->v0[2] * v->R0[6];
    if (!pulse_set_v0(v->pulse, vx, &pe)) return cfg_error(e, pn, NULL, "%s", pe.msg);
    return 1;
}

/* motion.mode replay: the table, its placement (position_m / rotation_deg), the pose and
 * velocities at t = 0 (vehicle.h). The launch keys of a free vehicle and a ground are refused:
 * the table is the whole motion, and a ground would push on a vehicle that cannot respond. */
static int replay_read(vehicle_model *v, const cfg_node *root, const cfg_node *mn, error *e) {
    const cfg_node *sim = cfg_get(root, "sim");
    if (!cfg_get(mn, "table")) return cfg_error(e, mn, NULL, "a replay needs 'table' (a CSV of time_s, x_m, y_m, z_m, qw, qx, qy, qz, e.g. a run's vehicle.csv)");
    static const char *const launch[] = {"speed_kmh", "roll_pivot_m"};
    for (int i = 0; i < 2; i++)
        if (cfg_get(mn, launch[i])) return cfg_error(e, mn, launch[i], "a replay takes its motion from 'table': remove %s", launch[i]);
    double v0[3];
    cfg_vec3(mn, "velocity_m_s", v0);
    if (vec_norm(v0) > 0) return cfg_error(e, mn, "velocity_m_s", "a replay takes its velocities from 'table': remove velocity_m_s");
    if (cfg_num(mn, "roll_rate_deg_s") != 0) return cfg_error(e, mn, "roll_rate_deg_s", "a replay takes its velocities from 'table': remove roll_rate_deg_s");
    if (v->ground) return cfg_error(e, cfg_get(root, "ground"), NULL, "a replayed vehicle follows its table: a ground would push on nothing that can respond (remove 'ground')");
    error te = {0};
    v->table = replay_from_table(cfg_str(mn, "table"), &te);
    if (!v->table) return cfg_error(e, mn, "table", "%s", te.msg);
    double t0 = replay_t_first(v->table), t1 = replay_t_last(v->table), dur = cfg_num(sim, "duration_s");
    if (t0 > 0 || t1 < dur)
        return cfg_error(e, mn, "table", "the table spans %.6g to %.6g s: expected it to cover the run, 0 to sim.duration_s = %g s", t0, t1, dur);
    memcpy(v->off_p, v->pos0, sizeof v->pos0);
    memcpy(v->off_R, v->R0, sizeof v->R0);
    replay_kin k;
    vehicle_replay(v, 0, &k);
    memcpy(v->pos0, k.pos, sizeof k.pos);
    memcpy(v->R0, k.R, sizeof k.R);
    /* the centre of mass's velocity at t = 0: v + ω × R·com */
    double rc[3], wr[3];
    rot_apply(k.R, v->com, rc);
    vec_cross(k.omega, rc, wr);
    vec_add(k.vel, wr, v->v0);
    memcpy(v->w0, k.omega, sizeof k.omega);
    if (cfg_num(sim, "settle_s") > 0 && (vec_norm(v->v0) > 0.01 || vec_norm(v->w0) > 0.01))
        return cfg_error(e, mn, "table", "with a settle phase (sim.settle_s) the table must start at rest: found %.3g m/s and %.3g deg/s at t = 0 (set sim.settle_s to 0: the occupants then start with the table's velocity)",
                         vec_norm(v->v0), vec_norm(v->w0) / ROT_DEG);
    if (cfg_num(sim, "settle_s") > 0) memset(v->v0, 0, sizeof v->v0), memset(v->w0, 0, sizeof v->w0);
    return 1;
}

int vehicle_load(vehicle_model *v, const cfg_node *root, error *e) {
    memset(v, 0, sizeof *v);
    rot_identity(v->R0);
    const cfg_node *vn = cfg_get(root, "vehicle"), *mn = cfg_get(root, "motion"), *gn = cfg_get(root, "ground");
    snprintf(v->name, sizeof v->name, "%s", vn ? cfg_str(vn, "name") : "environment");
    v->mass = vn ? cfg_num(vn, "mass_kg") : 40;
    if (vn) {
        cfg_vec3(vn, "com_m", v->com);
        cfg_vec3(vn, "inertia_kg_m2", v->inertia);
    } else {
        v->inertia[0] = v->inertia[1] = v->inertia[2] = 10;
    }
    v->axis_dir[0] = 1;
    const cfg_node *ra = vn ? cfg_get(vn, "roll_axis_m") : NULL;
    if (ra) {
        cfg_vec3(ra, "point", v->axis_point);
        cfg_vec3(ra, "direction", v->axis_dir);
        double n = vec_norm(v->axis_dir);
        if (!(n > 1e-9)) return cfg_error(e, ra, "direction", "the roll axis direction must not be zero");
        for (int k = 0; k < 3; k++) v->axis_dir[k] /= n;
    } else {
        memcpy(v->axis_point, v->com, sizeof v->com);
    }
    if (gn) {
        v->ground = 1;
        v->ground_z = cfg_num(gn, "z_m");
        snprintf(v->ground_material, sizeof v->ground_material, "%s", cfg_str(gn, "material"));
        const cfg_node *cb = cfg_get(gn, "curb");
        if (cb) { v->curb = 1; v->curb_y = cfg_num(cb, "y_m"); v->curb_h = cfg_num(cb, "height_m"); v->curb_w = cfg_num(cb, "width_m"); }
    }
    if (!mn) { v->mode = MOTION_FIXED; return 1; }
    v->mode = (motion_mode)cfg_enum(mn, "mode");
    double rpy[3];
    cfg_vec3(mn, "position_m", v->pos0);
    cfg_vec3(mn, "rotation_deg", rpy);
    rot_from_rpy_deg(rpy, v->R0);
    cfg_vec3(mn, "velocity_m_s", v->v0);
    if (cfg_get(mn, "speed_kmh")) {
        double d[3];
        cfg_vec3(mn, "direction", d);
        double n = vec_norm(d);
        if (!(n > 1e-9)) return cfg_error(e, mn, "direction", "the direction must not be zero");
        for (int k = 0; k < 3; k++) v->v0[k] += cfg_num(mn, "speed_kmh") / 3.6 * d[k] / n;
    }
    double wr = cfg_num(mn, "roll_rate_deg_s") * ROT_DEG;
    for (int k = 0; k < 3; k++) v->w0[k] = wr * v->R0[3 * k];   /* about the vehicle's x axis */
    if (cfg_get(mn, "roll_pivot_m")) {
        v->has_pivot = 1;
        cfg_vec3(mn, "roll_pivot_m", v->pivot);
    }
    v->force_drive = cfg_enum(mn, "drive") == 1;
    switch (v->mode) {
    case MOTION_SLED: {
        const cfg_node *pn = cfg_get(mn, "pulse");
        if (!pn) return cfg_error(e, mn, NULL, "a sled needs a 'pulse'");
        if (!pulse_read(v, pn, e)) return 0;
        break;
    }
    case MOTION_RIG: {
        const cfg_node *rn = cfg_get(mn, "roll");
        if (!rn) return cfg_error(e, mn, NULL, "a rig needs a 'roll' profile");
        v->roll_start = cfg_num(rn, "start_s");
        v->roll_ramp = cfg_num(rn, "ramp_s");
        v->roll_rate = cfg_num(rn, "rate_deg_s") * ROT_DEG;
        v->roll_angle = cfg_num(rn, "angle_deg") * ROT_DEG;
        if (v->roll_rate == 0) return cfg_error(e, rn, "rate_deg_s", "the roll rate must not be 0");
        v->test = (rig_test)cfg_enum(rn, "test");
        double grav[3];
        cfg_vec3(cfg_get(root, "sim"), "gravity_m_s2", grav);
        v->drop_g = -grav[2];
        if (v->test == RIG_QUASI_STATIC) {
            /* a slow, quasi-static roll to 180 deg unless given otherwise */
            if (cfg_get(rn, "rate_deg_s")->defaulted) v->roll_rate = -15 * ROT_DEG;
            if (cfg_get(rn, "angle_deg")->defaulted) v->roll_angle = M_PI;
        } else if (v->test == RIG_DROP_CATCH) {
            /* upside down (180 deg), no rotation: drop and catch */
            v->roll_angle = 0;
            /* turn the initial pose over about the roll axis: occupants are placed in it */
            double axis[3], a[3], Rr[9], R[9], p[3];
            vehicle_rig_frame(v, M_PI, axis, a, Rr);
            rot_mul(Rr, v->R0, R);
            vehicle_rig_turn(Rr, a, v->pos0, p);
            memcpy(v->pos0, p, sizeof p);
            memcpy(v->R0, R, sizeof R);
            v->drop_h = cfg_num(rn, "drop_height_m");
            v->drop_t0 = v->roll_start;
            if (!(v->drop_g > 0)) return cfg_error(e, rn, "test", "a drop_catch needs gravity along -z (sim.gravity_m_s2)");
        } else if (v->test == RIG_LEADING_DROP || v->test == RIG_TRAILING_DROP) {
            /* the roll with a release timed so that the roof meets the roadbed at 135 deg (leading
             * side down: the roof's leading edge strikes) or 225 deg (trailing side) */
            v->drop_h = cfg_num(rn, "drop_height_m");
            double target = (v->test == RIG_LEADING_DROP ? 135 : 225) * ROT_DEG;
            if (!(v->drop_g > 0)) return cfg_error(e, rn, "test", "a roadbed drop needs gravity along -z (sim.gravity_m_s2)");
            double fall = sqrt(2 * v->drop_h / v->drop_g);
            /* the time the roll reaches the target angle (on the constant-rate part) */
            double w = fabs(v->roll_rate), T = v->roll_ramp;
            double t_target = v->roll_start + T + (target - 0.5 * w * T) / w;
            v->drop_t0 = t_target - fall;
            v->touchdown_angle = (v->roll_rate < 0 ? -1 : 1) * target;
            if (v->drop_t0 < v->roll_start + T)
                return cfg_error(e, rn, "drop_height_m", "the release (%.3f s) must come after the ramp (%.3f s): raise rate_deg_s, shorten ramp_s or lower drop_height_m",
                                 v->drop_t0, v->roll_start + T);
            snprintf(v->roadbed_material, sizeof v->roadbed_material, "%s", cfg_str(rn, "roadbed_material"));
            v->roadbed_speed_given = cfg_get(rn, "roadbed_speed_m_s") != NULL;
            if (v->roadbed_speed_given) v->roadbed_speed = cfg_num(rn, "roadbed_speed_m_s");
            v->carriage_mass = cfg_num(rn, "carriage_kg");
            v->catch_after = cfg_num(rn, "catch_after_s");
            if (v->roll_angle < target + 45 * ROT_DEG)
                return cfg_error(e, rn, "angle_deg", "a %s needs angle_deg of at least %.0f (found %.0f)",
                                 v->test == RIG_LEADING_DROP ? "leading_drop" : "trailing_drop", target / ROT_DEG + 45, v->roll_angle / ROT_DEG);
        }
        v->catch_s = cfg_num(rn, "catch_s");
        double ramp_angle = fabs(v->roll_rate) * v->roll_ramp;   /* both ramps together */
        if (v->roll_angle > 0 && ramp_angle > v->roll_angle)
            return cfg_error(e, rn, NULL, "the two ramps (%.1f deg) turn further than angle_deg (%.1f deg): shorten ramp_s",
                             ramp_angle / ROT_DEG, v->roll_angle / ROT_DEG);
        if (!cfg_get(cfg_get(root, "vehicle"), "roll_axis_m") && vn)
            return cfg_error(e, vn, NULL, "a rig vehicle needs roll_axis_m");
        break;
    }
    case MOTION_FREE:
        if (!v->ground) return cfg_error(e, mn, NULL, "a free vehicle needs a 'ground'");
        if (!vn || !cfg_get(vn, "exterior")) return cfg_error(e, mn, NULL, "a free vehicle needs vehicle.exterior shapes to touch the ground");
        break;
    case MOTION_REPLAY:
        if (!replay_read(v, root, mn, e)) return 0;
        break;
    case MOTION_FIXED: break;
    }
    return 1;
}
