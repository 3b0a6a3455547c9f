/* test_safety.c — the attack matrix of issue 12 as tests: output folders (files, symlinks, the
 * case's own folder and its parents, `/`, `.`, symlinked work folders), concurrent runs into
 * one folder, SIGTERM, FIFOs where files are expected, names, step counts, depth bombs.
 * Each test runs the real binary (test_bin) on a small block-body case so it stays short. */
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fixture.h"
#include "test.h"

/* A lying block body on a floor in tmpdir/<sub>/<name>.yaml; sim_extra goes into sim:. */
static const char *block_case(const char *sub, const char *name, const char *sim_extra) {
    static char path[1024];
    char dir[900];
    snprintf(dir, sizeof dir, "%s/%s", test_tmpdir(), sub);
    mkdir(dir, 0755);
    fixture_block_body(dir);
    snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return NULL;
    fprintf(f,
            "name: %s\n"
            "sim: {duration_s: 0.05, dt_s: 0.0005%s}\n"
            "materials: %s\n"
            "environment:\n  surfaces:\n    - {name: floor, shape: plane}\n"
            "occupants:\n  - name: dummy\n    body: blockbody/body.yaml\n"
            "    position_m: [0, 0, 0.115]\n    rotation_deg: [0, -90, 0]\n"
            "output: {frames: false}\n", name, sim_extra, fixture_materials());
    fclose(f);
    return path;
}

/* Runs `crashbox run CASE --out OUT --quiet EXTRA` from folder cwd (NULL: tmpdir). */
static int run_out(const char *cwd, const char *case_path, const char *out, const char *extra, char *msg, size_t cap) {
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' run '%s' --out '%s' --quiet %s", cwd ? cwd : test_tmpdir(), test_bin(),
             case_path, out, extra ? extra : "");
    return test_run(cmd, msg, cap);
}

static int exists(const char *p) { struct stat st; return lstat(p, &st) == 0; }

static const char *tpath(const char *name) {
    static char buf[64][1024];   /* a ring: enough for every path one test holds at once */
    static int k;
    char *b = buf[k++ & 63];
    snprintf(b, 1024, "%s/%s", test_tmpdir(), name);
    return b;
}

/* A folder holding one canary file: what a careless --out must never delete. */
static const char *canary_dir(const char *name) {
    const char *d = tpath(name);
    mkdir(d, 0755);
    char f[1100];
    snprintf(f, sizeof f, "%s/precious.txt", d);
    FILE *fp = fopen(f, "w");
    if (fp) { fputs("keep me\n", fp); fclose(fp); }
    return d;
}

static int canary_alive(const char *dir) {
    char f[1100];
    snprintf(f, sizeof f, "%s/precious.txt", dir);
    char *t = test_read_file(f, NULL);
    int ok = t && !strcmp(t, "keep me\n");
    free(t);
    return ok;
}

/* =========================================================================================
 * Output folders
 * ========================================================================================= */

TEST(safety_out_refuses_what_is_not_a_crashbox_result) {
    const char *c = block_case("cases", "a", "");
    REQUIRE(c);
    char msg[4096];
    /* an existing folder that crashbox did not write */
    const char *other = canary_dir("other");
    CHECK(run_out(NULL, c, other, NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "not a crashbox results folder");
    CHECK(canary_alive(other));
    /* a file */
    const char *file = test_write_file("notes.txt", "my notes\n");
    CHECK(run_out(NULL, c, file, NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "is a file");
    char *t = test_read_file(file, NULL);
    CHECK(t && !strcmp(t, "my notes\n"));
    free(t);
    /* a symlink to a folder: neither emptied nor written into */
    const char *target = canary_dir("target");
    REQUIRE(symlink(target, tpath("link")) == 0);
    CHECK(run_out(NULL, c, tpath("link"), NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "symlink");
    CHECK(canary_alive(target));
    CHECK(!exists(tpath("target/summary.json")));
    /* a symlink where the work folder goes */
    const char *target2 = canary_dir("target2");
    REQUIRE(symlink(target2, tpath("res.incomplete")) == 0);
    CHECK(run_out(NULL, c, tpath("res"), NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "res.incomplete");
    CHECK(canary_alive(target2));
    CHECK(!exists(tpath("res")));
    /* the case's own folder and a parent of it (both hold the case: it must survive) */
    CHECK(run_out(NULL, c, tpath("cases"), NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "the folder of the case file");
    CHECK(run_out("/", c, test_tmpdir(), NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "a parent of the folder");
    CHECK(exists(c));
    /* `/` and `.` (and a parent of the current folder), refused before any work */
    CHECK(run_out(NULL, c, "/", NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "root folder");
    CHECK(run_out(tpath("other"), c, ".", NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "current folder");
    CHECK(run_out(tpath("other"), c, "..", NULL, msg, sizeof msg) == 2);
    CHECK(canary_alive(other));
}

TEST(safety_out_replaces_only_its_own_results) {
    const char *c = block_case("cases", "a", "");
    char msg[4096];
    const char *out = tpath("res");
    REQUIRE(run_out(NULL, c, out, NULL, msg, sizeof msg) == 0);
    CHECK(exists(tpath("res/.crashbox-result")));
    /* a previous result is replaced (the marker and only crashbox's files in it) */
    REQUIRE(run_out(NULL, c, out, "--set sim.duration_s=0.02", msg, sizeof msg) == 0);
    char *sum = test_read_file(tpath("res/summary.json"), NULL);
    CHECK(sum && strstr(sum, "\"steps\": 40,"));
    free(sum);
    /* a file the user put into it makes it not crashbox's any more: refused, file kept */
    test_write_file("res/my_report.docx", "mine\n");
    CHECK(run_out(NULL, c, out, NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "my_report.docx");
    CHECK(exists(tpath("res/my_report.docx")));
    unlink(tpath("res/my_report.docx"));
    /* a symlink inside a result is never followed: the folder is refused, the target kept */
    const char *target = canary_dir("target");
    REQUIRE(symlink(target, tpath("res/frames_link")) == 0);
    CHECK(run_out(NULL, c, out, NULL, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "a symlink");
    CHECK(canary_alive(target));
}

/* Waits (at most ~20 s) until path exists. */
static int wait_for(const char *path) {
    for (int i = 0; i < 2000; i++) {
        if (exists(path)) return 1;
        usleep(10000);
    }
    return 0;
}

static pid_t spawn_run(const char *case_path, const char *out, const char *set) {
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        int fd = open("/dev/null", 1);
        if (fd >= 0) { dup2(fd, 1); dup2(fd, 2); }
        execl(test_bin(), "crashbox", "run", case_path, "--out", out, "--quiet", "--set", set, (char *)NULL);
        _exit(127);
    }
    return pid;
}

static int wait_code(pid_t pid) {
    int st;
    if (waitpid(pid, &st, 0) != pid) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + WTERMSIG(st);
}

TEST(safety_two_runs_into_one_folder_loser_exits_2_winner_whole) {
    const char *c = block_case("cases", "a", "");
    const char *out = tpath("res");
    pid_t a = spawn_run(c, out, "sim.duration_s=1.5");
    REQUIRE(wait_for(tpath("res.incomplete")));
    char msg[4096];
    CHECK(run_out(NULL, c, out, "--set sim.duration_s=0.3", msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "another crashbox run");
    CHECK(wait_code(a) == 0);
    /* the winner's folder holds the winner's results only: 1.5 s at 1 kHz */
    char *sum = test_read_file(tpath("res/summary.json"), NULL);
    CHECK(sum && strstr(sum, "\"steps\": 3000,"));
    free(sum);
    char *kin = test_read_file(tpath("res/kinematics.csv"), NULL);
    int rows = 0;
    for (char *p = kin; p && *p; p++) rows += *p == '\n';
    CHECK(rows == 1 + 1501);
    free(kin);
}

TEST(safety_sigterm_leaves_folder_marked_interrupted) {
    const char *c = block_case("cases", "a", "");
    const char *out = tpath("res");
    pid_t a = spawn_run(c, out, "sim.duration_s=5");
    REQUIRE(wait_for(tpath("res.incomplete/case.resolved.yaml")));
    usleep(300000);
    kill(a, SIGTERM);
    CHECK(wait_code(a) == 128 + SIGTERM);
    CHECK(!exists(out));
    char *sum = test_read_file(tpath("res.interrupted/summary.json"), NULL);
    REQUIRE(sum);
    CHECK_STR_HAS(sum, "\"status\": \"interrupted\"");
    CHECK_STR_HAS(sum, "SIGTERM");
    free(sum);
    /* the results up to then, complete files (no *.tmp left) */
    char *kin = test_read_file(tpath("res.interrupted/kinematics.csv"), NULL);
    int rows = 0;
    for (char *p = kin; p && *p; p++) rows += *p == '\n';
    CHECK(rows > 2);
    free(kin);
    char cmd[1200], buf[256];
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -c tmp", tpath("res.interrupted"));
    test_run(cmd, buf, sizeof buf);
    CHECK(atoi(buf) == 0);
    /* a later run into the same target works and replaces the interrupted one next time */
    char msg[4096];
    CHECK(run_out(NULL, c, out, NULL, msg, sizeof msg) == 0);
}

/* =========================================================================================
 * compare's inputs
 * ========================================================================================= */

static int compare_files(const char *a_text, const char *b_text, char *msg, size_t cap) {
    const char *a = test_write_file("a.json", a_text);
    char a_path[1024];
    snprintf(a_path, sizeof a_path, "%s", a);
    const char *b = test_write_file("b.json", b_text);
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' compare '%s' '%s'", test_bin(), a_path, b);
    return test_run(cmd, msg, cap);
}

#define GOOD "{\"case\": \"a\", \"status\": \"ok\", \"simulated_time_s\": 1, \"steps\": 10"

TEST(safety_compare_rejects_wrong_shapes_naming_the_key) {
    char msg[8192];
    static const struct { const char *text, *want; } bad[] = {
        {"{}", "key \"case\": expected a string, found nothing"},
        {"{\"case\": null, \"status\": null, \"simulated_time_s\": null}", "key \"case\": expected a string, found null"},
        {GOOD ", \"results_table\": [1, 2]}", "key \"results_table\": expected an object, found an array"},
        {GOOD ", \"head_contact\": [{\"a\": 1}]}", "key \"head_contact\": expected an object, found an array"},
        {GOOD ", \"results_table\": {\"pelvis\": [0]}}", "key \"results_table.pelvis\": expected an object, found an array"},
        {GOOD ", \"results_table\": {\"pelvis\": {\"initial\": 3}}}", "key \"results_table.pelvis.initial\": expected an object"},
        {GOOD ", \"head_contact\": {\"d\": {\"first_major\": {\"time_s\": \"soon\"}}}}",
         "key \"head_contact.d.first_major.time_s\": expected a number or null, found a string"},
        {GOOD ", \"head_contact\": {\"d\": {\"events\": {}}}}", "key \"head_contact.d.events\": expected an array"},
        {GOOD ", \"peaks\": 5}", "key \"peaks\": expected an object, found a number"},
        {"{\"case\": \"a\", \"status\": \"ok\", \"simulated_time_s\": 1, \"steps\": \"ten\"}", "key \"steps\": expected a number"},
        {"[1, 2]", "expected a JSON object"},
        {"{\"case\": \"a\", \"case\": \"b\"}", "invalid JSON"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = compare_files(GOOD "}", bad[i].text, msg, sizeof msg);
        CHECK(rc == 2);
        CHECK_STR_HAS(msg, bad[i].want);
        CHECK_STR_HAS(msg, "b.json");
    }
    /* well-formed: 0, and a time is reported as a shift in ms, not as a percentage */
    CHECK(compare_files(GOOD ", \"peaks\": {\"d\": {\"peak_time_s\": 0.080}}}",
                        GOOD ", \"peaks\": {\"d\": {\"peak_time_s\": 0.095}}}", msg, sizeof msg) == 0);
    CHECK_STR_HAS(msg, "+15.0 ms");
    CHECK(strstr(msg, "18.8 %") == NULL);
}

/* =========================================================================================
 * FIFOs and depth bombs: refused at once, nothing blocks
 * ========================================================================================= */

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

TEST(safety_fifos_are_refused_without_blocking) {
    const char *fifo = tpath("pipe.yaml");
    REQUIRE(mkfifo(fifo, 0644) == 0);
    const char *fifo_csv = tpath("pipe.csv");
    REQUIRE(mkfifo(fifo_csv, 0644) == 0);
    const char *run_dir = tpath("run");
    mkdir(run_dir, 0755);
    REQUIRE(mkfifo(tpath("run/summary.json"), 0644) == 0);
    char cmd[4096], msg[4096];
    /* each command under `timeout 10`: a hang shows as 124 */
    const char *const cmds[][3] = {
        {"check", fifo, ""}, {"injury", fifo_csv, ""}, {"filter", fifo_csv, "--cfc 1000"},
        {"sweep", fifo, ""}, {"calibrate", fifo, ""},
    };
    double t0 = now_s();
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        snprintf(cmd, sizeof cmd, "timeout 10 '%s' %s '%s' %s", test_bin(), cmds[i][0], cmds[i][1], cmds[i][2]);
        CHECK(test_run(cmd, msg, sizeof msg) == 2);
        CHECK_STR_HAS(msg, "FIFO");
    }
    snprintf(cmd, sizeof cmd, "timeout 10 '%s' run '%s' --out '%s' --quiet", test_bin(), fifo, tpath("o"));
    CHECK(test_run(cmd, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "FIFO");
    snprintf(cmd, sizeof cmd, "timeout 10 '%s' compare '%s' '%s'", test_bin(), run_dir, run_dir);
    CHECK(test_run(cmd, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "FIFO");
    /* an OBJ whose material library is a FIFO */
    const char *obj = test_write_file("m.obj", "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                               "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    REQUIRE(mkfifo(tpath("lib.mtl"), 0644) == 0);
    snprintf(cmd, sizeof cmd, "timeout 10 '%s' mesh-info '%s'", test_bin(), obj);
    CHECK(test_run(cmd, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "mtllib lib.mtl: expected a regular file, found a FIFO");
    CHECK(now_s() - t0 < 8);
}

TEST(safety_depth_bomb_is_refused_while_parsing) {
    /* 2 MB nested 10^6 deep: refused at depth 64 by the event-stream parser, in well under a second */
    size_t n = 1000000;
    char *text = malloc(2 * n + 2);
    REQUIRE(text);
    for (size_t i = 0; i < n; i++) text[i] = '[';
    for (size_t i = 0; i < n; i++) text[n + i] = ']';
    text[2 * n] = '\n';
    text[2 * n + 1] = 0;
    const char *p = test_write_file("deep.yaml", text);
    free(text);
    char cmd[2048], msg[4096];
    snprintf(cmd, sizeof cmd, "timeout 20 '%s' check '%s'", test_bin(), p);
    double t0 = now_s();
    CHECK(test_run(cmd, msg, sizeof msg) == 2);
    CHECK(now_s() - t0 < 5);
    CHECK_STR_HAS(msg, "deep.yaml:1:65: nested deeper than 64 levels");
    /* the same with maps, and a billion-laughs alias bomb */
    const char *laughs = test_write_file("laughs.yaml",
        "a: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
        "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
        "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
        "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]\n");
    snprintf(cmd, sizeof cmd, "timeout 20 '%s' check '%s'", test_bin(), laughs);
    CHECK(test_run(cmd, msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "document too large");
}

/* =========================================================================================
 * Names and --set paths
 * ========================================================================================= */

/* `crashbox check CASE --set S`: exit code, message in msg. */
static int check_set(const char *case_path, const char *set, char *msg, size_t cap) {
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' check '%s' --set '%s'", test_bin(), case_path, set);
    return test_run(cmd, msg, cap);
}

TEST(safety_names_follow_one_rule_checked_at_load) {
    const char *c = block_case("cases", "a", "");
    char msg[8192];
    static const char *const bad[] = {
        "occupants[0].name=\"b,c\\nd\"", "occupants[0].name=a/b", "name=\"x\\ny: 1\"", "name=../../x",
        "environment.surfaces[0].name=floor,1", "name=caf\xc3\xa9",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK(check_set(c, bad[i], msg, sizeof msg) == 2);
        CHECK_STR_HAS(msg, "expected a name of 1 to 63 letters, digits, '_' and '-'");
    }
    CHECK(check_set(c, "occupants[0].name=driver-1_b", msg, sizeof msg) == 0);
    /* run refuses the same before writing anything (check applies what run does) */
    CHECK(run_out(NULL, c, tpath("res"), "--set 'occupants[0].name=a/b'", msg, sizeof msg) == 2);
    CHECK(!exists(tpath("res")) && !exists(tpath("res.incomplete")));
    /* a case file name that is not a name gives a case name that is one */
    const char *odd = tpath("cases/we ird\xff.yaml");
    char *text = test_read_file(c, NULL);
    REQUIRE(text && strncmp(text, "name: a\n", 8) == 0);
    FILE *f = fopen(odd, "w");
    REQUIRE(f);
    fputs(text + 8, f);   /* without name: the case name comes from the file name */
    fclose(f);
    free(text);
    CHECK(run_out(NULL, odd, tpath("res2"), NULL, msg, sizeof msg) == 0);
    char *sum = test_read_file(tpath("res2/summary.json"), NULL);
    CHECK(sum && strstr(sum, "\"case\": \"we_ird_\","));
    if (sum && !strstr(sum, "\"case\": \"we_ird_\",")) fprintf(stderr, "%.200s\n", sum);
    free(sum);
}

TEST(safety_set_paths_are_parsed_strictly) {
    const char *c = block_case("cases", "a", "");
    char msg[8192];
    static const char *const bad[] = {"occupants[abc].name=x", "occupants[0.name=x", "occupants[].name=x",
                                      "sim..dt_s=0.001", ".sim.dt_s=0.001", "sim.dt_s.=0.001"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK(check_set(c, bad[i], msg, sizeof msg) == 2);
        CHECK_STR_HAS(msg, "expected key.path=value");
    }
    CHECK(check_set(c, "sim=", msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "expected a value after '='");
    CHECK(check_set(c, "occupants[1].name=x", msg, sizeof msg) == 2);
    CHECK(check_set(c, "sim.dt_s=0.001", msg, sizeof msg) == 0);
}

/* =========================================================================================
 * Step counts and rates
 * ========================================================================================= */

TEST(safety_step_counts_and_rates) {
    const char *c = block_case("cases", "a", "");
    char msg[8192];
    /* 1e-300 used to plan 0 steps (lround overflow) and exit 0; 1e-9 planned 10^8+ steps */
    CHECK(check_set(c, "sim.dt_s=1e-300", msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "exceed sim.max_steps = 1e+08");
    CHECK(check_set(c, "sim.dt_s=1e-10", msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "sim.dt_s: 5e+08 steps");
    /* the cap is a key: lowered, a normal run is refused; raised, it is allowed */
    CHECK(check_set(c, "sim.max_steps=50", msg, sizeof msg) == 2);
    CHECK_STR_HAS(msg, "100 steps");
    CHECK(run_out(NULL, c, tpath("r"), "--set sim.dt_s=1e-300", msg, sizeof msg) == 2);
    CHECK(!exists(tpath("r")));
    /* an output rate that does not divide the step rate: a warning naming the real rate */
    CHECK(check_set(c, "sim.output_rate_hz=1333", msg, sizeof msg) == 0);
    CHECK_STR_HAS(msg, "does not divide the step rate 2000 Hz: outputs are written every 2 steps, at 1000 Hz");
    CHECK(check_set(c, "sim.output_rate_hz=500", msg, sizeof msg) == 0);
    CHECK(strstr(msg, "warning") == NULL);
    /* a step far above the stiffest spring's stable step (a shipped case): a warning naming the spring */
    CHECK(check_set("cases/sled_ncap_active.yaml", "sim.dt_s=0.01", msg, sizeof msg) == 0);
    CHECK_STR_HAS(msg, "times the stable step of the stiffest spring");
    CHECK_STR_HAS(msg, "h_stable = 2/sqrt(k/m)");
    CHECK(check_set("cases/sled_ncap_active.yaml", "sim.dt_s=0.0005", msg, sizeof msg) == 0);
    CHECK(strstr(msg, "warning") == NULL);
    /* a covering that bottoms is as stiff as its bottom_k once it has: the rollover's foam and
     * limb tissue bottoming at 1e11 N/m (instead of 1e6) make the arm on the seat pan the stiffest
     * spring (h_stable 1.2e-5 s); the check used to read only their 1e5 N/m loading k */
    char mats[1024], line[512], sets[1100];
    snprintf(mats, sizeof mats, "%s/materials_bottom.yaml", test_tmpdir());
    FILE *in = fopen(fixture_materials(), "r"), *out = fopen(mats, "w");
    REQUIRE(in && out);
    int nrep = 0;
    while (fgets(line, sizeof line, in)) {
        char *b = strstr(line, "bottom_k_N_m: 1.0e+6");
        if (b) { fprintf(out, "%.*sbottom_k_N_m: 1.0e+11\n", (int)(b - line), line); nrep++; }
        else fputs(line, out);
    }
    fclose(in);
    fclose(out);
    CHECK(nrep == 2);
    snprintf(sets, sizeof sets, "materials=%s", mats);
    CHECK(check_set("cases/rollover_48kmh_aware.yaml", sets, msg, sizeof msg) == 0);
    CHECK_STR_HAS(msg, "times the stable step of the stiffest spring, contact driver.lower_arm");
    CHECK(check_set("cases/rollover_48kmh_aware.yaml", "sim.dt_s=0.0005", msg, sizeof msg) == 0);
    CHECK(strstr(msg, "stiffest spring") == NULL);
}

/* =========================================================================================
 * The key table walk: every numeric key at its bounds and just beyond
 * ========================================================================================= */

#include "cli/scenario.h"
#include "engine/sim.h"
#include "user/config.h"
#include "user/mesh.h"
#include "user/model.h"

/* Validation alone (what `check` applies before building anything): 0 accepted, else the code. */
static int walk_validate(const char *case_path, const char *set) {
    error e = {0};
    const char *sets[1] = {set};
    cfg_doc *d = cfg_load(case_path, sets, 1, &e);
    cfg_free(d);
    return d ? 0 : e.code;
}

/* Loads the case with one --set, builds the model and runs a few steps, in a child process.
 * Returns the child's exit code (0 ran, 2 refused, 3 diverged) or 1000 + the signal. */
static int walk_one(const char *case_path, const char *set) {
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        int err = dup(2);
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) { dup2(fd, 1); dup2(fd, 2); }
        error e = {0};
        const char *sets[1] = {set};
        cfg_doc *d = cfg_load(case_path, sets, 1, &e);
        model *m = d ? model_load(d, case_path, &e) : NULL;   /* the parent's warm import server serves it */
        state *s = m ? sim_create(m, &e) : NULL;
        if (m && !s) scenario_locate_error(m, &e);   /* as check and run do */
        if (!s) {
            /* every exit-2 message carries its position: the --set (or the file:line:col) */
            if (e.code == EXIT_BAD_INPUT && strncmp(e.msg, "--set ", 6) != 0 && !strstr(e.msg, ".yaml:")) {
                dprintf(err, "walk: no position in: %s\n", e.msg);
                _exit(42);
            }
            _exit(e.code ? e.code : 1);
        }
        for (int k = 0; k < 10; k++)
            if (!sim_step(s)) _exit(3);
        _exit(0);
    }
    return wait_code(pid);
}

/* The concrete --set path of a key in the case doc: "[]" becomes "[0]" (the list must exist),
 * "*" the map's first member (it must have one). Returns 0 when the case has no such place. */
static int walk_path(const cfg_node *root, const char *kpath, char *out, size_t cap) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", kpath);
    const cfg_node *cur = root;
    size_t n = 0;
    out[0] = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
        int list = 0;
        size_t tl = strlen(tok);
        if (tl > 2 && !strcmp(tok + tl - 2, "[]")) { tok[tl - 2] = 0; list = 1; }
        const char *name = tok;
        if (!strcmp(tok, "*")) {
            if (!cur || cfg_len(cur) == 0 || !cfg_key_at(cur, 0)) return 0;
            name = cfg_key_at(cur, 0);
        }
        const cfg_node *next = cur ? cfg_get(cur, name) : NULL;
        n += (size_t)snprintf(out + n, n < cap ? cap - n : 0, "%s%s", n ? "." : "", name);
        if (list) {
            if (!next || cfg_len(next) == 0) return 0;
            next = cfg_item(next, 0);
            n += (size_t)snprintf(out + n, n < cap ? cap - n : 0, "[0]");
        }
        cur = next;   /* may be NULL at the last (optional key not given: --set adds it) */
    }
    return n < cap;
}

/* Value text of v for key k (a list for VEC3 and NUMS). */
static void walk_value(const cfg_key *k, double v, char *out, size_t cap) {
    char one[64];
    if (k->type == CFG_T_INT) snprintf(one, sizeof one, "%.0f", v);
    else snprintf(one, sizeof one, "%.17g", v);
    if (k->type == CFG_T_VEC3) snprintf(out, cap, "[%s, %s, %s]", one, one, one);
    else if (k->type == CFG_T_NUMS) {
        int count = k->min > 0 ? (int)k->min : 1;
        size_t n = (size_t)snprintf(out, cap, "[");
        for (int i = 0; i < count; i++) n += (size_t)snprintf(out + n, cap - n, "%s%s", i ? ", " : "", one);
        snprintf(out + n, cap - n, "]");
    } else snprintf(out, cap, "%s", one);
}

/* Walks every numeric key the case has a place for; returns how many values were tried. */
static int walk_case(const char *case_path, int *bad) {
    error e = {0};
    cfg_doc *d = cfg_load(case_path, NULL, 0, &e);
    if (!d) { fprintf(stderr, "%s\n", e.msg); (*bad)++; return 0; }
    int tried = 0;
    for (const cfg_key *k = cfg_keys; k->path; k++) {
        if (k->type != CFG_T_NUM && k->type != CFG_T_INT && k->type != CFG_T_VEC3 && k->type != CFG_T_NUMS) continue;
        double lo = k->min, hi = k->max;
        if (k->type == CFG_T_NUMS) {
            const cfg_elem_bound *b = cfg_elem_bounds;
            while (b->path && strcmp(b->path, k->path)) b++;
            if (!b->path) continue;
            lo = b->min;
            hi = b->max;
        }
        if (!strcmp(k->path, "sim.dt_s") || !strcmp(k->path, "sim.duration_s") || !strcmp(k->path, "sim.max_steps") ||
            !strcmp(k->path, "sim.settle_s"))
            continue;   /* the step count: safety_step_counts_and_rates */
        char path[512];
        if (!walk_path(d->root, k->path, path, sizeof path)) continue;
        double step = k->type == CFG_T_INT ? 1 : fmax(1e-6 * fmax(fabs(lo), fabs(hi)), 1e-9);
        double vals[4] = {lo, hi, lo - step, hi + step};
        if (k->type != CFG_T_NUMS && (k->flags & CFG_MIN_EXCL)) vals[0] = lo + step;
        for (int i = 0; i < 4; i++) {
            if (!isfinite(vals[i])) continue;
            char val[400], set[1024];
            walk_value(k, vals[i], val, sizeof val);
            snprintf(set, sizeof set, "%s=%s", path, val);
            /* beyond the bounds validation must refuse it; at the bounds the model must build and run */
            int beyond = i >= 2;
            int rc = beyond ? walk_validate(case_path, set) : walk_one(case_path, set);
            tried++;
            if (rc != 0 && rc != 2 && rc != 3) { fprintf(stderr, "walk: %s --set %s: exit %d\n", case_path, set, rc); (*bad)++; }
            else if (beyond && rc != 2) { fprintf(stderr, "walk: %s --set %s: accepted beyond the bounds\n", case_path, set); (*bad)++; }
        }
    }
    cfg_free(d);
    return tried;
}

/* CRASHBOX_WALK_CASE=cases/x.yaml walks a shipped case instead (minutes: each value loads
 * its meshes; make test walks the block-body case, about 15 s). */
TEST(safety_key_table_walk_bounds_and_beyond) {
    const char *c = getenv("CRASHBOX_WALK_CASE") ? getenv("CRASHBOX_WALK_CASE") : block_case("cases", "a", "");
    int bad = 0;
    double t0 = now_s();
    /* a first load starts the mesh import server, which the children then share (warm) */
    model *m = fixture_model(c, NULL, 0, NULL);
    REQUIRE(m);
    model_free(m);
    int n = walk_case(c, &bad);
    mesh_import_server_stop();
    fprintf(stderr, "walk: %d values on %s in %.1f s\n", n, c, now_s() - t0);
    CHECK(n > 100);
    CHECK(bad == 0);
}
