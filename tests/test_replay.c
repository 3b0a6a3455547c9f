/* test_replay.c — motion.mode replay (engine/replay.h): the interpolation law against closed
 * forms, the kinematic vehicle driven along it, bad tables, and a run's own vehicle.csv
 * replayed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ode/ode.h>

#include "base/error.h"
#include "base/rot.h"
#include "engine/replay.h"
#include "engine/sim.h"
#include "fixture.h"
#include "test.h"
#include "user/model.h"

/* ---- helpers ------------------------------------------------------------------------------- */

/* Uneven row times over [0, T]: t_k = T·(k + 0.3·sin k)/(n−1) (strictly increasing). */
static double row_time(int k, int n, double T) { return T * (k + (k > 0 && k < n - 1 ? 0.3 * sin(k) : 0)) / (n - 1); }

/* A table of n rows from pose(t) written as CSV text into test_tmpdir()/file; returns its path. */
typedef void (*pose_fn)(double t, double p[3], double q[4]);
static const char *write_table(const char *file, int n, double T, pose_fn f) {
    size_t cap = (size_t)n * 160 + 128, len = 0;
    char *text = malloc(cap);
    len += (size_t)snprintf(text, cap, "time_s,x_m,y_m,z_m,qw,qx,qy,qz\n");
    for (int k = 0; k < n; k++) {
        double t = row_time(k, n, T), p[3], q[4];
        f(t, p, q);
        len += (size_t)snprintf(text + len, cap - len, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, p[0], p[1],
                                p[2], q[0], q[1], q[2], q[3]);
    }
    const char *path = test_write_file(file, text);
    free(text);
    return path;
}

/* A case with the shipped sedan (no ground, no occupant) replaying table at step dt. */
static const char *replay_case(const char *file, const char *table, double dt, double duration) {
    char text[4096], cwd[1024];
    if (!getcwd(cwd, sizeof cwd)) return NULL;
    snprintf(text, sizeof text,
             "name: replay\nsim: {duration_s: %.9g, dt_s: %.9g}\nmaterials: %s/configs/materials.yaml\n"
             "vehicle: %s/configs/vehicles/sedan.yaml\nmotion: {mode: replay, table: %s}\noccupants: []\n",
             duration, dt, cwd, cwd, table);
    return test_write_file(file, text);
}

/* ---- closed forms -------------------------------------------------------------------------- */

/* A constant roll rate about a tilted fixed axis: q(t) = [cos(ωt/2), sin(ωt/2)·a]. */
static const double ROLL_W = -270 * M_PI / 180, ROLL_A[3] = {0.96, 0.28, 0};
static void roll_pose(double t, double p[3], double q[4]) {
    p[0] = 0.2, p[1] = -0.1, p[2] = 0.7;
    q[0] = cos(0.5 * ROLL_W * t);
    for (int i = 0; i < 3; i++) q[i + 1] = sin(0.5 * ROLL_W * t) * ROLL_A[i];
}

TEST(motion_replay_constant_roll_rate_is_exact) {
    /* θ is linear along a fixed axis, so the spline, δ and the Hermite are exact: ω = ω·a at
     * every time, the pose the closed form's, not only at the rows */
    const char *path = write_table("roll.csv", 41, 2.0, roll_pose);
    error e = {0};
    replay_table *r = replay_from_table(path, &e);
    REQUIRE(r);
    double maxw = 0, maxang = 0;
    for (int i = 0; i <= 997; i++) {
        double t = 2.0 * i / 997;
        replay_kin k;
        replay_eval(r, t, &k);
        double p[3], q[4], R[9], w[3];
        roll_pose(t, p, q);
        rot_from_quat(q, R);
        for (int c = 0; c < 3; c++) {
            double d = fabs(k.omega[c] - ROLL_W * ROLL_A[c]);
            if (d > maxw) maxw = d;
        }
        replay_turn(R, k.R, w);
        if (vec_norm(w) > maxang) maxang = vec_norm(w);
        CHECK(vec_norm(k.vel) < 1e-12 && vec_norm(k.acc) < 1e-10);
    }
    CHECK(maxw < 1e-10);
    CHECK(maxang < 1e-12);
    replay_free(r);
}

TEST(motion_replay_constant_roll_rate_drives_the_vehicle_exactly) {
    /* the kinematic sedan gets ω = Log(R(t)ᵀR(t+h))/h, exact for a constant rate; its centre
     * of mass turns about the table's origin at v = ω × (c − p) */
    const char *table = write_table("roll.csv", 41, 2.0, roll_pose);
    const char *path = replay_case("roll.yaml", table, 0.0005, 1.0);
    model *m = NULL;
    state *s = fixture_sim(path, NULL, 0, &m, NULL);
    REQUIRE(s);
    double maxw = 0;
    for (int i = 0; i < 1000; i++) {
        REQUIRE(sim_step(s));
        const dReal *w = dBodyGetAngularVel(s->vehicle);
        for (int c = 0; c < 3; c++)
            if (fabs(w[c] - ROLL_W * ROLL_A[c]) > maxw) maxw = fabs(w[c] - ROLL_W * ROLL_A[c]);
    }
    CHECK(maxw < 1e-9);
    /* the roll integrated from the body's rate (vehicle.csv roll_deg): ω·x_vehicle · t */
    CHECK_NEAR(s->roll, ROLL_W * ROLL_A[0] * 0.5, 1e-6);   /* 1000 steps: 0.5 s */
    fixture_free(s, m);
}

/* A parabola: p(t) = p0 + v0·t + ½·a·t², no rotation. */
static const double PAR_V0[3] = {13.9, -2.0, 0.5}, PAR_A[3] = {-196.1, 30.0, -9.81};
static void parabola_pose(double t, double p[3], double q[4]) {
    for (int c = 0; c < 3; c++) p[c] = 0.1 * c + PAR_V0[c] * t + 0.5 * PAR_A[c] * t * t;
    q[0] = 1, q[1] = q[2] = q[3] = 0;
}

TEST(motion_replay_parabola_gives_the_exact_constant_acceleration) {
    /* not-a-knot reproduces any cubic: the acceleration is a everywhere, ends included (a
     * natural spline would bend to 0 there) */
    const char *path = write_table("par.csv", 23, 0.3, parabola_pose);
    error e = {0};
    replay_table *r = replay_from_table(path, &e);
    REQUIRE(r);
    double maxa = 0, maxv = 0, maxp = 0;
    for (int i = 0; i <= 600; i++) {
        double t = 0.3 * i / 600, p[3], q[4];
        replay_kin k;
        replay_eval(r, t, &k);
        parabola_pose(t, p, q);
        for (int c = 0; c < 3; c++) {
            maxa = fmax(maxa, fabs(k.acc[c] - PAR_A[c]));
            maxv = fmax(maxv, fabs(k.vel[c] - (PAR_V0[c] + PAR_A[c] * t)));
            maxp = fmax(maxp, fabs(k.pos[c] - p[c]));
        }
    }
    CHECK(maxa < 1e-6);   /* of 196 m/s² */
    CHECK(maxv < 1e-9);
    CHECK(maxp < 1e-12);
    replay_free(r);
    /* in the run: the sedan's centre of mass (no rotation: the same acceleration) as the
     * engine's finite difference of its step velocities, veh_acc, reads a exactly */
    const char *cs = replay_case("par.yaml", path, 0.0005, 0.3);
    model *m = NULL;
    state *s = fixture_sim(cs, NULL, 0, &m, NULL);
    REQUIRE(s);
    double worst = 0;
    for (int i = 0; i < 590; i++) {
        REQUIRE(sim_step(s));
        if (i > 0)
            for (int c = 0; c < 3; c++) worst = fmax(worst, fabs(s->veh_acc[c] - PAR_A[c]));
    }
    CHECK(worst < 1e-6);
    fixture_free(s, m);
}

/* Constant angular acceleration about a fixed axis: φ = ½αt² (θ quadratic: also exact). */
static void spinup_pose(double t, double p[3], double q[4]) {
    double phi = 0.5 * 6.0 * t * t;
    p[0] = p[1] = p[2] = 0;
    q[0] = cos(0.5 * phi);
    for (int i = 0; i < 3; i++) q[i + 1] = sin(0.5 * phi) * ROLL_A[i];
}

TEST(motion_replay_constant_angular_acceleration_is_exact) {
    const char *path = write_table("spin.csv", 31, 1.0, spinup_pose);
    error e = {0};
    replay_table *r = replay_from_table(path, &e);
    REQUIRE(r);
    double worst = 0;
    for (int i = 0; i <= 500; i++) {
        double t = 1.0 * i / 500;
        replay_kin k;
        replay_eval(r, t, &k);
        for (int c = 0; c < 3; c++) worst = fmax(worst, fabs(k.omega[c] - 6.0 * t * ROLL_A[c]));
    }
    CHECK(worst < 1e-10);   /* of 6 rad/s */
    replay_free(r);
}

TEST(motion_replay_general_motion_velocities_are_the_derivatives_of_the_pose) {
    /* a tumbling, swerving motion: the interpolant's own ω and v match central differences of
     * its pose (the law is C1; nothing is read from velocity columns), and its rows are hit */
    static const int n = 60;
    double t[60], p[180], q[240];
    for (int k = 0; k < n; k++) {
        t[k] = row_time(k, n, 1.0);
        double a = 7 * t[k] + 2 * sin(9 * t[k]), b = 1.5 * sin(4 * t[k]), c = 0.8 * t[k] * t[k];
        double Rx[9], Ry[9], Rz[9], R[9];
        rot_axis_angle((const double[3]){1, 0, 0}, a, Rx);
        rot_axis_angle((const double[3]){0, 1, 0}, b, Ry);
        rot_axis_angle((const double[3]){0, 0, 1}, c, Rz);
        rot_mul(Ry, Rx, R);
        rot_mul(Rz, R, R);
        rot_to_quat(R, q + 4 * k);
        if (k % 3 == 0) for (int i = 0; i < 4; i++) q[4 * k + i] = -q[4 * k + i];   /* sign flips are one rotation */
        p[3 * k] = 13 * t[k], p[3 * k + 1] = sin(5 * t[k]), p[3 * k + 2] = 0.3 * cos(11 * t[k]);
    }
    error e = {0};
    replay_table *r = replay_from_points(t, p, q, n, "tumble", &e);
    REQUIRE(r);
    double worst_w = 0, worst_v = 0, worst_row = 0;
    const double d = 1e-6;
    for (int i = 1; i < 400; i++) {
        double tt = i / 400.0;
        replay_kin k, km, kp;
        replay_eval(r, tt, &k);
        replay_eval(r, tt - d, &km);
        replay_eval(r, tt + d, &kp);
        double w[3], wc[3];
        replay_turn(km.R, kp.R, w);
        rot_apply(km.R, w, wc);
        for (int c = 0; c < 3; c++) {
            worst_w = fmax(worst_w, fabs(wc[c] / (2 * d) - k.omega[c]));
            worst_v = fmax(worst_v, fabs((kp.pos[c] - km.pos[c]) / (2 * d) - k.vel[c]));
        }
    }
    for (int k = 0; k < n; k++) {
        double R[9], Rk[9], x[3], w[3];
        replay_pose(r, t[k], x, R);
        rot_from_quat(q + 4 * k, Rk);
        replay_turn(Rk, R, w);
        worst_row = fmax(worst_row, vec_norm(w));
    }
    CHECK(worst_w < 1e-5);   /* rad/s, of about 25 */
    CHECK(worst_v < 1e-5);
    CHECK(worst_row < 1e-12);
    replay_free(r);
}

/* ---- bad tables ---------------------------------------------------------------------------- */

static void bad_table(const char *csv, const char *want1, const char *want2) {
    const char *table = test_write_file("bad.csv", csv);
    const char *path = replay_case("bad.yaml", table, 0.0005, 0.002);
    error e = {0};
    model *m = fixture_model(path, NULL, 0, &e);
    CHECK(!m);
    CHECK(e.code == EXIT_BAD_INPUT);
    CHECK_STR_HAS(e.msg, "bad.yaml");
    CHECK_STR_HAS(e.msg, "motion.table");
    CHECK_STR_HAS(e.msg, want1);
    CHECK_STR_HAS(e.msg, want2);
    model_free(m);
}

TEST(motion_replay_bad_tables_name_the_line) {
    static const char *hdr = "time_s,x_m,y_m,z_m,qw,qx,qy,qz\n";
    char t[1024];
    /* time going back on line 5 */
    snprintf(t, sizeof t, "%s0,0,0,0,1,0,0,0\n0.001,0,0,0,1,0,0,0\n0.002,0,0,0,1,0,0,0\n0.0015,0,0,0,1,0,0,0\n0.004,0,0,0,1,0,0,0\n", hdr);
    bad_table(t, "bad.csv:5", "time_s");
    /* a position out of range on line 4 */
    snprintf(t, sizeof t, "%s0,0,0,0,1,0,0,0\n0.001,0,0,0,1,0,0,0\n0.002,0,2e6,0,1,0,0,0\n0.003,0,0,0,1,0,0,0\n", hdr);
    bad_table(t, "bad.csv:4", "within +-1e+06");
    /* a non-unit quaternion on line 3 */
    snprintf(t, sizeof t, "%s0,0,0,0,1,0,0,0\n0.001,0,0,0,1,0.1,0,0\n0.002,0,0,0,1,0,0,0\n0.003,0,0,0,1,0,0,0\n", hdr);
    bad_table(t, "bad.csv:3", "unit quaternion");
    /* a missing column */
    bad_table("time_s,x_m,y_m,z_m,qw,qx,qy\n0,0,0,0,1,0,0\n", "\"qz\"", "bad.csv");
    /* a turn of 180 deg between rows (ambiguous) */
    snprintf(t, sizeof t, "%s0,0,0,0,1,0,0,0\n0.001,0,0,0,0,1,0,0\n0.002,0,0,0,1,0,0,0\n0.003,0,0,0,1,0,0,0\n", hdr);
    bad_table(t, "bad.csv:3", "below 90 deg");
    /* too few rows; a table that ends before the run */
    snprintf(t, sizeof t, "%s0,0,0,0,1,0,0,0\n0.001,0,0,0,1,0,0,0\n", hdr);
    bad_table(t, "expected 4", "found 2");
    snprintf(t, sizeof t, "%s0,0,0,0,1,0,0,0\n0.0005,0,0,0,1,0,0,0\n0.001,0,0,0,1,0,0,0\n0.0015,0,0,0,1,0,0,0\n", hdr);
    bad_table(t, "0 to 0.0015 s", "sim.duration_s");
}

TEST(motion_replay_refuses_a_ground_and_launch_keys) {
    const char *table = write_table("roll.csv", 41, 2.0, roll_pose);
    const char *path = replay_case("g.yaml", table, 0.0005, 0.1);
    const char *sets[][1] = {{"ground={z_m: 0, material: ground}"}, {"motion.speed_kmh=48"}, {"motion.roll_rate_deg_s=100"}};
    const char *want[] = {"ground", "speed_kmh", "roll_rate_deg_s"};
    for (int i = 0; i < 3; i++) {
        error e = {0};
        model *m = fixture_model(path, sets[i], 1, &e);
        CHECK(!m && e.code == EXIT_BAD_INPUT);
        CHECK_STR_HAS(e.msg, want[i]);
        model_free(m);
    }
}

/* ---- a run's own vehicle.csv --------------------------------------------------------------- */

/* Largest position (m) and orientation (rad) difference between two runs' vehicle.csv at the
 * rows of equal time; n: rows compared. */
static void compare_vehicle(const char *a, const char *b, double *dp, double *da, int *n) {
    csv_table *A = fixture_table(a, "vehicle.csv"), *B = fixture_table(b, "vehicle.csv");
    *dp = *da = INFINITY;
    *n = 0;
    if (!A || !B) { csv_free(A); csv_free(B); return; }
    static const char *nm[7] = {"x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"};
    const double *ta = csv_column(A, "time_s"), *tb = csv_column(B, "time_s"), *ca[7], *cb[7];
    for (int i = 0; i < 7; i++) ca[i] = csv_column(A, nm[i]), cb[i] = csv_column(B, nm[i]);
    *dp = *da = 0;
    for (int i = 0, j = 0; i < A->nrows && j < B->nrows;) {
        if (fabs(ta[i] - tb[j]) > 1e-7) { if (ta[i] < tb[j]) i++; else j++; continue; }
        double d[3] = {ca[0][i] - cb[0][j], ca[1][i] - cb[1][j], ca[2][i] - cb[2][j]};
        double dot = fabs(ca[3][i] * cb[3][j] + ca[4][i] * cb[4][j] + ca[5][i] * cb[5][j] + ca[6][i] * cb[6][j]);
        double cross = 0;   /* |q_a × q_b| part: sin(angle/2) without acos's loss near 1 */
        double qa[4] = {ca[3][i], ca[4][i], ca[5][i], ca[6][i]}, qb[4] = {cb[3][j], cb[4][j], cb[5][j], cb[6][j]}, qc[4];
        double qac[4] = {qa[0], -qa[1], -qa[2], -qa[3]};
        rot_quat_mul(qac, qb, qc);
        cross = sqrt(qc[1] * qc[1] + qc[2] * qc[2] + qc[3] * qc[3]);
        (void)dot;
        *dp = fmax(*dp, vec_norm(d));
        *da = fmax(*da, 2 * asin(fmin(1, cross)));
        (*n)++, i++, j++;
    }
    csv_free(A);
    csv_free(B);
}

/* Writes every other row of out/vehicle.csv (its pose columns) to test_tmpdir()/file. */
static const char *halve_table(const char *out, const char *file) {
    csv_table *A = fixture_table(out, "vehicle.csv");
    if (!A) return NULL;
    static const char *nm[8] = {"time_s", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"};
    size_t cap = (size_t)A->nrows * 120 + 64, len = 0;
    char *text = malloc(cap);
    len += (size_t)snprintf(text, cap, "time_s,x_m,y_m,z_m,qw,qx,qy,qz\n");
    for (int r = 0; r < A->nrows; r += 2)
        for (int c = 0; c < 8; c++)
            len += (size_t)snprintf(text + len, cap - len, "%.10g%c", csv_column(A, nm[c])[r], c < 7 ? ',' : '\n');
    const char *path = test_write_file(file, text);
    free(text);
    csv_free(A);
    return path;
}

TEST(motion_replay_of_a_runs_own_vehicle_csv_reproduces_its_trajectory) {
    /* The shipped launch with the sedan alone over its trip and first flight (0.4 s: the rim
     * strike at 0.02-0.06 s is the roughest motion before the roof impact), recorded at 4 kHz
     * with h = 0.25 ms, then replayed:
     *  - its own vehicle.csv, read directly, at the recording's step and at h/2: every row is
     *    met to the file's rounding (0.1 µm, 1e-9), the kinematic drive puts the pose at t
     *    exactly whatever the step;
     *  - every other row of it (2 kHz) at h: the rows between are the interpolant's, within
     *    10 µm and 2e-5 rad of the recorded trajectory (the 5 s rollover's 8 kHz table
     *    thinned to 2 kHz: 4.5 µm and 8e-6 rad at most, at the 1.31 s roof impact). */
    char head[256];
    snprintf(head, sizeof head, "name: rec\nsim: {duration_s: 0.4, dt_s: 0.00025, output_rate_hz: 4000}\nlimits: {max_exterior_penetration_m: 1}\n");
    const char *path = fixture_sedan_case("rec.yaml", head,
                                          "{mode: free, position_m: [0, 0, 0.373], rotation_deg: [23, 0, 0], speed_kmh: 48, direction: [0, -1, 0], roll_rate_deg_s: 410}");
    REQUIRE(path && fixture_run_case(path, "rec", NULL) == 0);
    char table[1200];
    snprintf(table, sizeof table, "%s/rec/vehicle.csv", test_tmpdir());
    const char *rp = replay_case("rp.yaml", table, 0.00025, 0.4);
    REQUIRE(fixture_run_case(rp, "same", "sim.output_rate_hz=4000", NULL) == 0);
    REQUIRE(fixture_run_case(rp, "half", "sim.output_rate_hz=4000", "sim.dt_s=0.000125", NULL) == 0);
    const char *thin = halve_table("rec", "thin.csv");
    REQUIRE(thin);
    const char *rt = replay_case("rt.yaml", thin, 0.00025, 0.4);
    REQUIRE(fixture_run_case(rt, "thin", "sim.output_rate_hz=4000", NULL) == 0);
    double dp, da;
    int n;
    /* deterministic: the same replay twice gives the same bytes */
    REQUIRE(fixture_run_case(rp, "same2", "sim.output_rate_hz=4000", NULL) == 0);
    const char *files[] = {"vehicle.csv", "kinematics.csv"};
    CHECK(fixture_same_bytes("same", "same2", files, 2));
    compare_vehicle("rec", "same", &dp, &da, &n);
    CHECK(n == 1601);
    CHECK(dp < 3e-7);
    CHECK(da < 1e-8);
    compare_vehicle("rec", "half", &dp, &da, &n);
    CHECK(n == 1601);
    CHECK(dp < 3e-7);
    CHECK(da < 1e-8);
    compare_vehicle("rec", "thin", &dp, &da, &n);
    CHECK(n == 1601);
    CHECK(dp < 1e-5);
    CHECK(da < 2e-5);
    fprintf(stderr, "  2 kHz table against the 4 kHz trajectory: largest %.3g m, %.3g rad\n", dp, da);
}

/* ---- the shipped rollover's vehicle motion, replayed --------------------------------------- */

/* test_tmpdir()/file: cases/rollover_48kmh_<occ>.yaml with its motion and ground replaced by a
 * replay of table (paths made absolute). Returns the path or NULL. */
static const char *rollover_replay_case(const char *file, const char *occ, const char *table) {
    char src[256], cwd[1024], line[1024];
    snprintf(src, sizeof src, "cases/rollover_48kmh_%s.yaml", occ);
    FILE *f = fopen(src, "r");
    if (!f || !getcwd(cwd, sizeof cwd)) { if (f) fclose(f); return NULL; }
    size_t cap = 1 << 16, len = 0;
    char *text = malloc(cap);
    int skip = 0;
    while (fgets(line, sizeof line, f)) {
        int top = line[0] != ' ' && line[0] != '#' && line[0] != '\n';
        if (top) skip = !strncmp(line, "motion:", 7) || !strncmp(line, "ground:", 7);
        if (top && !strncmp(line, "occupants:", 10))
            len += (size_t)snprintf(text + len, cap - len, "motion: {mode: replay, table: %s}\n", table);
        if (skip) continue;
        char *p = strstr(line, "../configs");
        if (p) { *p = 0; len += (size_t)snprintf(text + len, cap - len, "%s%s/configs%s", line, cwd, p + 10); }
        else len += (size_t)snprintf(text + len, cap - len, "%s", line);
    }
    fclose(f);
    const char *path = test_write_file(file, text);
    free(text);
    return path;
}

/* Head position (world, m) at time t from out/kinematics.csv; 0 when not found. */
static int head_at(const char *out, double t, double x[3]) {
    csv_table *k = fixture_table(out, "kinematics.csv");
    if (!k) return 0;
    const double *tt = csv_column(k, "time_s"), *c[3] = {csv_column(k, "driver.head_x_m"), csv_column(k, "driver.head_y_m"),
                                                           csv_column(k, "driver.head_z_m")};
    int ok = 0;
    for (int r = 0; r < k->nrows && tt && c[0] && c[1] && c[2]; r++)
        if (fabs(tt[r] - t) < 1e-7) { for (int i = 0; i < 3; i++) x[i] = c[i][r]; ok = 1; break; }
    csv_free(k);
    return ok;
}

static double head_gap(const char *a, const char *b, double t) {
    double xa[3], xb[3], d[3];
    if (!head_at(a, t, xa) || !head_at(b, t, xb)) return NAN;
    vec_sub(xa, xb, d);
    return vec_norm(d);
}

TEST(motion_replay_rollover_aware_converges_unaware_does_not) {
    /* README "Step convergence", replayed vehicle motion: the aware driver's 1.40 s rollover
     * strike measured on a table recorded from the free aware case at h/4, through its first
     * major head contact (1.45 s; the seed paper compares only the first major contact between
     * runs). With the vehicle's motion the same at every step, the aware head's path converges
     * at first order (at 1.39 s, against h/4: 1.7 mm at h, 0.45 mm at h/2; measured on the 5 s
     * runs) and the largest head contact (B-pillar, 1.401 s) moves under 5 % from h/2 to h/4; the
     * unaware head is 29 mm from h/4's at h/2 (35 mm at h): it does not converge. */
    REQUIRE(fixture_run_case("cases/rollover_48kmh_aware.yaml", "rec", "sim.duration_s=1.45", "sim.dt_s=0.000125",
                             "sim.output_rate_hz=2000", NULL) == 0);
    char table[1200];
    snprintf(table, sizeof table, "%s/rec/vehicle.csv", test_tmpdir());
    const char *ca = rollover_replay_case("ra.yaml", "aware", table), *cu = rollover_replay_case("ru.yaml", "unaware", table);
    REQUIRE(ca && cu);
    static const char *dt[3] = {"sim.dt_s=0.0005", "sim.dt_s=0.00025", "sim.dt_s=0.000125"};
    static const char *oa[3] = {"a1", "a2", "a4"}, *ou[3] = {"u1", "u2", "u4"};
    for (int i = 0; i < 3; i++) REQUIRE(fixture_run_case(ca, oa[i], "sim.duration_s=1.45", dt[i], NULL) == 0);
    for (int i = 1; i < 3; i++) REQUIRE(fixture_run_case(cu, ou[i], "sim.duration_s=1.45", dt[i], NULL) == 0);
    double a1 = head_gap("a1", "a4", 1.39), a2 = head_gap("a2", "a4", 1.39), u2 = head_gap("u2", "u4", 1.39);
    fprintf(stderr, "  head at 1.39 s against h/4: aware %.2f mm (h), %.2f mm (h/2); unaware %.1f mm (h/2)\n", a1 * 1e3,
            a2 * 1e3, u2 * 1e3);
    CHECK(a1 < 0.004);
    CHECK(a2 < 0.45 * a1);   /* first order: a third */
    CHECK(u2 > 0.010);
    json_value *s2 = fixture_summary("a2"), *s4 = fixture_summary("a4");
    REQUIRE(s2 && s4);
    /* the run's largest head contact, the 1.40 s B-pillar strike (4.28-4.47 kN measured), not
     * `first_major`: since the head-chest fits an early 0.29 s B-pillar strike sits at the 1 kN
     * threshold (1038 N at h/4, below it at h/2), so which strike is "first major" flips */
    double f2 = fixture_num(s2, "head_contact.driver.peak_force_N"), f4 = fixture_num(s4, "head_contact.driver.peak_force_N");
    CHECK_REL(f2, f4, 0.05);
    CHECK_NEAR(fixture_num(s2, "head_contact.driver.peak_time_s"), fixture_num(s4, "head_contact.driver.peak_time_s"), 0.001);
    CHECK(f4 > 3000);
    jsonread_free(s2);
    jsonread_free(s4);
}
