/* stepcheck.c — see stepcheck.h. */
#include "user/stepcheck.h"

#include <math.h>
#include <string.h>

#include "engine/material.h"
#include "user/config.h"

double stepcheck_h_stable(double k, double m_kg) {
    if (!(k > 0) || !(m_kg > 0)) return INFINITY;
    return 2.0 / sqrt(k / m_kg);
}

/* The stiffest linear spring of a contact pair: the loading k, the stiffest segment of a
 * bottoming pair (once a covering bottoms, its bottom_k takes over in series: seg_k[1..]), or the
 * crush law's unloading k. */
static double pair_k(const material_params *p) {
    if (p->law == MATERIAL_LINEAR) {
        double k = p->k;
        for (int j = 1; j <= p->nknots; j++)
            if (p->seg_k[j] > k) k = p->seg_k[j];
        return k;
    }
    if (p->law == MATERIAL_CRUSH) return p->unload_k > p->k ? p->unload_k : p->k;
    return 0;   /* hertz, Hunt–Crossley: no single k */
}

/* Smallest principal moment of a symmetric 3x3 inertia: the smallest diagonal entry bounds it
 * from above, which is enough for a warning (the diagonal in the body's local axes). */
static double smallest_inertia(const double I[9]) {
    double a = I[0] < I[4] ? I[0] : I[4];
    return a < I[8] ? a : I[8];
}

/* The step count and the output rate. */
static int check_counts(const model *m, FILE *warn, error *e) {
    const cfg_node *sim = cfg_get(m->cfg->root, "sim");
    double max_steps = cfg_num(sim, "max_steps");
    double n = (m->sim.duration + m->sim.settle) / m->sim.dt;
    if (!(n >= 0.5))
        return cfg_error(e, sim, "dt_s", "sim.duration_s + sim.settle_s = %g s over dt_s = %g s gives no step",
                         m->sim.duration + m->sim.settle, m->sim.dt);
    if (!(n <= max_steps))
        return cfg_error(e, sim, "dt_s", "%.3g steps (sim.duration_s + sim.settle_s = %g s over dt_s = %g s) exceed "
                         "sim.max_steps = %.3g; raise sim.max_steps to run it anyway", n,
                         m->sim.duration + m->sim.settle, m->sim.dt, max_steps);
    double every = m->sim.output_dt / m->sim.dt;
    long k = lround(every);
    if (warn && k >= 1 && fabs(every - (double)k) > 1e-6 * every)
        fprintf(warn, "crashbox: warning: sim.output_rate_hz = %g Hz does not divide the step rate %g Hz: outputs "
                "are written every %ld steps, at %g Hz\n", 1.0 / m->sim.output_dt, 1.0 / m->sim.dt, k,
                1.0 / ((double)k * m->sim.dt));
    return 1;
}

/* The stiffest contact pair and joint spring against dt. */
static void check_stiffness(const model *m, FILE *warn) {
    double h_min = INFINITY;
    char what[200] = "";
    int nmat = m->materials ? material_count(m->materials) : 0;
    for (int s = 0; s < m->nseg && nmat; s++) {
        int ms = m->seg_material[s];
        if (ms < 0 || ms >= nmat) continue;
        for (int j = 0; j < m->nsurf; j++) {
            int mj = m->surf_material[j];
            if (mj < 0 || mj >= nmat || m->surf[j].exterior) continue;
            double h = stepcheck_h_stable(pair_k(material_pair_params(m->materials, ms, mj)), m->seg[s].mass);
            if (h < h_min) {
                h_min = h;
                snprintf(what, sizeof what, "contact %s / %s", m->seg[s].name, m->surf[j].name);
            }
        }
    }
    for (int j = 0; j < m->njoint; j++) {
        const joint_model *jm = &m->joint[j];
        if (jm->active || jm->child < 0 || jm->child >= m->nseg) continue;
        double h = stepcheck_h_stable(jm->k_placeholder, smallest_inertia(m->seg[jm->child].inertia));
        if (h < h_min) {
            h_min = h;
            snprintf(what, sizeof what, "joint %s", jm->name);
        }
    }
    if (warn && isfinite(h_min) && m->sim.dt > STEPCHECK_FACTOR * h_min)
        fprintf(warn, "crashbox: warning: sim.dt_s = %g s is %.1f times the stable step of the stiffest spring, "
                "%s (h_stable = 2/sqrt(k/m) = %.3g s): its motion is not resolved; use dt_s <= %.3g s\n",
                m->sim.dt, m->sim.dt / h_min, what, h_min, STEPCHECK_FACTOR * h_min);
}

int stepcheck_run(const model *m, FILE *warn, error *e) {
    if (!check_counts(m, warn, e)) return 0;
    check_stiffness(m, warn);
    return 1;
}
