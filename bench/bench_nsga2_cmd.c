/* bench_nsga2_cmd — what `hillwalk nsga2` costs beyond the algorithm (figures, not a test).
 *   build/bench/bench_nsga2_cmd [--quick]
 * For ZDT1 (serial, --workers 0) at N = 100, 1 000, 10 000 over G generations, the minimum over
 * rounds (7 at N = 100, else 3) of the CPU time (user + system) of:
 *   algorithm   hw_nsga2_create + the generations (selection, variation, evaluation, sorting,
 *               survival), no checkpoint, no callback, in a forked child whose memory is fresh (its
 *               page faults are a new process's; this process's heap is never grown), with the
 *               command's malloc settings; "warm": the second of two runs in one child;
 *   command     hw_cmd_nsga2 with its defaults (log.csv, checkpoint, indicators, front.csv/svg,
 *               hypervolume.svg, indicators.json into a folder under /tmp) in such a child;
 *   process     the same command as a child `build/hillwalk nsga2 ...` (fork + exec, dynamic loading,
 *               the whole run);
 * and the ratios (x − algorithm) / algorithm; the last lines state the process's ratio at each N
 * against the target, 10 % at most.  Also: the child with --indicators-every 1 (HV and IGD every
 * generation). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "apps/cmds.h"
#include "bench/util.h"
#include "nsga2/nsga2.h"

static double algorithm(int N, int gens)
{
    hw_nsga2_bench b;
    hw_nsga2_bench_init(&b, "ZDT1", 0, 0, NULL, 0);
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = N;
    c.max_evals = 0;
    c.generations = gens;
    hw_nsga2_serial s = {hw_nsga2_bench_eval, &b};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2 *run;
    char err[256];
    double c0 = cpu_now();
    if (hw_nsga2_create(&run, &c, &b.prob, err, sizeof err) != 0 || hw_nsga2_solve(run, &ev, err, sizeof err) != 0) {
        fprintf(stderr, "bench_nsga2_cmd: %s\n", err);
        exit(1);
    }
    double dt = cpu_now() - c0;
    hw_nsga2_destroy(&run);
    return dt;
}

/* The malloc settings hw_cmd_nsga2 makes (apps/cmd_nsga2.c), for an algorithm run alike. */
static void command_malloc(void)
{
#if defined(__GLIBC__)
    (void)mallopt(M_MMAP_THRESHOLD, 256 << 20);
    (void)mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

static double rusage_s(const struct rusage *r0, const struct rusage *r1)
{
    return (double)(r1->ru_utime.tv_sec - r0->ru_utime.tv_sec) + 1e-6 * (double)(r1->ru_utime.tv_usec - r0->ru_utime.tv_usec) +
           (double)(r1->ru_stime.tv_sec - r0->ru_stime.tv_sec) + 1e-6 * (double)(r1->ru_stime.tv_usec - r0->ru_stime.tv_usec);
}

/* In a forked child (this process's heap stays small, so the child's memory is fresh: its page
 * faults are those of a new process): what = 0 the algorithm once, its user + system CPU (cold:
 * faulting its memory in); what = 1 the algorithm twice, the second's CPU (warm); what = 2 the
 * command (hw_cmd_nsga2 argv, no exec), its user + system CPU. */
static double in_child(int what, int N, int gens, char **cargv)
{
    int fd[2];
    if (pipe(fd) != 0) {
        perror("bench_nsga2_cmd: pipe");
        exit(1);
    }
    struct rusage r0, r1;
    getrusage(RUSAGE_CHILDREN, &r0);
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        command_malloc();
        double v = 0.0;
        if (what == 0)
            (void)algorithm(N, gens);
        else if (what == 1) {
            (void)algorithm(N, gens);
            v = algorithm(N, gens);
        } else {
            int argc = 0;
            while (cargv[argc])
                argc++;
            if (!freopen("/dev/null", "w", stdout) || hw_cmd_nsga2(argc, cargv) != 0)
                _exit(1);
        }
        if (write(fd[1], &v, sizeof v) != (ssize_t)sizeof v)
            _exit(1);
        _exit(0);
    }
    close(fd[1]);
    double v = -1.0;
    ssize_t got = read(fd[0], &v, sizeof v);
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (got != (ssize_t)sizeof v || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench_nsga2_cmd: the child run failed\n");
        exit(1);
    }
    getrusage(RUSAGE_CHILDREN, &r1);
    return what == 1 ? v : rusage_s(&r0, &r1);
}

static void args(char **argv, char *pop, char *gen, int N, int gens, const char *out, const char *extra)
{
    snprintf(pop, 32, "%d", N);
    snprintf(gen, 32, "%d", gens);
    int k = 0;
    static char *fixed[] = {"nsga2", "--problem", "ZDT1", "--workers", "0", "--quiet", "--force", "--out"};
    for (size_t i = 0; i < sizeof fixed / sizeof *fixed; i++)
        argv[k++] = fixed[i];
    argv[k++] = (char *)out;
    argv[k++] = "--pop";
    argv[k++] = pop;
    argv[k++] = "--generations";
    argv[k++] = gen;
    if (extra) {
        argv[k++] = "--indicators-every";
        argv[k++] = (char *)extra;
    }
    argv[k] = NULL;
}

static double process(const char *exe, int N, int gens, const char *out, const char *extra)
{
    char pop[32], gen[32], *argv[21];
    args(argv + 1, pop, gen, N, gens, out, extra);
    argv[0] = (char *)exe;
    argv[1] = "nsga2";
    struct rusage r0, r1;
    getrusage(RUSAGE_CHILDREN, &r0);
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout))
            _exit(127);
        execv(exe, argv);
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench_nsga2_cmd: %s failed\n", exe);
        exit(1);
    }
    getrusage(RUSAGE_CHILDREN, &r1);
    return rusage_s(&r0, &r1);
}

int main(int argc, char **argv)
{
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const char *exe = "build/hillwalk";
    if (access(exe, X_OK) != 0) {
        fprintf(stderr, "bench_nsga2_cmd: run from the checkout (needs %s)\n", exe);
        return 1;
    }
    char out[64];
    snprintf(out, sizeof out, "/tmp/bench_nsga2_cmd.%ld", (long)getpid());
    static const int Ns[3] = {100, 1000, 10000};
    double ratio[3];
    printf("bench_nsga2_cmd: ZDT1, serial; CPU s, minimum of the rounds (overhead = (x - algorithm) / algorithm)\n");
    for (int i = 0; i < 3; i++) {
        int N = Ns[i], gens = quick ? (N >= 10000 ? 5 : 50) : (N >= 10000 ? 25 : 250);
        int rounds = N <= 100 ? 7 : 3; /* the short runs vary most between rounds */
        double a = 1e300, w = 1e300, c = 1e300, p = 1e300, pi = 1e300;
        char pop[32], gen[32], *cargv[20];
        args(cargv, pop, gen, N, gens, out, NULL);
        for (int r = 0; r < rounds; r++) {
            double v = in_child(0, N, gens, NULL);
            a = v < a ? v : a;
            v = in_child(1, N, gens, NULL);
            w = v < w ? v : w;
            v = in_child(2, N, gens, cargv);
            c = v < c ? v : c;
            v = process(exe, N, gens, out, NULL);
            p = v < p ? v : p;
            v = process(exe, N, gens, out, "1");
            pi = v < pi ? v : pi;
        }
        printf("  N = %5d, %3d generations, %d rounds: algorithm %.4f s (%.3f ms/gen; warm %.4f s, %+.1f %%); "
               "command in a fresh process without exec %.4f s (%+.1f %%); process %.4f s (%+.1f %%; over the warm "
               "algorithm %+.1f %%); process with indicators every generation %.4f s (%+.1f %%)\n",
               N, gens, rounds, a, 1e3 * a / gens, w, 100.0 * (w - a) / a, c, 100.0 * (c - a) / a, p,
               100.0 * (p - a) / a, 100.0 * (p - w) / w, pi, 100.0 * (pi - a) / a);
        ratio[i] = 100.0 * (p - a) / a;
    }
    printf("the command as a process (start to exit, outputs written) beyond the algorithm in a fresh process,\n"
           "target at most +10 %%:\n");
    for (int i = 0; i < 3; i++)
        printf("  N = %5d: %+.1f %% (%s)\n", Ns[i], ratio[i], ratio[i] <= 10.0 ? "met" : "not met");
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", out);
    return system(cmd) == 0 ? 0 : 1;
}
