/* bench_control — cost of one stimulation evaluation of a walker model's controller:
 *   build/bench/bench_control [model]
 * hw_ctrl_stimulation warm (the same call repeated) and cold (4 MiB of other memory touched before
 * each call, as between two right-hand-side times of a walk). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "model/walker.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static hw_walker_model M;
static unsigned char junk[4u << 20];

/* ns per call of hw_ctrl_stimulation; cold: evict before each. */
static double run(const hw_ctrl_data *d0, hw_ctrl_io *io, double *q, double *ang, int cold, long n,
                  double *check)
{
    hw_ctrl_data d = *d0;
    double S[HW_CTRL_MAX_MUSCLES], acc = 0.0, tsum = 0.0;
    for (long it = 0; it < n; it++) {
        q[4] = 1e-7 * (double)it;
        ang[0] = 1e-8 * (double)it;
        if ((it & 4095) == 0)
            d.state[0][0] = (d.state[0][0] + 1) % (M.ctrl.nmachines ? M.ctrl.machine[0].nstates : 1);
        if (cold)
            for (size_t z = 0; z < sizeof junk; z += 64)
                junk[z]++;
        double t0 = now_s();
        hw_ctrl_stimulation(&M.ctrl, &d, io, S);
        tsum += now_s() - t0;
        for (int m = 0; m < M.ctrl.nmuscles; m++)
            acc += S[m];
    }
    *check = acc;
    return 1e9 * tsum / (double)n;
}

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "data/models/gh2010.yaml";
    char err[1024];
    if (hw_walker_model_load(&M, model, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "bench_control: %s\n", err);
        return 1;
    }
    static hw_ctrl_data d;
    for (int m = 0; m < M.ctrl.nmachines; m++)
        for (int l = 0; l < HW_CTRL_MAX_LEGS; l++)
            d.state[m][l] = M.ctrl.machine[m].initial[l];
    static double q[HW_MAX_Q], qd[HW_MAX_Q], ang[HW_MAX_BODIES], om[HW_MAX_BODIES], py[HW_MAX_POINTS];
    static double f[HW_CTRL_MAX_MUSCLES], l[HW_CTRL_MAX_MUSCLES], v[HW_CTRL_MAX_MUSCLES];
    double load[HW_CTRL_MAX_LEGS] = {0.5, 0.5};
    for (int i = 0; i < HW_CTRL_MAX_MUSCLES; i++) {
        f[i] = 0.3 + 0.01 * i;
        l[i] = 0.9;
    }
    for (int i = 0; i < HW_MAX_POINTS; i++)
        py[i] = 1.0;
    hw_ctrl_io io[HW_CTRL_MAX_DELAYS];
    for (int k = 0; k < HW_CTRL_MAX_DELAYS; k++)
        io[k] = (hw_ctrl_io){q, qd, ang, om, py, f, l, v, load};
    printf("bench_control: %s, %d terms, %d muscles\n", model, M.ctrl.nterms, M.ctrl.nmuscles);
    for (int cold = 0; cold < 2; cold++) {
        const long n = cold ? 100000 : 1000000;
        double c0;
        double t0 = run(&d, io, q, ang, cold, n, &c0);
        printf("  %s: hw_ctrl_stimulation %6.1f ns per call (timer included; checksum %.6g)\n",
               cold ? "cold" : "warm", t0, c0);
    }
    return 0;
}
