/* test_step_alloc.c — nothing allocates in the step loop (the brief's rule), checked on the
 * whole engine step of the shipped rollover, whose contact count and island size vary most: the
 * allocation count (ODE's allocations included, routed through base/mem.h) does not change from
 * the end of the first step to the end of the run (5 s: the trip, three rolls, the landing). */
#include <pthread.h>
#include <stdio.h>

#include "base/error.h"
#include "base/mem.h"
#include "engine/sim.h"
#include "test.h"
#include "user/config.h"
#include "user/model.h"

TEST(step_loop_allocates_nothing_in_the_rollover) {
    error e = {0};
    cfg_doc *d = cfg_load("cases/rollover_48kmh_aware.yaml", NULL, 0, &e);
    model *m = d ? model_load(d, "cases/rollover_48kmh_aware.yaml", &e) : NULL;
    state *s = m ? sim_create(m, &e) : NULL;
    if (!s) fprintf(stderr, "  %s\n", e.msg);
    REQUIRE(s);
    /* the settle phase (t < 0) and the whole crash; counted from the second step */
    long k = 0, after_first = 0, cap = 20000000;
    int ok = 1;
    while (ok && s->t < m->sim.duration && k < cap) {
        if (k == 1) after_first = mem_count();
        ok = sim_step(s);
        k++;
    }
    CHECK(ok);
    CHECK(s->t >= m->sim.duration - 1e-9);
    long n = mem_count() - after_first;
    printf("  allocations in steps 1..%ld (to t = %.3f s): %ld\n", k, s->t, n);
    CHECK(n == 0);
    sim_free(s);
    model_free(m);
}

/* The counter behind mem_count is exact when threads allocate at once: two threads making
 * 200000 allocations each move it by exactly 400000 (a plain `long` increment lost counts). */
enum { ALLOC_PER_THREAD = 200000 };

static void *alloc_worker(void *arg) {
    (void)arg;
    for (int i = 0; i < ALLOC_PER_THREAD; i++) mem_free(mem_alloc(16));
    return NULL;
}

TEST(mem_count_is_exact_across_threads) {
    long before = mem_count();
    pthread_t t[2];
    int started = 0;
    for (int i = 0; i < 2; i++) started += pthread_create(&t[i], NULL, alloc_worker, NULL) == 0;
    REQUIRE(started == 2);
    for (int i = 0; i < 2; i++) pthread_join(t[i], NULL);
    CHECK(mem_count() - before == 2L * ALLOC_PER_THREAD);
}
