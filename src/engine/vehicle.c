/* vehicle.c — vehicle frame and its motion modes (see vehicle.h; reading them from a case: user/vehiclecfg.c). */
#include "engine/vehicle.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/rot.h"

void vehicle_free(vehicle_model *v) {
    pulse_free(v->pulse);
    v->pulse = NULL;
    replay_free(v->table);
    v->table = NULL;
}

/* p_w = P + Q·p, R_w = Q·R, and the rates turned by Q (the placement does not move). */
void vehicle_replay(const vehicle_model *v, double t, replay_kin *k) {
    replay_kin r;
    replay_eval(v->table, t < 0 ? 0 : t, &r);
    if (t < 0) memset(r.vel, 0, sizeof r.vel), memset(r.acc, 0, sizeof r.acc), memset(r.omega, 0, sizeof r.omega);
    rot_apply(v->off_R, r.pos, k->pos);
    vec_add(k->pos, v->off_p, k->pos);
    rot_mul(v->off_R, r.R, k->R);
    rot_apply(v->off_R, r.vel, k->vel);
    rot_apply(v->off_R, r.acc, k->acc);
    rot_apply(v->off_R, r.omega, k->omega);
}

/* φ(t): 0 until start; ramp up with α = rate/ramp; constant rate; ramp down to stop at the
 * total angle. Piecewise exact. */
void vehicle_rig_roll(const vehicle_model *v, double t, double *phi, double *rate) {
    double w = fabs(v->roll_rate), sgn = v->roll_rate < 0 ? -1 : 1, T = v->roll_ramp;
    double A = v->roll_angle;
    double ramp_angle = 0.5 * w * T;                    /* angle turned during one ramp */
    double t_const = (A - 2 * ramp_angle) / w;          /* duration at constant rate */
    double u = t - v->roll_start, p, r;
    if (A <= 0) { *phi = v->roll_initial; *rate = 0; return; }
    if (u <= 0) { p = 0; r = 0; }
    else if (u < T) { p = 0.5 * (w / T) * u * u; r = w / T * u; }
    else if (u < T + t_const) { p = ramp_angle + w * (u - T); r = w; }
    else if (u < 2 * T + t_const) {
        double d = u - T - t_const;
        p = ramp_angle + w * t_const + w * d - 0.5 * (w / T) * d * d;
        r = w - w / T * d;
    } else { p = A; r = 0; }
    if (T <= 0 && u > 0 && u < t_const) { p = w * u; r = w; }
    *phi = v->roll_initial + sgn * p;
    *rate = sgn * r;
}

void vehicle_rig_frame(const vehicle_model *v, double phi, double axis[3], double a[3], double Rr[9]) {
    rot_apply(v->R0, v->axis_dir, axis);
    rot_apply(v->R0, v->axis_point, a);
    vec_add(a, v->pos0, a);
    rot_axis_angle(axis, phi, Rr);
}

void vehicle_rig_turn(const double Rr[9], const double a[3], const double x[3], double out[3]) {
    double rel[3];
    vec_sub(x, a, rel);
    rot_apply(Rr, rel, out);
    vec_add(out, a, out);
}

void vehicle_rig_drop(const vehicle_model *v, double t, double *z, double *rate) {
    *z = 0;
    *rate = 0;
    if (v->test != RIG_DROP_CATCH || v->drop_h <= 0 || t <= v->drop_t0) return;
    const double g = v->drop_g, tf = sqrt(2 * v->drop_h / g), vf = g * tf;
    double u = t - v->drop_t0;
    if (u < tf) { *z = -0.5 * g * u * u; *rate = -g * u; return; }
    double a = vf / v->catch_s, d = u - tf;   /* catch: constant deceleration a */
    if (d < v->catch_s) { *z = -v->drop_h - vf * d + 0.5 * a * d * d; *rate = -vf + a * d; return; }
    *z = -v->drop_h - 0.5 * vf * v->catch_s;
}

void vehicle_describe(const vehicle_model *v, char *buf, size_t n) {
    switch (v->mode) {
    case MOTION_FIXED: snprintf(buf, n, "environment fixed in the world"); break;
    case MOTION_SLED: {
        char pb[512];
        pulse_describe(v->pulse, pb, sizeof pb);
        snprintf(buf, n, "sled (%s drive%s): %s", v->force_drive ? "force" : "kinematic", v->force_drive ? ", F = m*a" : "", pb);
        break;
    }
    case MOTION_RIG: {
        double T = v->roll_ramp, w = fabs(v->roll_rate);
        double total = 2 * T + (v->roll_angle - w * T) / w;
        snprintf(buf, n, "rollover rig: %.0f deg roll about [%.2f %.2f %.2f] at %.0f deg/s (ramps %.2f s), from %.2f s to %.2f s",
                 v->roll_angle / ROT_DEG, v->axis_dir[0], v->axis_dir[1], v->axis_dir[2], v->roll_rate / ROT_DEG, T,
                 v->roll_start, v->roll_start + total);
        if (v->test == RIG_DROP_CATCH || v->test == RIG_LEADING_DROP || v->test == RIG_TRAILING_DROP) {
            size_t k = strlen(buf);
            if (v->test == RIG_DROP_CATCH)
                snprintf(buf + k, n - k, "; inverted drop of %.3f m at %.3f s, caught over %.3f s", v->drop_h, v->drop_t0, v->catch_s);
            else
                snprintf(buf + k, n - k, "; released at %.3f s onto the roadbed (%s) %.3f m below the roof at %.0f deg (%s, carriage %.0f kg)",
                         v->drop_t0, v->roadbed_material, v->drop_h, v->touchdown_angle / ROT_DEG,
                         v->roadbed_speed_given ? "roadbed speed given" : "roadbed moving with the roof", v->carriage_mass);
        }
        break;
    }
    case MOTION_REPLAY: {
        char rb[512];
        replay_describe(v->table, rb, sizeof rb);
        snprintf(buf, n, "replay of the vehicle motion in %s", rb);
        break;
    }
    case MOTION_FREE:
        snprintf(buf, n, "free vehicle %s: %.0f kg, launched at [%.2f %.2f %.2f] m/s (%.1f km/h), roll rate %.0f deg/s",
                 v->name, v->mass, v->v0[0], v->v0[1], v->v0[2], vec_norm(v->v0) * 3.6,
                 vec_dot(v->w0, (const double[3]){v->R0[0], v->R0[3], v->R0[6]}) / ROT_DEG);
        break;
    }
}
