/* bench_nsga2_cmd — what `hillwalk nsga2` costs beyond the algorithm (figures, not a test).
 *   build/bench/bench_nsga2_cmd [--quick]
 * For ZDT1 (serial, --workers 0) at N = 100, 1 000, 10 000 over G generations, the minimum over
 * rounds (7 at N = 100, else 3) of the CPU time of:
 *   algorithm   hw_nsga2_create + the generations (selection, variation, evaluation, sorting,
 *               survival), no checkpoint, no callback;
 *   command     hw_cmd_nsga2 in this process with its defaults (log.csv, checkpoint, indicators,
 *               front.csv/svg, hypervolume.svg, indicators.json into a folder under /tmp);
 *   process     the same command as a child `build/hillwalk nsga2 ...` (fork + exec, dynamic loading,
 *               the whole run: user + system CPU of the child);
 * and the ratios (command − algorithm) / algorithm, (process − algorithm) / algorithm; the last
 * lines state the process's ratio at each N against the target, 10 % at most.  Also: the child with
 * --indicators-every 1 (HV and IGD every generation). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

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

static double command(int N, int gens, const char *out)
{
    char pop[32], gen[32], *argv[20];
    args(argv, pop, gen, N, gens, out, NULL);
    int argc = 0;
    while (argv[argc])
        argc++;
    fflush(stdout);
    int saved = dup(1);
    FILE *null = freopen("/dev/null", "w", stdout); /* the command's summary line */
    double c0 = cpu_now();
    int rc = hw_cmd_nsga2(argc, argv);
    double dt = cpu_now() - c0;
    fflush(stdout);
    if (null)
        dup2(saved, 1);
    close(saved);
    if (rc != 0) {
        fprintf(stderr, "bench_nsga2_cmd: the command failed (%d)\n", rc);
        exit(1);
    }
    return dt;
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
    double u = (double)(r1.ru_utime.tv_sec - r0.ru_utime.tv_sec) + 1e-6 * (double)(r1.ru_utime.tv_usec - r0.ru_utime.tv_usec);
    double s = (double)(r1.ru_stime.tv_sec - r0.ru_stime.tv_sec) + 1e-6 * (double)(r1.ru_stime.tv_usec - r0.ru_stime.tv_usec);
    return u + s;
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
        double a = 1e300, c = 1e300, p = 1e300, pi = 1e300;
        for (int r = 0; r < rounds; r++) {
            double v = algorithm(N, gens);
            a = v < a ? v : a;
            v = command(N, gens, out);
            c = v < c ? v : c;
            v = process(exe, N, gens, out, NULL);
            p = v < p ? v : p;
            v = process(exe, N, gens, out, "1");
            pi = v < pi ? v : pi;
        }
        printf("  N = %5d, %3d generations, %d rounds: algorithm %.4f s (%.3f ms/gen); command in-process %.4f s "
               "(%+.1f %%); process %.4f s (%+.1f %%); process with indicators every generation %.4f s "
               "(%+.1f %%)\n", N, gens, rounds, a, 1e3 * a / gens, c, 100.0 * (c - a) / a, p, 100.0 * (p - a) / a,
               pi, 100.0 * (pi - a) / a);
        ratio[i] = 100.0 * (p - a) / a;
    }
    printf("the command as a process (start to exit, outputs written) beyond the algorithm, target at most "
           "+10 %%:\n");
    for (int i = 0; i < 3; i++)
        printf("  N = %5d: %+.1f %% (%s)\n", Ns[i], ratio[i], ratio[i] <= 10.0 ? "met" : "not met");
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", out);
    return system(cmd) == 0 ? 0 : 1;
}
