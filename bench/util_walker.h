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

/* Print " <name> <share>%" for the (at most) rmax state components with the largest count[i],
 * i < n (at most 512), largest first, each as a share of tot; components with no count are left
 * out. */
static inline void bench_print_top(const hw_walker *w, const long *count, int n, long tot, int rmax)
{
    unsigned char used[512] = {0};
    if (n > 512)
        n = 512;
    for (int r = 0; r < rmax && tot; r++) {
        int best = -1;
        for (int i = 0; i < n; i++)
            if (!used[i] && (best < 0 || count[i] > count[best]))
                best = i;
        if (best < 0 || count[best] == 0)
            break;
        used[best] = 1;
        char nm[64];
        bench_comp_name(w, best, nm, sizeof nm);
        printf(" %s %.1f%%", nm, 100.0 * count[best] / tot);
    }
}

#endif
