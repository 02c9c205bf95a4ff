/* hillwalk benchmarks — helpers shared by bench/bench_*.c (header only: every benchmark is one
 * program built from its own file). */
#ifndef HW_BENCH_UTIL_H
#define HW_BENCH_UTIL_H

#include <time.h>

/* Seconds of CPU time of this process (CLOCK_PROCESS_CPUTIME_ID: every thread, not its children). */
static inline double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Seconds of wall-clock time since an arbitrary start (CLOCK_MONOTONIC). */
static inline double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#endif
