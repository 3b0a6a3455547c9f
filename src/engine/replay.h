/* replay.h — a prescribed 6-DOF vehicle motion from a table: motion.mode replay.
 *
 * The table gives the pose of the vehicle-frame origin in the world at times t_k: position
 * p_k (m) and orientation q_k (unit quaternion w, x, y, z; the vehicle axes in the world). A
 * run's own vehicle.csv is such a table (its other columns are ignored), so one run's vehicle
 * motion can be recorded and replayed; so can a test's IMU-derived or a full-vehicle
 * simulation's kinematics. Between the rows the motion is interpolated (the law):
 *
 *   position   p(t): a not-a-knot cubic spline through the p_k, per axis. C2: the velocity
 *              p'(t) and acceleration p''(t) (piecewise linear) are continuous, exact
 *              derivatives of the path, and a cubic (a parabola: constant acceleration) is
 *              reproduced exactly.
 *   rotation   on [t_k, t_k+1], with Δ = t_k+1 − t_k and s = (t − t_k)/Δ,
 *                  R(t) = R_k · Exp(r(t)),
 *              r the cubic Hermite with
 *                  r(t_k) = 0,   r'(t_k) = ω_k,   r(t_k+1) = δ_k,   r'(t_k+1) = J_r(δ_k)⁻¹ ω_k+1,
 *              δ_k = Log(R_kᵀ R_k+1) (the shortest turn between the rows, < 90°), ω_k the body
 *              angular velocity at row k, and J_r the right Jacobian of SO(3):
 *                  J_r(φ)   = I − (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²,   θ = |φ|
 *                  J_r(φ)⁻¹ = I + ½ [φ]× + (1/θ² − (1 + cos θ)/(2 θ sin θ)) [φ]×².
 *              The body angular velocity is ω_b(t) = J_r(r) r'(t): it equals ω_k at both ends
 *              of every interval, so R(t) is C1 and ω the exact derivative of the orientation.
 *              The ω_k come from a not-a-knot spline θ(t) through the cumulative rotation
 *              vector θ_0 = 0, θ_k+1 = θ_k + δ_k: ω_k = θ'(t_k). About a fixed axis θ is the
 *              angle itself, so a constant roll rate is reproduced exactly (r linear), and so is
 *              a constant angular acceleration about a fixed axis (θ quadratic, J_r(δ)⁻¹ω = ω).
 *              The angular acceleration is continuous within an interval and jumps at the rows
 *              by the difference of the Hermite's and the spline's second derivatives (O(Δ²)).
 * Velocities are derived from the positions, never read from the table: vehicle.csv's
 * vx_m_s… are its centre of mass's, after the step (semi-implicit Euler), half a step off the
 * pose (README "Motion replay" has the measurement).
 * Outside [t_first, t_last] the motion goes on at the end's linear and angular velocity.
 */
#ifndef CRASHBOX_REPLAY_H
#define CRASHBOX_REPLAY_H

#include "base/error.h"

#define REPLAY_MAX_ROWS 2000000   /* table rows accepted */
#define REPLAY_QUAT_TOL 1e-4      /* | |q| − 1 | accepted (the quaternion is normalised after) */
#define REPLAY_MIN_STEP_S 1e-7    /* least time between rows, s (a 10 MHz table) */
#define REPLAY_MAX_ABS 1e6        /* |time| (s) and |position| (m) accepted: the spline stays finite */

typedef struct replay_table replay_table;    /* immutable once built */

/* The vehicle-frame origin at one time, world frame. */
typedef struct replay_kin {
    double pos[3];     /* m */
    double R[9];       /* vehicle axes in the world (row-major, columns = vehicle x, y, z) */
    double vel[3];     /* dp/dt, m/s */
    double acc[3];     /* d²p/dt², m/s² */
    double omega[3];   /* angular velocity, world, rad/s */
} replay_kin;

/* Reads a table from a CSV (csv.h) with the columns time_s, x_m, y_m, z_m, qw, qx, qy, qz
 * (others ignored): at least 4 rows, times increasing by REPLAY_MIN_STEP_S at least, times and
 * positions within REPLAY_MAX_ABS, quaternions of unit length within REPLAY_QUAT_TOL, the turn between consecutive rows below 90°. Returns a new table
 * (free with replay_free), or NULL with e set: EXIT_BAD_INPUT naming file and line (a missing
 * column names the columns found), EXIT_INTERNAL when memory runs out. */
replay_table *replay_from_table(const char *csv_path, error *e);

/* The same from arrays (copied): n rows of t_s (s), pos (n×3, m) and quat (n×4, w x y z).
 * name labels it in messages and replay_describe (NULL: "table"). Errors name the row index. */
replay_table *replay_from_points(const double *t_s, const double *pos, const double *quat, int n,
                           const char *name, error *e);

/* Frees r; NULL is ignored. */
void replay_free(replay_table *r);

/* First and last time of the table, s; number of rows. */
double replay_t_first(const replay_table *r);
double replay_t_last(const replay_table *r);
int replay_rows(const replay_table *r);

/* Pose, velocity, acceleration and angular velocity of the origin at time t (s). Allocates
 * nothing (a binary search over the rows). */
void replay_eval(const replay_table *r, double t, replay_kin *k);

/* The pose alone (pos m, R) at time t: cheaper than replay_eval. */
void replay_pose(const replay_table *r, double t, double pos[3], double R[9]);

/* Rotation vector (rad) of R0ᵀ·R1, in R0's axes: the turn from R0 to R1 (below 180°),
 * accurate for small turns (a quaternion logarithm, not acos of the trace). */
void replay_turn(const double R0[9], const double R1[9], double w[3]);

/* One line for `crashbox check`: file, rows, time span, mean rate, peak speed and acceleration. */
void replay_describe(const replay_table *r, char *buf, unsigned long n);

#endif
