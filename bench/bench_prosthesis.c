/* bench_prosthesis — cost of one 1 kHz sample of the prosthesis controller (prosthesis/):
 *   build/bench/bench_prosthesis [strides]
 * Runs the controller on a synthetic gait (Winter-like ankle and knee sinusoids, stance 62 % of a
 * 1.14 s stride, foot flat at 6 %) for the given number of strides (default 2000, 2.3 M samples),
 * and prints ns per hw_pros_step over all samples (an untimed loop) and per ankle state (each call
 * timed: the backward-Euler solve of the virtual muscle dominates, longest in swing where the
 * muscle at low activation is stiffest). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "prosthesis/prosthesis.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static hw_pros_in gait(double t)
{
    const double T = 1.14, ph = fmod(t / T, 1.0), w = 2.0 * 3.14159265358979 / T;
    hw_pros_in in;
    in.ankle = 0.12 * sin(w * t) - 0.05 * sin(2 * w * t);
    in.ankle_vel = 0.12 * w * cos(w * t) - 0.1 * w * cos(2 * w * t);
    in.knee = 0.45 - 0.35 * cos(w * t - 0.6) + 0.12 * sin(3 * w * t);
    in.knee_vel = 0.35 * w * sin(w * t - 0.6) + 0.36 * w * cos(3 * w * t);
    in.heel = ph < 0.40;
    in.toe = ph >= 0.06 && ph < 0.62;
    return in;
}

int main(int argc, char **argv)
{
    const int strides = argc > 1 ? atoi(argv[1]) : 2000;
    if (strides <= 0 || strides > 1000000) {
        fprintf(stderr, "bench_prosthesis: strides must be 1..1000000\n");
        return 2;
    }
    const hw_pros_params p = hw_pros_default_params();
    const long n = (long)(strides * 1.14 / p.dt);
    hw_pros_in *in = malloc(sizeof *in * (size_t)n);
    if (!in)
        return 1;
    for (long k = 0; k < n; k++)
        in[k] = gait((double)k * p.dt);
    hw_pros_state st;
    if (hw_pros_init(&st, &p, &in[0]) != 0)
        return 1;
    double tstate[4] = {0}, acc = 0.0;
    long nstate[4] = {0}, events = 0;
    const double t0 = now_s();
    for (long k = 0; k < n; k++) {
        hw_pros_out o;
        const double a = now_s();
        hw_pros_step(&st, &p, &in[k], &o);
        const double b = now_s();
        tstate[o.ankle_state] += b - a;
        nstate[o.ankle_state]++;
        acc += o.torque;
        events += o.events != 0;
    }
    const double total = now_s() - t0;
    /* the whole run without per-call clocks */
    if (hw_pros_init(&st, &p, &in[0]) != 0)
        return 1;
    const double t1 = now_s();
    for (long k = 0; k < n; k++) {
        hw_pros_out o;
        hw_pros_step(&st, &p, &in[k], &o);
        acc += o.clutch;
    }
    const double bare = now_s() - t1;
    printf("bench_prosthesis: %ld samples (%d strides at 1 kHz), %ld with events\n", n, strides, events);
    printf("  hw_pros_step: %.0f ns per sample (timed loop %.0f ns incl. clock reads)\n",
           1e9 * bare / (double)n, 1e9 * total / (double)n);
    for (int s = 1; s <= 3; s++)
        printf("  ankle state A%d: %.0f ns per sample over %ld samples\n", s,
               nstate[s] ? 1e9 * tstate[s] / (double)nstate[s] : 0.0, nstate[s]);
    printf("  1 kHz budget used: %.4f %% of one core (checksum %.6g)\n", 100.0 * bare / ((double)n * p.dt),
           acc);
    free(in);
    return 0;
}
