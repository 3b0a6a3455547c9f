/* mem.c — counted, failure-injectable allocation (see mem.h). */
#include "base/mem.h"

#include <ode/ode.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"

/* The allocation counter is atomic: threads that allocate at the same time (say, levels of
 * detail built in parallel, or ODE on a worker thread while the main thread loads meshes) each
 * get their own index and none is lost, so mem_count's difference over a span is exact.
 * Relaxed order: it is a tally, not a lock. The failure-injection settings are set once by the
 * main thread before any other thread starts. */
static atomic_long g_count;
static long g_fail_at = -1;   /* allocation index that fails, -1: never */
static int g_env_read;

static long mem_tally(void) { return atomic_fetch_add_explicit(&g_count, 1, memory_order_relaxed); }

static int mem_should_fail(void) {
    if (!g_env_read) {
        g_env_read = 1;
        const char *e = getenv("CRASHBOX_FAIL_ALLOC");
        if (e && *e) mem_fail_after(strtol(e, NULL, 10));
    }
    long idx = mem_tally();
    return g_fail_at >= 0 && idx >= g_fail_at;
}

void mem_fail_after(long n) {
    g_env_read = 1;
    g_fail_at = n < 0 ? -1 : mem_count() + n;
}

long mem_count(void) { return atomic_load_explicit(&g_count, memory_order_relaxed); }

void *mem_alloc(size_t n) {
    if (mem_should_fail()) return NULL;
    return malloc(n ? n : 1);
}

void *mem_calloc(size_t count, size_t size) {
    if (mem_should_fail()) return NULL;
    return calloc(count ? count : 1, size ? size : 1);
}

void *mem_realloc(void *p, size_t n) {
    if (mem_should_fail()) return NULL;
    return realloc(p, n ? n : 1);
}

void mem_free(void *p) { free(p); }

char *mem_strdup(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = mem_alloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* ODE's hooks: ODE treats a NULL return as fatal, so injected failures are not applied here;
 * only the count is kept. */
static void *mem_ode_alloc(dsizeint n) { mem_tally(); return malloc(n ? n : 1); }
static void *mem_ode_realloc(void *p, dsizeint oldsize, dsizeint n) {
    (void)oldsize;
    mem_tally();
    return realloc(p, n ? n : 1);
}
static void mem_ode_free(void *p, dsizeint n) { (void)n; free(p); }

void mem_hook_ode(void) {
    dSetAllocHandler(mem_ode_alloc);
    dSetReallocHandler(mem_ode_realloc);
    dSetFreeHandler(mem_ode_free);
}

void *mem_calloc_e(size_t count, size_t size, error *e, const char *what) {
    void *p = mem_calloc(count, size);
    if (!p) error_set(e, EXIT_INTERNAL, "%s: out of memory", what);
    return p;
}

void mem_free_list(void *const *ptrs, size_t n) {
    for (size_t i = 0; i < n; i++) mem_free(ptrs[i]);
}
