/* bench_nsga2_cmd — what `hillwalk nsga2` costs beyond the algorithm (figures, not a test).
 *   build/bench/bench_nsga2_cmd [--quick] [--rounds R] [--only N] [--exe PATH] [--compare PATH] [--same-out]
 *   build/bench/bench_nsga2_cmd --algorithm N G    (one algorithm run, then exit: for callgrind)
 * ZDT1, serial, at N = 100, 1 000, 10 000 (250, 250, 25 generations; --quick 50, 50, 5).  Each
 * round runs, one after the other, in this order:
 *   algorithm   in this process through the nsga2 library, the settings `hillwalk nsga2` gives it
 *               (seed 1, SBX and polynomial mutation at 20, p_c 0.9, p_m 1/n, the command's
 *               evaluation function and process memory settings, hw_cmd_nsga2_memory, its CPU
 *               time counted) but no checkpoint, no indicators, no
 *               callback, no output: hw_nsga2_create, hw_nsga2_solve, hw_nsga2_destroy, after
 *               malloc_trim(0) has returned this process's free memory to the kernel, so that the
 *               run faults its memory in as a new process does ("cold"), plus the malloc_trim(0)
 *               after the warm run, which returns those pages to the kernel as a process's exit
 *               does (a process pays both);
 *   warm        the same again at once (its pages are still mapped);
 *   command     hw_cmd_nsga2 in this process, cold likewise, with the command line below;
 *   process     that command line as a child, `PATH nsga2 --problem ZDT1 --pop N --generations G
 *               --workers 0 --quiet --out DIR` (PATH build/hillwalk), posix_spawn to exit:
 *               exec, dynamic loading if any, the whole run, exit; every output file written
 *               (log.csv, checkpoint.txt, front.csv, population.csv, front.svg, hypervolume.svg,
 *               indicators.json, report.html) with the command's defaults (checkpoint by time
 *               every 1 s and after the last generation, HV every 10 generations, IGD at the last).
 * --compare PATH: in every round also PATH's process, right after PATH's (another build of
 * hillwalk: the two alternate under the same load).  Each command run writes into a new folder (removed after, outside the timing); --same-out into
 * one folder with --force, as a repeated run does (its files are truncated).  CPU time is user +
 * system: CLOCK_PROCESS_CPUTIME_ID around the in-process runs, the child's rusage for the process.
 * Printed per N: the minimum over the rounds (the median in brackets) of each, and the ratios
 * (x - algorithm) / algorithm, with the load average before and after; and the page faults
 * (the kernel's page-faults event of perf stat, the median over the rounds) of each: the cold
 * algorithm pays its own first touches, the process pays those and its start's and outputs'.  Then what a start costs
 * on this machine: PATH nsga2 --help as a child (exec, start, exit: the floor of any command of
 * that program), and the CPU time of a page fault (first touch of a fresh anonymous page) and of
 * a page made present in bulk (madvise MADV_POPULATE_WRITE over 256 fresh pages, then touched).
 *
 * Instruction counts (load-independent) of the same two things, the algorithm alone in a process
 * and the command as a process, from exec to exit with the dynamic loader's work:
 *   valgrind --tool=callgrind --toggle-collect=bench_algorithm build/bench/bench_nsga2_cmd --algorithm N G
 *   valgrind --tool=callgrind build/hillwalk nsga2 --problem ZDT1 --pop N --generations G --workers 0
 *       --quiet --force --checkpoint-every 1000000s --out DIR
 * ("Collected"; the first counts bench_algorithm alone, the second everything).  The checkpoint
 * setting keeps the native run's one checkpoint, after the last generation: under valgrind's
 * slowdown the default 1 s would write more. */
#define _DEFAULT_SOURCE /* syscall(SYS_perf_event_open) */
#include <dirent.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <linux/perf_event.h>
#include <sys/syscall.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "apps/cmds.h"
#include "apps/farm_kinds.h"
#include "bench/util.h"
#include "nsga2/nsga2.h"

extern char **environ;

/* Return the free memory of this process to the kernel: the next run faults its pages in afresh.
 * Its CPU time, s. */
static double release_memory(void)
{
    double c0 = cpu_now();
#if defined(__GLIBC__)
    (void)malloc_trim(0);
#endif
    return cpu_now() - c0;
}

/* Page faults so far of this process and of its children that have exited: the traps (the kernel's
 * page-faults event, as perf stat -e page-faults counts them, children inherited) — not the pages
 * made present in bulk by madvise or MAP_POPULATE, which getrusage's ru_minflt counts too; -1
 * without the event (then ru_minflt of this process). */
static int fault_fd = -2;

static long faults_self(void)
{
#if defined(__linux__) && defined(SYS_perf_event_open)
    if (fault_fd == -2) {
        struct perf_event_attr a;
        memset(&a, 0, sizeof a);
        a.size = sizeof a;
        a.type = PERF_TYPE_SOFTWARE;
        a.config = PERF_COUNT_SW_PAGE_FAULTS;
        a.inherit = 1;
        a.exclude_hv = 1;
        fault_fd = (int)syscall(SYS_perf_event_open, &a, 0, -1, -1, 0);
    }
    long long v;
    if (fault_fd >= 0 && read(fault_fd, &v, sizeof v) == (ssize_t)sizeof v)
        return (long)v;
#endif
    struct rusage r;
    getrusage(RUSAGE_SELF, &r);
    return r.ru_minflt + r.ru_majflt;
}

/* The algorithm as hw_cmd_nsga2 runs it (its evaluation function, ZDT1 defaults), without
 * checkpoint, indicators, callback or output: its CPU time, s.  Not inlined: callgrind's
 * --toggle-collect names it. */
__attribute__((noinline)) double bench_algorithm(int N, int gens);
__attribute__((noinline)) double bench_algorithm(int N, int gens)
{
    double c0 = cpu_now();
    hw_nsga2_cli_eval ce;
    ce.delay_ms = 0;
    char err[256];
    if (hw_nsga2_bench_init(&ce.b, "ZDT1", 0, 0, err, sizeof err) != 0) {
        fprintf(stderr, "bench_nsga2_cmd: %s\n", err);
        exit(1);
    }
    hw_nsga2_config c = hw_nsga2_default_config();
    c.pop_size = N;
    c.max_evals = 0;
    c.generations = gens;
    hw_nsga2_serial s = {hw_nsga2_cli_eval_fn, &ce};
    hw_nsga2_evaluator ev = hw_nsga2_serial_evaluator(&s);
    hw_nsga2 *run = NULL;
    if (hw_nsga2_create(&run, &c, &ce.b.prob, err, sizeof err) != 0 || hw_nsga2_solve(run, &ev, err, sizeof err) != 0) {
        fprintf(stderr, "bench_nsga2_cmd: %s\n", err);
        exit(1);
    }
    hw_nsga2_destroy(&run);
    return cpu_now() - c0;
}

static double rusage_s(const struct rusage *r)
{
    return (double)r->ru_utime.tv_sec + 1e-6 * (double)r->ru_utime.tv_usec + (double)r->ru_stime.tv_sec +
           1e-6 * (double)r->ru_stime.tv_usec;
}

/* The command line (argv[0] "nsga2") into argv (room for 16), its numbers into pop and gen. */
static void command_args(char **argv, char *pop, char *gen, int N, int gens, const char *out)
{
    snprintf(pop, 32, "%d", N);
    snprintf(gen, 32, "%d", gens);
    char *a[] = {"nsga2", "--problem", "ZDT1", "--pop", pop, "--generations", gen, "--workers", "0", "--quiet",
                 "--force", "--out", (char *)out, NULL};
    memcpy(argv, a, sizeof a);
}

/* hw_cmd_nsga2 in this process, cold: its CPU time, s; its page faults into *faults. */
static double command_here(char **cargv, long *faults)
{
    int argc = 0;
    while (cargv[argc])
        argc++;
    (void)release_memory();
    const long f0 = faults_self();
    double c0 = cpu_now();
    int st = hw_cmd_nsga2(argc, cargv);
    double dt = cpu_now() - c0;
    *faults = faults_self() - f0;
    if (st != 0) {
        fprintf(stderr, "bench_nsga2_cmd: hw_cmd_nsga2 failed (status %d)\n", st);
        exit(1);
    }
    return dt;
}

/* exe with cargv (cargv[0] the subcommand) as a child from posix_spawn to exit, its stdout on
 * /dev/null: the child's CPU time, s; its page faults into *faults (NULL: not wanted). */
static double command_process(const char *exe, char **cargv, long *faults)
{
    char *argv[20];
    argv[0] = (char *)exe;
    int k = 0;
    while (cargv[k] && k < 18) {
        argv[k + 1] = cargv[k];
        k++;
    }
    argv[k + 1] = NULL;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    fflush(NULL);
    const long f0 = faults_self();
    int e = posix_spawn(&pid, exe, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (e != 0) {
        fprintf(stderr, "bench_nsga2_cmd: cannot start %s: %s\n", exe, strerror(e));
        exit(1);
    }
    int status = 0;
    struct rusage r0, r1;
    getrusage(RUSAGE_CHILDREN, &r0); /* the children waited for so far: this is the only one running */
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench_nsga2_cmd: %s failed\n", exe);
        exit(1);
    }
    getrusage(RUSAGE_CHILDREN, &r1);
    if (faults != NULL) /* the child's, counted into this process's inherited event at its exit */
        *faults = fault_fd >= 0 ? faults_self() - f0 : (r1.ru_minflt + r1.ru_majflt) - (r0.ru_minflt + r0.ru_majflt);
    return rusage_s(&r1) - rusage_s(&r0);
}

/* Remove folder dir and the files in it (a command's output folder holds files only). */
static void remove_out(const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL)
        return;
    struct dirent *e;
    char path[512];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        (void)unlink(path);
    }
    closedir(d);
    (void)rmdir(dir);
}

/* CPU time of one page fault, s: the first touch of each of 256 fresh anonymous pages (a private
 * map of /dev/zero), the minimum over 20 rounds; -1 if they cannot be mapped.  populate (not NULL)
 * gets the CPU time a page of the same costs when the 256 are made present by one
 * madvise(MADV_POPULATE_WRITE) instead (-1 without it). */
static double fault_cost(double *populate)
{
    const size_t page = (size_t)sysconf(_SC_PAGESIZE), np = 256;
    int fd = open("/dev/zero", O_RDWR);
    *populate = -1.0;
    if (fd < 0)
        return -1.0;
    double best = 1e300, bestp = 1e300;
    for (int r = 0; r < 40; r++) {
        char *m = mmap(NULL, page * np, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
        if (m == MAP_FAILED) {
            close(fd);
            return -1.0;
        }
        double c0 = cpu_now();
        int ok = 1;
        if (r % 2 == 0) {
            for (size_t i = 0; i < np; i++)
                ((volatile char *)m)[i * page] = 1;
        } else {
#if defined(MADV_POPULATE_WRITE)
            ok = madvise(m, page * np, MADV_POPULATE_WRITE) == 0;
            for (size_t i = 0; i < np; i++)
                ((volatile char *)m)[i * page] = 1;
#else
            ok = 0;
#endif
        }
        double dt = (cpu_now() - c0) / (double)np;
        if (r % 2 == 0)
            best = dt < best ? dt : best;
        else if (ok)
            bestp = dt < bestp ? dt : bestp;
        munmap(m, page * np);
    }
    close(fd);
    if (bestp < 1e300)
        *populate = bestp;
    return best;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static int cmp_long(const void *a, const void *b)
{
    long x = *(const long *)a, y = *(const long *)b;
    return x < y ? -1 : x > y;
}

/* the median of v (n, sorted here) */
static long median_long(long *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_long);
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/* minimum and median of v (n, sorted here) */
static void min_med(double *v, int n, double *mn, double *md)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    *mn = v[0];
    *md = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void print_load(const char *when)
{
    char la[128] = "";
    FILE *fp = fopen("/proc/loadavg", "r");
    if (fp != NULL) {
        if (fgets(la, sizeof la, fp) == NULL)
            la[0] = '\0';
        fclose(fp);
    }
    la[strcspn(la, "\n")] = '\0';
    printf("load average %s (/proc/loadavg): %s\n", when, la[0] ? la : "unknown");
}

#define MAX_ROUNDS 64

int main(int argc, char **argv)
{
    hw_cmd_nsga2_memory();
    if (argc == 4 && strcmp(argv[1], "--algorithm") == 0) {
        int N = atoi(argv[2]), G = atoi(argv[3]);
        if (N < 4 || N % 2 || G < 1) {
            fprintf(stderr, "bench_nsga2_cmd: --algorithm N G: N even >= 4, G >= 1\n");
            return 2;
        }
        printf("algorithm, N = %d, %d generations: %.4f s CPU\n", N, G, bench_algorithm(N, G));
        return 0;
    }
    int quick = 0, rounds_opt = 0, same_out = 0, only = 0;
    const char *exe = "build/hillwalk", *cmp_exe = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--same-out") == 0)
            same_out = 1;
        else if (strcmp(argv[i], "--rounds") == 0 && i + 1 < argc)
            rounds_opt = atoi(argv[++i]);
        else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc)
            only = atoi(argv[++i]);
        else if (strcmp(argv[i], "--exe") == 0 && i + 1 < argc)
            exe = argv[++i];
        else if (strcmp(argv[i], "--compare") == 0 && i + 1 < argc)
            cmp_exe = argv[++i];
        else {
            fprintf(stderr, "usage: bench_nsga2_cmd [--quick] [--rounds R] [--only N] [--exe PATH] [--compare PATH] [--same-out]\n"
                            "       bench_nsga2_cmd --algorithm N G\n");
            return 2;
        }
    }
    if (rounds_opt < 0 || rounds_opt > MAX_ROUNDS) {
        fprintf(stderr, "bench_nsga2_cmd: --rounds 1..%d\n", MAX_ROUNDS);
        return 2;
    }
    if (access(exe, X_OK) != 0 || (cmp_exe && access(cmp_exe, X_OK) != 0)) {
        fprintf(stderr, "bench_nsga2_cmd: run from the checkout (needs %s, or give --exe)\n",
                access(exe, X_OK) != 0 ? exe : cmp_exe);
        return 1;
    }
    char base[64], out[96];
    snprintf(base, sizeof base, "/tmp/bench_nsga2_cmd.%ld", (long)getpid());
    if (mkdir(base, 0755) != 0) {
        perror("bench_nsga2_cmd: mkdir");
        return 1;
    }
    printf("bench_nsga2_cmd: ZDT1, serial; CPU user + system, s: minimum over the rounds [median];\n"
           "  algorithm: the nsga2 library in this process (cold; warm: at once again), command: hw_cmd_nsga2\n"
           "  in this process (cold), process: %s nsga2 as a child, posix_spawn to exit; outputs into %s;\n"
           "  beyond = (x - algorithm) / algorithm\n",
           exe, same_out ? "one folder (--force)" : "a new folder each run");
    print_load("before");
    static const int Ns[3] = {100, 1000, 10000};
    double beyond[3][3];
    int done[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        if (only && Ns[i] != only)
            continue;
        done[i] = 1;
        int N = Ns[i], gens = quick ? (N >= 10000 ? 5 : 50) : (N >= 10000 ? 25 : 250);
        int rounds = rounds_opt > 0 ? rounds_opt : (N <= 100 ? 15 : 5); /* the short runs vary most */
        double va[MAX_ROUNDS], vw[MAX_ROUNDS], vc[MAX_ROUNDS], vp[MAX_ROUNDS], vq[MAX_ROUNDS] = {0};
        long fa[MAX_ROUNDS], fw[MAX_ROUNDS], fc[MAX_ROUNDS], fp[MAX_ROUNDS], fq[MAX_ROUNDS] = {0};
        char pop[32], gen[32], *cargv[16];
        for (int r = 0; r < rounds; r++) {
            (void)release_memory();
            long f0 = faults_self();
            double m0 = cpu_now();
            hw_cmd_nsga2_memory(); /* the process settings the command makes first, heap margin included */
            va[r] = cpu_now() - m0 + bench_algorithm(N, gens);
            long f1 = faults_self();
            vw[r] = bench_algorithm(N, gens);
            fa[r] = f1 - f0, fw[r] = faults_self() - f1;
            va[r] += release_memory(); /* the cold run's pages, which the warm one reused, go back */
            snprintf(out, sizeof out, "%s/%s", base, same_out ? "out" : "c");
            command_args(cargv, pop, gen, N, gens, out);
            vc[r] = command_here(cargv, &fc[r]);
            if (!same_out)
                remove_out(out);
            snprintf(out, sizeof out, "%s/%s", base, same_out ? "out" : "p");
            command_args(cargv, pop, gen, N, gens, out);
            vp[r] = command_process(exe, cargv, &fp[r]);
            if (!same_out)
                remove_out(out);
            if (cmp_exe) {
                vq[r] = command_process(cmp_exe, cargv, &fq[r]);
                if (!same_out)
                    remove_out(out);
            }
        }
        double a, am, w, wm, c, cm, p, pm;
        min_med(va, rounds, &a, &am);
        min_med(vw, rounds, &w, &wm);
        min_med(vc, rounds, &c, &cm);
        min_med(vp, rounds, &p, &pm);
        beyond[i][0] = 100.0 * (c - a) / a;
        beyond[i][1] = 100.0 * (p - a) / a;
        beyond[i][2] = 100.0 * (p - w) / w;
        printf("  N = %5d, %3d generations, %2d rounds: algorithm %.4f [%.4f] (%.3f ms/gen), warm %.4f [%.4f]; "
               "command %.4f [%.4f] (beyond %+.1f %%); process %.4f [%.4f] (beyond %+.1f %%, over the warm "
               "algorithm %+.1f %%)\n",
               N, gens, rounds, a, am, 1e3 * a / gens, w, wm, c, cm, beyond[i][0], p, pm, beyond[i][1], beyond[i][2]);
        printf("                 page faults (median): algorithm %ld, warm %ld; command %ld; process %ld\n",
               median_long(fa, rounds), median_long(fw, rounds), median_long(fc, rounds), median_long(fp, rounds));
        if (cmp_exe) {
            double q, qm;
            min_med(vq, rounds, &q, &qm);
            printf("                 --compare %s: process %.4f [%.4f] (beyond %+.1f %%; %+.2f ms against %s), "
                   "%ld page faults\n",
                   cmp_exe, q, qm, 100.0 * (q - a) / a, 1e3 * (q - p), exe, median_long(fq, rounds));
        }
        fflush(stdout);
    }
    char *help[] = {"nsga2", "--help", NULL};
    double hv[MAX_ROUNDS], h, hm;
    long hf[MAX_ROUNDS];
    for (int r = 0; r < 30 && r < MAX_ROUNDS; r++)
        hv[r] = command_process(exe, help, &hf[r]);
    min_med(hv, 30, &h, &hm);
    double pop_cost, fc = fault_cost(&pop_cost);
    printf("start and exit: %s nsga2 --help as a child %.2f ms [%.2f] (minimum of 30 [median]), %ld page faults; "
           "a page fault %.2f us, a page made present by madvise(MADV_POPULATE_WRITE) %.2f us\n",
           exe, 1e3 * h, 1e3 * hm, median_long(hf, 30), 1e6 * fc, 1e6 * pop_cost);
    print_load("after");
    printf("the command beyond the algorithm (minima), in this process / as a process / as a process over the warm "
           "algorithm:\n");
    for (int i = 0; i < 3; i++)
        if (done[i])
            printf("  N = %5d: %+.1f %% / %+.1f %% / %+.1f %%\n", Ns[i], beyond[i][0], beyond[i][1], beyond[i][2]);
    remove_out(out);
    (void)rmdir(base);
    return 0;
}
