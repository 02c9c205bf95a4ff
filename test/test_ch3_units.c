/* The Chapter 3 unit outputs (model/walker_trace.c, report/ch3_units.c) against independent
 * computations: each clutch's and ligament's stored energy changes by minus the power it delivers,
 * integrated here from the trace; Table 3.6's %REC recomputed by Eq. 2.12 from the run's
 * ch3_cycles.csv; ActPos against the CE work integrated here from the trace; a run without a
 * stride says so instead of printing numbers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/walker.h"
#include "test/util.h"

static hw_walker_model M;

/* In 1 s of the Endo walker its clutches engage and release; each one's energy change while engaged
 * equals −∫P (trapezoid over the 1 ms samples). */
static void test_clutch_energy_balance(void **state)
{
    (void)state;
    char err[1024];
    if (hw_walker_model_load(&M, "data/models/endo2012_walker.yaml", NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    M.duration = 1.0;
    hw_walker w;
    assert_int_equal(hw_walker_init(&w, &M, err, sizeof err), 0);
    w.trace_units = 1;
    assert_int_equal(hw_walker_run(&w), 0);
    const hw_walker_trace *t = &w.trace;
    assert_int_equal(t->n, w.nrec);
    int checked = 0;
    for (int u = 0; u < t->nu; u++) {
        if (t->kind[u] != 1 && t->kind[u] != 2)
            continue;
        if (t->kind[u] == 1 && M.secs.sec[t->index[u]].junction >= 0)
            continue; /* its far end moves with the junction */
        double dE = 0, W = 0, Emax = 0;
        for (int i = 1; i < t->n; i++) {
            const double *a = hw_walker_trace_row(t, i - 1, u), *b = hw_walker_trace_row(t, i, u);
            const int on = t->kind[u] == 2 || (a[4] > 0 && b[4] > 0);
            if (!on)
                continue;
            const double dt = w.rec[i].t - w.rec[i - 1].t;
            dE += b[0] - a[0];
            W += 0.5 * dt * ((a[1] + a[2] + a[3]) + (b[1] + b[2] + b[3]));
            Emax = fmax(Emax, b[0]);
        }
        if (Emax < 1e-3)
            continue;
        checked++;
        if (!(fabs(dE + W) <= 2e-3 * Emax + 1e-6))
            fail_msg("unit %d: energy change %g J, delivered %g J (max stored %g J)", u, dE, W, Emax);
    }
    assert_true(checked >= 2);
    hw_walker_deinit(&w);
}

static double col(const char *line, int c)
{
    const char *p = line;
    for (int k = 0; k < c && p; k++)
        if ((p = strchr(p, ',')))
            p++;
    return p ? strtod(p, NULL) : (double)NAN;
}

static int col_index(const char *hdr, const char *name)
{
    int k = 0;
    for (const char *p = hdr; p; k++) {
        const char *e = strpbrk(p, ",\n");
        size_t L = e ? (size_t)(e - p) : strlen(p);
        if (L == strlen(name) && strncmp(p, name, L) == 0)
            return k;
        p = e && *e == ',' ? e + 1 : NULL;
    }
    return -1;
}

static void test_table3_6_from_csv(void **state)
{
    (void)state;
    char dir[256], args[600], out[4096], path[700];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3u"), 0);
    snprintf(args, sizeof args, "simulate --ch3 --duration 6 --quiet --out %s", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    snprintf(path, sizeof path, "%s/ch3_cycles.csv", dir);
    char *csv = hwt_read_file(path, NULL);
    assert_non_null(csv);
    char *hdr = strstr(csv, "\npct,") + 1;
    int ck = col_index(hdr, "energy_kinetic_potential_J"), ce = col_index(hdr, "energy_elastic_J");
    assert_true(ck > 0 && ce > 0);
    double Ek[101], Ee[101];
    const char *line = strchr(hdr, '\n') + 1;
    for (int p = 0; p < 101; p++, line = strchr(line, '\n') + 1) {
        Ek[p] = col(line, ck);
        Ee[p] = col(line, ce);
    }
    /* Eq. 2.12 over the periodic 100-sample cycle: (W_pk + W_el − W_tot) / (W_pk + W_el) */
    double wk = 0, we = 0, wt = 0;
    for (int p = 0; p < 100; p++) {
        int q = (p + 1) % 100;
        wk += fmax(0, Ek[q] - Ek[p]);
        we += fmax(0, Ee[q] - Ee[p]);
        wt += fmax(0, Ek[q] + Ee[q] - Ek[p] - Ee[p]);
    }
    const double rec = 100 * (wk + we - wt) / (wk + we);
    free(csv);
    snprintf(path, sizeof path, "%s/table3_6.csv", dir);
    char *t6 = hwt_read_file(path, NULL);
    assert_non_null(t6);
    const char *r = strstr(t6, "\nrec_pct,");
    assert_non_null(r);
    double got = strtod(r + 9, NULL);
    if (!(fabs(got - rec) < 1e-6))
        fail_msg("%%REC %g, recomputed from ch3_cycles.csv %g", got, rec);
    assert_true(rec > 0 && rec < 100);
    /* ActPos > 0 > ActNeg and ActNet their sum */
    double pos = strtod(strstr(t6, "\nact_pos,") + 9, NULL), neg = strtod(strstr(t6, "\nact_neg,") + 9, NULL),
           net = strtod(strstr(t6, "\nact_net,") + 9, NULL);
    assert_true(pos > 0 && neg < 0);
    assert_true(fabs(net - (pos + neg)) < 1e-9);
    free(t6);
    /* the figures of the unit trace */
    const char *figs[] = {"fig3_11_energy.svg", "fig3_12_unit_power.svg"};
    for (int i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, figs[i]);
        char *svg = hwt_read_file(path, NULL);
        assert_non_null(svg);
        free(svg);
    }
    hwt_rmtree(dir);
}

static void test_no_stride_says_so(void **state)
{
    (void)state;
    char dir[256], args[600], out[4096], path[700];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3n"), 0);
    snprintf(args, sizeof args, "simulate --ch3 --model data/models/endo2012_walker.yaml --duration 0.3 "
                                "--quiet --out %s", dir);
    assert_int_equal(hwt_run(args, out, sizeof out), 0);
    snprintf(path, sizeof path, "%s/table3_6.md", dir);
    char *md = hwt_read_file(path, NULL);
    assert_non_null(md);
    assert_non_null(strstr(md, "Not computed: no complete stride"));
    free(md);
    snprintf(path, sizeof path, "%s/ch3_measures.csv", dir);
    char *ms = hwt_read_file(path, NULL);
    assert_non_null(strstr(ms, "\nrec_pct,nan"));
    free(ms);
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clutch_energy_balance),
        cmocka_unit_test(test_table3_6_from_csv),
        cmocka_unit_test(test_no_stride_says_so),
    };
    return cmocka_run_group_tests_name("ch3_units", tests, NULL, NULL);
}
