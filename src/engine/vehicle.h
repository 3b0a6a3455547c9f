/* vehicle.h — the vehicle frame and how it moves: fixed, a sled driven by a crash pulse, a
 * rollover rig's prescribed roll, or a free rigid body rolling over the ground.
 *
 * Every environment and vehicle surface, and every occupant placement, is given in the vehicle
 * frame (x forward, y left, z up). At the start the vehicle frame sits at motion.position_m /
 * motion.rotation_deg in the world. Motion modes:
 *   fixed  no vehicle body: the surfaces are static geoms.
 *   sled   the frame translates along its own x axis (the sled axis).
 *          kinematic drive: x(t) = ∫∫ a dt from the pulse exactly (pose set each step, velocity
 *          the step's mean); force drive: a body of vehicle.mass_kg on a slider joint pushed with
 *          F = m·a(t), also loaded by the occupant through contacts and belts (the thesis's
 *          40 kg sled).
 *   rig    the frame rotates about the roll axis (vehicle.roll_axis_m) with the prescribed roll
 *          angle φ(t): rest until start_s, constant angular acceleration for ramp_s up to
 *          rate_deg_s, constant rate, the same deceleration to stop at angle_deg.
 *   free   a dynamic body (vehicle.mass_kg, com_m, inertia_kg_m2, exterior shapes) launched with
 *          motion.velocity_m_s + speed_kmh·direction and roll_rate_deg_s, over the world ground
 *          plane (and an optional curb that trips it).
 *   replay the frame follows a 6-DOF table (motion.table, engine/replay.h: the interpolation law),
 *          kinematically like the rig: the pose at t exactly, the step's mean velocity. The
 *          table's pose is placed in the world by motion.position_m / rotation_deg (identity by
 *          default: a run's own vehicle.csv replays where it was recorded): p_w = P + Q·p,
 *          R_w = Q·R. The occupants start with the table's velocity at t = 0; with a settle
 *          phase the table must start at rest and the frame holds its t = 0 pose until then.
 * Output time 0 is the start of the pulse (sled) or of the run; during the settle phase (t < 0)
 * the sled moves at its initial velocity and the rig holds φ = 0.
 */
#ifndef CRASHBOX_VEHICLE_H
#define CRASHBOX_VEHICLE_H

#include <ode/ode.h>

#include "base/error.h"
#include "engine/pulse.h"
#include "engine/replay.h"

typedef enum { MOTION_FIXED, MOTION_SLED, MOTION_RIG, MOTION_FREE, MOTION_REPLAY } motion_mode;   /* the schema's order */

/* Rig test modes (motion.roll.test; the order of the schema's enum). */
typedef enum { RIG_PURE_ROLL, RIG_QUASI_STATIC, RIG_DROP_CATCH, RIG_LEADING_DROP, RIG_TRAILING_DROP } rig_test;

typedef struct vehicle_model {
    motion_mode mode;
    char name[64];
    double mass;            /* kg */
    double com[3];          /* vehicle frame, m */
    double inertia[3];      /* principal moments about the COM, vehicle axes, kg·m² */
    double pos0[3], R0[9];  /* initial pose of the vehicle frame in the world */
    double v0[3];           /* initial velocity, world, m/s */
    double w0[3];           /* initial angular velocity, world, rad/s */
    int has_pivot;          /* free: 1 when the initial roll is about `pivot` (the tripped edge) */
    double pivot[3];        /* vehicle frame, m: the point whose vertical velocity starts at zero;
                               the COM gets the vertical velocity (w0 × (c − pivot))·z on top of v0 */
    /* sled */
    pulse *pulse;           /* owned */
    int force_drive;        /* 1: F = m·a on a slider; 0: kinematic */
    /* replay_table */
    replay_table *table;          /* owned */
    double off_p[3], off_R[9];   /* the table's placement in the world (motion.position_m, rotation_deg) */
    /* rig */
    double axis_point[3];   /* vehicle frame, m */
    double axis_dir[3];     /* vehicle frame, unit */
    double roll_start, roll_ramp, roll_rate, roll_angle;   /* s, s, rad/s (signed), rad (>0) */
    double roll_initial;    /* rad: drop_catch starts inverted (pi) */
    rig_test test;
    double drop_h, drop_t0, catch_s;   /* drop tests: height (m), release (s), catch duration (s, drop_catch) */
    double drop_g;          /* drop tests: gravity along −z, −sim.gravity_m_s2[2] (m/s²) */
    /* roadbed drops (leading_drop / trailing_drop, roadbed.h): the buck is released at drop_t0
     * and falls onto a roadbed placed drop_h below its lowest exterior point at touchdown_angle */
    double touchdown_angle; /* signed roll angle (rad) the drop is timed for: ±135° / ±225° */
    char roadbed_material[32];
    int roadbed_speed_given;          /* 0: the roadbed moves with the roof at touchdown (no slip) */
    double roadbed_speed;             /* given speed along world y, m/s */
    double carriage_mass;             /* drop carriage riding on the vertical guide, kg */
    double catch_after;               /* the catch engages at the rebound or this long after touchdown, s */
    /* ground (free vehicle) */
    int ground;
    double ground_z;
    char ground_material[32];
    int curb;
    double curb_y, curb_h, curb_w;
} vehicle_model;

/* vehicle_load (user/vehiclecfg.h) fills a vehicle_model from a case; vehicle_free releases
 * what it owns (the pulse, the replay table). */
void vehicle_free(vehicle_model *v);
/* Prescribed rig roll angle φ(t) (rad) and its rate (rad/s). */
void vehicle_rig_roll(const vehicle_model *v, double t, double *phi, double *rate);
/* The rig rolled by phi (rad) about its roll axis from the initial pose: axis (world, unit) and
 * a (its point in the world, m) of the roll axis, and Rr, the world rotation about it; a point x
 * of the buck (world, m) goes to Rr·(x − a) + a (vehicle_rig_turn) and its orientation R0 to
 * Rr·R0. The one place the rig's pose is computed (drive, the drop_catch start, the roadbed). */
void vehicle_rig_frame(const vehicle_model *v, double phi, double axis[3], double a[3], double Rr[9]);
/* x' = Rr·(x − a) + a: world point x turned with the rig (vehicle_rig_frame). */
void vehicle_rig_turn(const double Rr[9], const double a[3], const double x[3], double out[3]);
/* Prescribed vertical drop of the rig in the drop_catch test: z(t) ≤ 0 (m) and its rate (m/s):
 * free fall from drop_t0 for sqrt(2h/g) (g = drop_g), then a constant deceleration over catch_s to rest.
 * 0 for every other test (roadbed drops are dynamic: roadbed.h). */
void vehicle_rig_drop(const vehicle_model *v, double t, double *z, double *rate);
/* The replayed vehicle-frame origin at time t (s), world (vehicle.h "replay"): the table's
 * kinematics placed by off_p/off_R; for t < 0 (a settle phase) its t = 0 pose at rest. */
void vehicle_replay(const vehicle_model *v, double t, replay_kin *k);
/* One line about the motion for `crashbox check` (pulse delta-v, peak, duration; roll profile). */
void vehicle_describe(const vehicle_model *v, char *buf, size_t n);

#endif
