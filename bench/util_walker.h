/* hillwalk benchmarks — walker helpers shared by bench/bench_*.c (header only, like bench/util.h). */
#ifndef HW_BENCH_UTIL_WALKER_H
#define HW_BENCH_UTIL_WALKER_H

#include <stdio.h>

#include "model/walker.h"

/* Name of state component i of walker w into buf (q.<coord>, qd.<coord>, a.<muscle>, lce.<muscle>,
 * energy.<k>). */
static inline void bench_comp_name(const hw_walker *w, int i, char *buf, size_t n)
{
    const hw_walker_model *m = w->m;
    static const char *const base[3] = {"x", "y", "theta"};
    if (i >= w->off_e) {
        snprintf(buf, n, "energy.%d", i - w->off_e);
    } else if (i >= w->off_l) {
        snprintf(buf, n, "lce.%s", m->mus.m[i - w->off_l].name);
    } else if (i >= w->off_a) {
        snprintf(buf, n, "a.%s", m->mus.m[i - w->off_a].name);
    } else {
        int qd = i >= w->off_qd;
        int k = qd ? i - w->off_qd : i - w->off_q;
        snprintf(buf, n, "%s.%s", qd ? "qd" : "q", k < 3 ? base[k] : m->skel.body[k - 2].joint_name);
    }
}

#endif
