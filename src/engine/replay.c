/* replay.c — a prescribed 6-DOF vehicle motion from a table (see replay.h for the law).
 * Written here rather than taken from a library: GSL's cubic splines have no not-a-knot end
 * condition (natural or periodic only, which bend a parabola at the ends), and the rotation law
 * needs the SO(3) Jacobians alongside. */
#include "engine/replay.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/csv.h"
#include "base/mem.h"
#include "base/rot.h"

struct replay_table {
    int n;
    double *t;        /* [n] s */
    double *p;        /* [n][3] origin, world, m */
    double *Mp;       /* [n][3] p'' at the rows (spline), m/s² */
    double *q;        /* [n][4] orientation, unit, sign-continuous */
    double *delta;    /* [n][3] δ_k = Log(q_k⁻¹ q_k+1), body of row k, rad (last row unused) */
    double *w;        /* [n][3] ω_k, body of row k, rad/s */
    char *name;
};

/* =========================================================================================
 * Not-a-knot cubic spline
 * ========================================================================================= */

/* Second derivatives M (n×3) of the not-a-knot cubic spline through (t_k, y_k) (n×3), n >= 4.
 * Interior rows (i = 1 … n−2), with h_i = t_i+1 − t_i and d_i = (y_i+1 − y_i)/h_i:
 *     h_i−1 M_i−1 + 2 (h_i−1 + h_i) M_i + h_i M_i+1 = 6 (d_i − d_i−1)
 * Not-a-knot (the third derivative continuous at t_1 and t_n−2) eliminates the ends:
 *     M_0 = ((h_0 + h_1) M_1 − h_0 M_2) / h_1,   M_n−1 likewise from M_n−2, M_n−3,
 * which leaves a tridiagonal system for M_1 … M_n−2, diagonally dominant for any positive h
 * (row 1: (h_0+h_1)(2 + h_0/h_1) against |h_1² − h_0²|/h_1), solved by the Thomas algorithm.
 * work: 2n doubles. */
static void replay_spline(const double *t, const double *y, double *M, int n, double *work) {
    double *c = work, *g = work + n;   /* modified super-diagonal and right-hand side */
    for (int k = 0; k < 3; k++) {
        for (int i = 1; i <= n - 2; i++) {
            double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
            double a = h0, b = 2 * (h0 + h1), cc = h1;
            double r = 6 * ((y[3 * (i + 1) + k] - y[3 * i + k]) / h1 - (y[3 * i + k] - y[3 * (i - 1) + k]) / h0);
            if (i == 1) { b += h0 * (h0 + h1) / h1; cc -= h0 * h0 / h1; a = 0; }
            if (i == n - 2) { b += h1 * (h0 + h1) / h0; a -= h1 * h1 / h0; cc = 0; }
            double den = b - (i > 1 ? a * c[i - 1] : 0);
            c[i] = cc / den;
            g[i] = (r - (i > 1 ? a * g[i - 1] : 0)) / den;
        }
        for (int i = n - 2; i >= 1; i--) M[3 * i + k] = g[i] - (i < n - 2 ? c[i] * M[3 * (i + 1) + k] : 0);
        double h0 = t[1] - t[0], h1 = t[2] - t[1], hl = t[n - 1] - t[n - 2], hm = t[n - 2] - t[n - 3];
        M[k] = ((h0 + h1) * M[3 + k] - h0 * M[6 + k]) / h1;
        M[3 * (n - 1) + k] = ((hl + hm) * M[3 * (n - 2) + k] - hl * M[3 * (n - 3) + k]) / hm;
    }
}

/* The spline on [t_i, t_i+1] at τ = t − t_i: S = y_i + b τ + M_i τ²/2 + (M_i+1 − M_i) τ³/(6Δ),
 * b = (y_i+1 − y_i)/Δ − Δ (2 M_i + M_i+1)/6. Value, first and second derivative (each may be NULL). */
static void replay_spline_at(const double *t, const double *y, const double *M, int i, double tt,
                             double v[3], double d1[3], double d2[3]) {
    double D = t[i + 1] - t[i], u = tt - t[i];
    for (int k = 0; k < 3; k++) {
        double m0 = M[3 * i + k], m1 = M[3 * (i + 1) + k], y0 = y[3 * i + k], y1 = y[3 * (i + 1) + k];
        double b = (y1 - y0) / D - D * (2 * m0 + m1) / 6, c3 = (m1 - m0) / (6 * D);
        if (v) v[k] = y0 + u * (b + u * (0.5 * m0 + u * c3));
        if (d1) d1[k] = b + u * (m0 + 3 * c3 * u);
        if (d2) d2[k] = m0 + 6 * c3 * u;
    }
}

/* =========================================================================================
 * SO(3): quaternion Exp/Log and the right Jacobian
 * ========================================================================================= */

/* Rotation vector of the unit quaternion q (w ≥ 0 taken: the shortest turn), rad. */
static void replay_quat_log(const double q[4], double r[3]) {
    double s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), w = q[0];
    double sg = w < 0 ? -1 : 1;
    double ang = 2 * atan2(s, sg * w);
    double k = s < 1e-12 ? 2 * sg / (sg * w) : sg * ang / s;
    for (int i = 0; i < 3; i++) r[i] = k * q[i + 1];
}

/* Unit quaternion of the rotation vector r (rad). */
static void replay_quat_exp(const double r[3], double q[4]) {
    double th = vec_norm(r), h = 0.5 * th;
    double k = th < 1e-6 ? 0.5 - th * th / 48 : sin(h) / th;
    q[0] = cos(h);
    for (int i = 0; i < 3; i++) q[i + 1] = k * r[i];
}

/* out = J_r(φ) v (a = 1), or J_r(φ)⁻¹ v (a = −1): I + α [φ]× + β [φ]×² with, θ = |φ|,
 *     J_r:   α = −(1 − cos θ)/θ²,  β = (θ − sin θ)/θ³
 *     J_r⁻¹: α = ½,                β = 1/θ² − (1 + cos θ)/(2 θ sin θ)
 * (series below θ = 1e-3: −1/2 + θ²/24, 1/6 − θ²/120; 1/12 + θ²/720). */
static void replay_jr(const double phi[3], const double v[3], int inverse, double out[3]) {
    double th2 = vec_dot(phi, phi), th = sqrt(th2), al, be;
    if (!inverse) {
        al = th < 1e-3 ? -0.5 + th2 / 24 : -(1 - cos(th)) / th2;
        be = th < 1e-3 ? 1.0 / 6 - th2 / 120 : (th - sin(th)) / (th2 * th);
    } else {
        al = 0.5;
        be = th < 1e-3 ? 1.0 / 12 + th2 / 720 : 1 / th2 - (1 + cos(th)) / (2 * th * sin(th));
    }
    double c1[3], c2[3];
    vec_cross(phi, v, c1);
    vec_cross(phi, c1, c2);
    for (int i = 0; i < 3; i++) out[i] = v[i] + al * c1[i] + be * c2[i];
}

/* conj(a) ⊗ b for unit quaternions. */
static void replay_quat_rel(const double a[4], const double b[4], double c[4]) {
    double ac[4] = {a[0], -a[1], -a[2], -a[3]};
    rot_quat_mul(ac, b, c);
}

/* =========================================================================================
 * Construction
 * ========================================================================================= */

void replay_free(replay_table *r) {
    if (!r) return;
    MEM_FREE(r->t, r->p, r->Mp, r->q, r->delta, r->w, r->name, r);
}

/* Checks row k (times increasing, finite values, unit quaternion, turn from row k−1 below
 * 90°); where: file and line, or NULL (then the row index is named). Returns 1, or 0 with e. */
static int replay_check_row(const double *t, const double *p, const double *q, int k, const char *name,
                            const char *file, int line, error *e) {
    char at[64];
    snprintf(at, sizeof at, "row %d", k);
    const char *f = file ? file : name;
    int ln = file ? line : 0;
    const char *key = file ? NULL : at;
    const double *qk = q + 4 * k;
    double qn = sqrt(qk[0] * qk[0] + qk[1] * qk[1] + qk[2] * qk[2] + qk[3] * qk[3]);
    if (!isfinite(t[k]) || !vec_finite(p + 3 * k) || !isfinite(qn))
        return error_at(e, EXIT_BAD_INPUT, f, ln, 0, key, "expected finite time, position and quaternion");
    if (k > 0 && !(t[k] >= t[k - 1] + REPLAY_MIN_STEP_S))
        return error_at(e, EXIT_BAD_INPUT, f, ln, 0, key, "column \"time_s\": expected a time at least %g s "
                        "after the previous row's %.9g s, found %.9g s", REPLAY_MIN_STEP_S, t[k - 1], t[k]);
    if (fabs(t[k]) > REPLAY_MAX_ABS || fabs(p[3 * k]) > REPLAY_MAX_ABS || fabs(p[3 * k + 1]) > REPLAY_MAX_ABS ||
        fabs(p[3 * k + 2]) > REPLAY_MAX_ABS)
        return error_at(e, EXIT_BAD_INPUT, f, ln, 0, key, "expected a time (s) and position (m) within +-%g, found "
                        "t = %.9g, [%.9g, %.9g, %.9g]", REPLAY_MAX_ABS, t[k], p[3 * k], p[3 * k + 1], p[3 * k + 2]);
    if (fabs(qn - 1) > REPLAY_QUAT_TOL)
        return error_at(e, EXIT_BAD_INPUT, f, ln, 0, key, "columns \"qw\", \"qx\", \"qy\", \"qz\": expected a "
                        "unit quaternion (|q| within %g of 1), found |q| = %.9g", REPLAY_QUAT_TOL, qn);
    if (k > 0) {
        double a[4], b[4], c[4], d[3];
        for (int i = 0; i < 4; i++) a[i] = q[4 * (k - 1) + i], b[i] = qk[i] / qn;
        replay_quat_rel(a, b, c);
        replay_quat_log(c, d);
        if (vec_norm(d) >= M_PI / 2)
            return error_at(e, EXIT_BAD_INPUT, f, ln, 0, key, "the vehicle turns %.1f deg from the previous "
                            "row (at %.9g s): expected below 90 deg between rows (sample the motion faster)",
                            vec_norm(d) * 180 / M_PI, t[k - 1]);
    }
    return 1;
}

/* Fills the spline data of r from its rows: p'' at the rows, the sign-continuous quaternions,
 * δ_k, and ω_k = θ'(t_k) from the spline through the cumulative rotation vector θ_k. */
static int replay_build(replay_table *r, error *e) {
    int n = r->n;
    double *work = mem_alloc(sizeof(double) * (size_t)(8 * n));
    if (!work) return error_set(e, EXIT_INTERNAL, "replay %s: out of memory", r->name);
    double *theta = work + 2 * n, *Mt = work + 5 * n;   /* [n][3] each */
    replay_spline(r->t, r->p, r->Mp, n, work);
    theta[0] = theta[1] = theta[2] = 0;
    for (int k = 0; k + 1 < n; k++) {
        double *a = r->q + 4 * k, *b = r->q + 4 * (k + 1), c[4];
        if (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0)
            for (int i = 0; i < 4; i++) b[i] = -b[i];
        replay_quat_rel(a, b, c);
        replay_quat_log(c, r->delta + 3 * k);
        for (int i = 0; i < 3; i++) theta[3 * (k + 1) + i] = theta[3 * k + i] + r->delta[3 * k + i];
    }
    memset(r->delta + 3 * (n - 1), 0, 3 * sizeof(double));
    replay_spline(r->t, theta, Mt, n, work);
    for (int k = 0; k < n; k++)
        replay_spline_at(r->t, theta, Mt, k < n - 1 ? k : n - 2, r->t[k], NULL, r->w + 3 * k, NULL);
    mem_free(work);
    return 1;
}

static replay_table *replay_alloc(int n, const char *name, error *e) {
    replay_table *r = mem_calloc(1, sizeof *r);
    if (!r) { error_set(e, EXIT_INTERNAL, "replay: out of memory"); return NULL; }
    r->n = n;
    r->t = mem_alloc(sizeof(double) * (size_t)n);
    r->p = mem_alloc(sizeof(double) * (size_t)(3 * n));
    r->Mp = mem_alloc(sizeof(double) * (size_t)(3 * n));
    r->q = mem_alloc(sizeof(double) * (size_t)(4 * n));
    r->delta = mem_alloc(sizeof(double) * (size_t)(3 * n));
    r->w = mem_alloc(sizeof(double) * (size_t)(3 * n));
    r->name = mem_strdup(name ? name : "table");
    if (!r->t || !r->p || !r->Mp || !r->q || !r->delta || !r->w || !r->name) {
        error_set(e, EXIT_INTERNAL, "replay: out of memory for %d rows", n);
        replay_free(r);
        return NULL;
    }
    return r;
}

/* Copies and checks the rows (file/lines: error positions, or NULL), normalises the
 * quaternions and builds the interpolant. Returns the table or NULL with e. */
static replay_table *replay_make(const double *t, const double *pos, const double *quat, int n, const char *name,
                           const char *file, const int *lines, error *e) {
    if (n < 4 || n > REPLAY_MAX_ROWS) {
        error_set(e, EXIT_BAD_INPUT, "%s: expected 4 to %d rows (the interpolant is a cubic), found %d",
                  file ? file : name ? name : "replay table", REPLAY_MAX_ROWS, n);
        return NULL;
    }
    replay_table *r = replay_alloc(n, name, e);
    if (!r) return NULL;
    memcpy(r->t, t, sizeof(double) * (size_t)n);
    memcpy(r->p, pos, sizeof(double) * (size_t)(3 * n));
    for (int k = 0; k < n; k++) {
        if (!replay_check_row(t, pos, quat, k, r->name, file, lines ? lines[k] : 0, e)) { replay_free(r); return NULL; }
        const double *qk = quat + 4 * k;
        double qn = sqrt(qk[0] * qk[0] + qk[1] * qk[1] + qk[2] * qk[2] + qk[3] * qk[3]);
        for (int i = 0; i < 4; i++) r->q[4 * k + i] = qk[i] / qn;
    }
    if (!replay_build(r, e)) { replay_free(r); return NULL; }
    return r;
}

replay_table *replay_from_points(const double *t_s, const double *pos, const double *quat, int n, const char *name,
                           error *e) {
    return replay_make(t_s, pos, quat, n, name, NULL, NULL, e);
}

replay_table *replay_from_table(const char *csv_path, error *e) {
    static const char *const cols[8] = {"time_s", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"};
    csv_table *tb = csv_read(csv_path, e);
    if (!tb) return NULL;
    const double *c[8];
    for (int i = 0; i < 8; i++)
        if (!(c[i] = csv_require(tb, cols[i], e))) { csv_free(tb); return NULL; }
    int n = tb->nrows;
    double *pos = mem_alloc(sizeof(double) * (size_t)(3 * (n > 0 ? n : 1)));
    double *quat = mem_alloc(sizeof(double) * (size_t)(4 * (n > 0 ? n : 1)));
    replay_table *r = NULL;
    if (!pos || !quat) error_set(e, EXIT_INTERNAL, "%s: out of memory", csv_path);
    else {
        for (int k = 0; k < n; k++) {
            for (int i = 0; i < 3; i++) pos[3 * k + i] = c[1 + i][k];
            for (int i = 0; i < 4; i++) quat[4 * k + i] = c[4 + i][k];
        }
        r = replay_make(c[0], pos, quat, n, csv_path, csv_path, tb->line, e);
    }
    mem_free(pos);
    mem_free(quat);
    csv_free(tb);
    return r;
}

/* =========================================================================================
 * Evaluation
 * ========================================================================================= */

double replay_t_first(const replay_table *r) { return r->t[0]; }
double replay_t_last(const replay_table *r) { return r->t[r->n - 1]; }
int replay_rows(const replay_table *r) { return r->n; }

/* The interval [t_i, t_i+1] holding t (clamped to the first and last). */
static int replay_find(const replay_table *r, double t) {
    int lo = 0, hi = r->n - 2;
    if (t <= r->t[0]) return 0;
    if (t >= r->t[r->n - 2]) return r->n - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (r->t[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
}

/* Hermite r(t) and r'(t) of interval i (replay.h): r(0) = 0, r'(0) = ω_i, r(Δ) = δ_i,
 * r'(Δ) = J_r(δ_i)⁻¹ ω_i+1; s = τ/Δ:
 *     r  = Δ (s³ − 2s² + s) ω_i + (3s² − 2s³) δ_i + Δ (s³ − s²) ṙ_1
 *     r' = (3s² − 4s + 1) ω_i + 6 (s − s²) δ_i / Δ + (3s² − 2s) ṙ_1 */
static void replay_hermite(const replay_table *r, int i, double t, double rv[3], double rd[3]) {
    double D = r->t[i + 1] - r->t[i], s = (t - r->t[i]) / D, rd1[3];
    const double *d = r->delta + 3 * i, *w0 = r->w + 3 * i;
    replay_jr(d, r->w + 3 * (i + 1), 1, rd1);
    double h10 = s * s * s - 2 * s * s + s, h01 = 3 * s * s - 2 * s * s * s, h11 = s * s * s - s * s;
    double g10 = 3 * s * s - 4 * s + 1, g01 = 6 * (s - s * s) / D, g11 = 3 * s * s - 2 * s;
    for (int k = 0; k < 3; k++) {
        rv[k] = D * h10 * w0[k] + h01 * d[k] + D * h11 * rd1[k];
        if (rd) rd[k] = g10 * w0[k] + g01 * d[k] + g11 * rd1[k];
    }
}

/* Orientation (and body angular velocity, if wb) at t within the table. */
static void replay_rotation(const replay_table *r, int i, double t, double R[9], double wb[3]) {
    double rv[3], rd[3], e[4], q[4];
    replay_hermite(r, i, t, rv, wb ? rd : NULL);
    replay_quat_exp(rv, e);
    rot_quat_mul(r->q + 4 * i, e, q);
    rot_from_quat(q, R);
    if (wb) replay_jr(rv, rd, 0, wb);
}

void replay_eval(const replay_table *r, double t, replay_kin *k) {
    const int n = r->n;
    double tc = t < r->t[0] ? r->t[0] : t > r->t[n - 1] ? r->t[n - 1] : t, wb[3];
    int i = replay_find(r, tc);
    replay_spline_at(r->t, r->p, r->Mp, i, tc, k->pos, k->vel, k->acc);
    replay_rotation(r, i, tc, k->R, wb);
    rot_apply(k->R, wb, k->omega);
    if (tc != t) {
        /* beyond the table: the end's linear and angular velocity, held */
        double u = t - tc, turn[3], Rt[9], R[9];
        for (int c = 0; c < 3; c++) { k->pos[c] += u * k->vel[c]; k->acc[c] = 0; turn[c] = u * k->omega[c]; }
        double th = vec_norm(turn);
        if (th > 0) {
            for (int c = 0; c < 3; c++) turn[c] /= th;
            rot_axis_angle(turn, th, Rt);
            rot_mul(Rt, k->R, R);
            memcpy(k->R, R, sizeof R);
        }
    }
}

void replay_pose(const replay_table *r, double t, double pos[3], double R[9]) {
    replay_kin k;
    replay_eval(r, t, &k);
    memcpy(pos, k.pos, sizeof k.pos);
    memcpy(R, k.R, sizeof k.R);
}

void replay_turn(const double R0[9], const double R1[9], double w[3]) {
    double Rr[9], q[4];
    rot_mul_tn(R0, R1, Rr);
    rot_to_quat(Rr, q);
    replay_quat_log(q, w);
}

void replay_describe(const replay_table *r, char *buf, unsigned long n) {
    double vmax = 0, amax = 0, wmax = 0;
    for (int k = 0; k < r->n; k++) {
        replay_kin kk;
        replay_eval(r, r->t[k], &kk);
        if (vec_norm(kk.vel) > vmax) vmax = vec_norm(kk.vel);
        if (vec_norm(kk.acc) > amax) amax = vec_norm(kk.acc);
        if (vec_norm(kk.omega) > wmax) wmax = vec_norm(kk.omega);
    }
    double span = r->t[r->n - 1] - r->t[0];
    snprintf(buf, n, "%s: %d rows, %.4g to %.4g s (%.0f Hz mean), peak speed %.2f m/s, acceleration %.1f g, "
             "angular velocity %.0f deg/s", r->name, r->n, r->t[0], r->t[r->n - 1], (r->n - 1) / span, vmax,
             amax / 9.80665, wmax * 180 / M_PI);
}
