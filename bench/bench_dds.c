/* bench_dds — the live publisher's cost (simulate --live), on loopback.
 *   build/bench/bench_dds [model] [rate_hz]      (defaults data/models/gh2010.yaml, 100)
 * In one process: the model's walk (20 s for GH2010) without an observer and with the live
 * publisher at rate_hz, first with no reader on the domain, then with a `hillwalk monitor` process
 * reading every sample ($HILLWALK or build/hillwalk); rounds alternate (BENCH_DDS_ROUNDS, default
 * 5) and the minimum wall time of each is compared.  Then the cost of one sample: on the walk's
 * thread (hw_live_publish queues it) and on the publisher's writer thread (dds_write), without and
 * with the reader.  BENCH_DDS_ROS2=1 adds the ROS 2 JointState writer (simulate --live --ros2): the
 * writer thread then writes two samples per sample.  CYCLONEDDS_URI is set to test/data/cyclonedds-loopback.xml (run from the
 * repository root): no traffic leaves the host. */
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dds/live.h"
#include "model/walker.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One walk; its wall time (s), or -1.  *samples: samples the publisher wrote; *cpu (if lv): the
 * writer thread's CPU time during the walk and its drain, s. */
static double walk(const hw_walker_model *m, hw_live *lv, long *samples, double *cpu)
{
    static hw_walker w;
    char err[512];
    if (hw_walker_init(&w, m, err, sizeof err) != 0) {
        fprintf(stderr, "bench_dds: %s\n", err);
        return -1;
    }
    if (lv)
        hw_live_attach(lv, &w);
    const long p0 = lv ? hw_live_published(lv) : 0;
    const double c0 = lv ? hw_live_writer_cpu(lv) : 0.0;
    const double t0 = now_s();
    int rc = hw_walker_run(&w);
    const double dt = now_s() - t0;
    if (samples && lv)
        *samples = hw_live_published(lv) - p0;
    if (cpu && lv)
        *cpu = hw_live_writer_cpu(lv) - c0;
    hw_walker_deinit(&w);
    return rc == 0 ? dt : -1;
}

/* The cost of one sample (a fresh walk of m, its last sample queued 20000 times in batches of 200,
 * each batch drained before the next): us_queue = µs per hw_live_publish call on the walk's thread,
 * us_write = µs of the writer thread's CPU per sample written.
 * 0, or -1 if a sample was dropped or the walk failed. */
static int per_sample(const hw_walker_model *m, hw_live *lv, double *us_queue, double *us_write)
{
    static hw_walker w;
    char err[512];
    if (hw_walker_init(&w, m, err, sizeof err) != 0)
        return -1;
    if (hw_walker_run(&w) != 0 || w.nrec < 1) {
        hw_walker_deinit(&w);
        return -1;
    }
    const hw_walker_sample *s = &w.rec[w.nrec - 1];
    const double *y = hw_walker_state(&w);
    const int batches = 100, per = 200;
    double tq = 0.0;
    const long p0 = hw_live_published(lv), d0 = hw_live_dropped(lv);
    const double c0 = hw_live_writer_cpu(lv);
    for (int b = 0; b < batches; b++) {
        const double tb = now_s();
        for (int i = 0; i < per; i++)
            hw_live_publish(lv, &w, s, y);
        tq += now_s() - tb;
        (void)hw_live_published(lv); /* waits until the batch is written */
    }
    const double tw = hw_live_writer_cpu(lv) - c0;
    const long np = hw_live_published(lv) - p0;
    hw_walker_deinit(&w);
    *us_queue = tq / (batches * per) * 1e6;
    *us_write = tw / (double)(np > 0 ? np : 1) * 1e6;
    return hw_live_dropped(lv) == d0 ? 0 : -1;
}

static double min_of(const double *v, int n)
{
    double m = v[0];
    for (int i = 1; i < n; i++)
        m = v[i] < m ? v[i] : m;
    return m;
}

/* Alternate rounds of no observer (a) and the publisher (b); *cpu: the writer's least CPU time
 * per walk. */
static int rounds(const hw_walker_model *m, hw_live *lv, int r, double *a, double *b, long *ns,
                  double *cpu)
{
    *cpu = 1e30;
    for (int i = 0; i < r; i++) {
        double c = 0.0;
        a[i] = walk(m, NULL, NULL, NULL);
        b[i] = walk(m, lv, ns, &c);
        *cpu = c < *cpu ? c : *cpu;
        if (a[i] < 0 || b[i] < 0)
            return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "data/models/gh2010.yaml";
    const double rate = argc > 2 ? atof(argv[2]) : 100.0;
    const char *rs = getenv("BENCH_DDS_ROUNDS");
    int r = rs ? atoi(rs) : 5;
    r = r < 1 ? 1 : r > 50 ? 50 : r;
    char cwd[PATH_MAX], uri[PATH_MAX + 64];
    if (!getcwd(cwd, sizeof cwd) || access("test/data/cyclonedds-loopback.xml", R_OK) != 0) {
        fprintf(stderr, "bench_dds: run from the repository root (needs test/data/"
                        "cyclonedds-loopback.xml)\n");
        return 1;
    }
    snprintf(uri, sizeof uri, "file://%s/test/data/cyclonedds-loopback.xml", cwd);
    setenv("CYCLONEDDS_URI", uri, 1);
    static hw_walker_model m;
    char err[1024];
    if (hw_walker_model_load(&m, model, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "bench_dds: %s\n", err);
        return 1;
    }
    const int domain = 100 + (int)(getpid() % 120);
    hw_live_config lc = hw_live_default_config();
    lc.domain = domain;
    lc.rate_hz = rate;
    lc.run_id = "bench_dds";
    lc.wait_s = 10.0;
    lc.ros2 = getenv("BENCH_DDS_ROS2") && strcmp(getenv("BENCH_DDS_ROS2"), "1") == 0;
    hw_live *lv = NULL;
    if (hw_live_open(&lv, &lc, err, sizeof err) != 0) {
        fprintf(stderr, "bench_dds: %s\n", err);
        return 1;
    }
    double a[50], b[50], a2[50], c[50];
    long ns = 0;
    double cpu0 = 0.0, cpu1 = 0.0;
    printf("bench_dds: %s, %.0f s walk, live at %g Hz (simulated time)%s, %d alternating rounds, "
           "domain %d on loopback\n",
           model, m.duration, rate, lc.ros2 ? " with the ROS 2 JointState" : "", r, domain);
    if (rounds(&m, lv, r, a, b, &ns, &cpu0) != 0)
        return 1;
    double q0 = 0, w0 = 0, q1 = 0, w1 = 0;
    if (per_sample(&m, lv, &q0, &w0) != 0)
        fprintf(stderr, "bench_dds: samples dropped in the per-sample run (no reader)\n");
    /* a reader in another process: the monitor */
    char dom[16];
    snprintf(dom, sizeof dom, "%d", domain);
    const char *bin = getenv("HILLWALK") ? getenv("HILLWALK") : "build/hillwalk";
    pid_t mon = fork();
    if (mon == 0) {
        int fd = open("/dev/null", O_WRONLY);
        dup2(fd, 1);
        dup2(fd, 2);
        execl(bin, bin, "monitor", "--domain", dom, "--duration", "600", "--lines", (char *)NULL);
        _exit(127);
    }
    const int have_reader = mon > 0 && hw_live_wait_reader(lv);
    const long d_before = hw_live_dropped(lv);
    int rc = have_reader ? rounds(&m, lv, r, a2, c, &ns, &cpu1) : -1;
    const long dropped = hw_live_dropped(lv) - d_before;
    if (rc == 0 && per_sample(&m, lv, &q1, &w1) != 0)
        fprintf(stderr, "bench_dds: samples dropped in the per-sample run (monitor)\n");
    if (mon > 0) {
        kill(mon, SIGTERM);
        waitpid(mon, NULL, 0);
    }
    hw_live_close(lv);
    if (!have_reader || rc != 0) {
        fprintf(stderr, "bench_dds: the monitor (%s) did not connect, or a walk failed\n", bin);
        return 1;
    }
    const double ma = min_of(a, r), mb = min_of(b, r), ma2 = min_of(a2, r), mc = min_of(c, r);
    printf("  no reader:   walk %.4f s without publishing, %.4f s with (%ld samples): %+.2f %%\n",
           ma, mb, ns, 100.0 * (mb / ma - 1.0));
    printf("  monitor:     walk %.4f s without publishing, %.4f s with (%ld samples): %+.2f %%\n",
           ma2, mc, ns, 100.0 * (mc / ma2 - 1.0));
    printf("  per sample:  walk's thread %.3f us (queue); writer thread %.2f us (no reader), "
           "%.2f us (monitor reading)\n",
           q1, w0, w1);
    printf("  per walk:    %.3f ms on the walk's thread (%.2f %% of the walk) for %ld samples at %g Hz;"
           " writer thread CPU %.1f ms (no reader), %.1f ms (monitor reading); samples dropped by a"
           " full queue in the walks with the monitor: %ld\n",
           1e-3 * q1 * (double)ns, 100.0 * 1e-6 * q1 * (double)ns / ma, ns, rate, 1e3 * cpu0,
           1e3 * cpu1, dropped);
    (void)q0;
    return 0;
}
