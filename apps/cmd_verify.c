/* hillwalk verify — re-run the shipped reference cases and compare their result hashes with the
 * ones committed in DATA/verify.yaml, so a user on a new machine knows at once whether this build
 * reproduces the reference results bit for bit.
 *
 * Cases (each a FNV-1a 64-bit hash of exact results):
 *   walk  the GH2010 walk (DATA/models/gh2010.yaml, its 20 s): every byte of the 1 ms record and
 *         every bit of the final state (the hashes bench/bench_driver prints);
 *   fit   a short clamped fit (participant 1, GA population 8, 2 generations, 20 local
 *         evaluations, seed 1): the bytes of its curves.csv;
 *   nsga2 a short NSGA-II run (ZDT1, population 20, 10 generations, seed 1, serial): the bytes of
 *         its front.csv (%.17g: every bit of every objective and variable).
 * The fit and the NSGA-II run are the `fit` and `nsga2` commands run in a child process into a
 * temporary folder (their printout discarded).  PASS or FAIL per case; exit status 0 when all pass,
 * 1 on a mismatch or a failed case, 2 on a usage error. */
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "core/doc.h"
#include "core/hw.h"
#include "model/walker.h"

static const char USAGE[] =
    "hillwalk verify [--file FILE] [--case NAME]... [--print]\n"
    "  --file FILE   the expected hashes (default DATA/verify.yaml)\n"
    "  --case NAME   run only this case (walk, fit or nsga2; repeatable; default all)\n"
    "  --print       print the hashes computed, in the format of verify.yaml, and compare nothing\n"
    "  cases: walk (the GH2010 walk, 20 s: record and final-state hashes), fit (a short clamped fit:\n"
    "  curves.csv), nsga2 (ZDT1, population 20, 10 generations: front.csv)\n"
    "exit status: 0 every case PASS, 1 a FAIL (hash mismatch or the case failed to run), 2 usage\n";

#define NCASES 3
static const char *const case_names[NCASES] = {"walk", "fit", "nsga2"};


static int hash_file(const char *path, uint64_t *h, char *err, size_t n)
{
    char *buf = NULL;
    size_t len = 0;
    int st = hw_input_read(path, 0, "result file", &buf, &len, err, n);
    if (st)
        return st;
    *h = hw_fnv1a(HW_FNV1A_INIT, buf, len);
    free(buf);
    return 0;
}

static int case_walk(char *got, size_t gn, char *err, size_t n)
{
    char model[4200];
    hw_data_path("models/gh2010.yaml", model, sizeof model);
    static hw_walker_model m;
    int st = hw_walker_model_load(&m, model, NULL, err, n);
    if (st)
        return st;
    hw_walker w;
    if ((st = hw_walker_init(&w, &m, err, n)))
        return st;
    if ((st = hw_walker_run(&w)) != 0) {
        snprintf(err, n, "%s", w.message);
        hw_walker_deinit(&w);
        return st;
    }
    uint64_t hr = hw_fnv1a(HW_FNV1A_INIT, w.rec, (size_t)w.nrec * sizeof *w.rec);
    uint64_t he = hw_fnv1a(HW_FNV1A_INIT, hw_sim_state(w.sim), (size_t)w.ny * sizeof(double));
    snprintf(got, gn, "%016llx %016llx", (unsigned long long)hr, (unsigned long long)he);
    hw_walker_deinit(&w);
    return 0;
}

/* Run a subcommand in a child with its printout discarded; 0 if it exited 0. */
static int run_child(int (*fn)(int, char **), char **argv, char *err, size_t n)
{
    int argc = 0;
    while (argv[argc])
        argc++;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return hw_errorf(err, n, HW_ERR_CHILD, "fork: %s", strerror(errno));
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
        }
        _exit(fn(argc, argv) & 0xff);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return hw_errorf(err, n, HW_ERR_CHILD, "hillwalk %s failed (status %d)", argv[0],
                         WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return 0;
}

static int case_files(int which, const char *tmp, char *got, size_t gn, char *err, size_t n)
{
    char out[4200], file[4300];
    snprintf(out, sizeof out, "%s/%s", tmp, case_names[which]);
    int st;
    if (which == 1) {
        char *argv[] = {"fit", "--ga-pop", "8", "--ga-gens", "2", "--local-evals", "20",
                        "--seed", "1", "--out", out, NULL};
        st = run_child(hw_cmd_fit, argv, err, n);
        snprintf(file, sizeof file, "%s/curves.csv", out);
    } else {
        char *argv[] = {"nsga2", "--problem", "ZDT1", "--pop", "20", "--generations", "10",
                        "--seed", "1", "--workers", "0", "--quiet", "--out", out, NULL};
        st = run_child(hw_cmd_nsga2, argv, err, n);
        snprintf(file, sizeof file, "%s/front.csv", out);
    }
    uint64_t h = 0;
    if (st == 0 && (st = hash_file(file, &h, err, n)) == 0)
        snprintf(got, gn, "%016llx", (unsigned long long)h);
    return st;
}

int hw_cmd_verify(int argc, char **argv)
{
    char file_buf[4200];
    const char *file = NULL;
    int want[NCASES] = {0}, any = 0, print = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf("usage: %s", USAGE);
            return 0;
        }
        if (strcmp(a, "--print") == 0)
            print = 1;
        else if (strcmp(a, "--file") == 0 && i + 1 < argc)
            file = argv[++i];
        else if (strcmp(a, "--case") == 0 && i + 1 < argc) {
            const char *c = argv[++i];
            int k = -1;
            for (int j = 0; j < NCASES; j++)
                if (strcmp(c, case_names[j]) == 0)
                    k = j;
            if (k < 0)
                return hw_cmd_usage_error("verify", USAGE, "--case '%s': expected walk, fit or nsga2", c);
            want[k] = any = 1;
        } else
            return hw_cmd_usage_error("verify", USAGE, "unknown or incomplete option '%s'", a);
    }
    if (!any)
        for (int j = 0; j < NCASES; j++)
            want[j] = 1;
    if (!file)
        file = hw_data_path("verify.yaml", file_buf, sizeof file_buf);
    char err[1024];
    hw_doc *doc = NULL;
    const hw_node *cases = NULL;
    if (!print) {
        doc = hw_doc_load(file, err, sizeof err);
        if (!doc) {
            fprintf(stderr, "hillwalk verify: %s\n", err);
            return 1;
        }
        cases = hw_node_get(hw_doc_root(doc), "cases");
        if (!cases || hw_node_kind_of(cases) != HW_NODE_MAP) {
            fprintf(stderr, "hillwalk verify: %s: expected a map 'cases: {walk: ..., fit: ..., nsga2: ...}'\n",
                    file);
            hw_doc_destroy(&doc);
            return 1;
        }
    }
    char tmp[] = "/tmp/hillwalk-verify-XXXXXX";
    if (!mkdtemp(tmp)) {
        fprintf(stderr, "hillwalk verify: cannot create a temporary folder: %s\n", strerror(errno));
        hw_doc_destroy(&doc);
        return 1;
    }
    int fails = 0;
    if (print)
        printf("# hillwalk verify: expected result hashes (hillwalk verify --print)\ncases:\n");
    for (int k = 0; k < NCASES; k++) {
        if (!want[k])
            continue;
        char got[64] = "";
        err[0] = '\0';
        int st = k == 0 ? case_walk(got, sizeof got, err, sizeof err)
                        : case_files(k, tmp, got, sizeof got, err, sizeof err);
        if (print) {
            if (st)
                fprintf(stderr, "hillwalk verify: %s: %s\n", case_names[k], err);
            else
                printf("  %s: \"%s\"\n", case_names[k], got);
            fails += st != 0;
            continue;
        }
        const char *exp = NULL;
        if (hw_node_string_opt(cases, case_names[k], &exp, err, sizeof err) || !exp) {
            printf("FAIL %-6s no expected hash for it in %s\n", case_names[k], file);
            fails++;
        } else if (st) {
            printf("FAIL %-6s did not run: %s\n", case_names[k], err);
            fails++;
        } else if (strcmp(exp, got) != 0) {
            printf("FAIL %-6s got %s, expected %s\n", case_names[k], got, exp);
            fails++;
        } else {
            printf("PASS %-6s %s\n", case_names[k], got);
        }
    }
    /* the temporary outputs: the two case folders (files only, no deeper folders) */
    for (int k = 1; k < NCASES; k++) {
        char d[4200], p[4500];
        snprintf(d, sizeof d, "%s/%s", tmp, case_names[k]);
        DIR *dp = opendir(d);
        for (struct dirent *e; dp && (e = readdir(dp));) {
            if (e->d_name[0] == '.')
                continue;
            snprintf(p, sizeof p, "%s/%s", d, e->d_name);
            remove(p);
        }
        if (dp)
            closedir(dp);
        remove(d);
    }
    remove(tmp);
    hw_doc_destroy(&doc);
    if (!print)
        printf("hillwalk verify: %s (%d case(s) failed)\n", fails ? "FAIL" : "PASS", fails);
    return fails ? 1 : 0;
}
