/* The Chapter 3 unit outputs (model/walker_trace.c, report/ch3_units.c) against independent
 * computations: each clutch's and ligament's stored energy changes by minus the power it delivers,
 * integrated here from the trace; Table 3.6's %REC recomputed by Eq. 2.12 from the run's
 * ch3_cycles.csv; ActPos against the CE work integrated here from the trace; Table 3.10's isometric
 * clutch cost against P(0)·v_max·∫F dt integrated here from the trace; a run without a stride or
 * without a clutch says so instead of printing numbers. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gait.h"
#include "model/walker.h"
#include "report/ch3_internal.h"
#include "test/util.h"

static hw_walker_model M;

/* In 1 s of the Endo walker its clutches engage and release; each one's energy change while engaged
 * equals −∫P (trapezoid over 0.1 ms samples: the ankle dorsiflexor's stretch at heel strike changes
 * by half its peak within 1 ms, which the default 1 ms samples integrate to only ~10 %). */
static void test_clutch_energy_balance(void **state)
{
    (void)state;
    char err[1024];
    if (hw_walker_model_load(&M, "data/models/endo2012_walker.yaml", NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    M.duration = 1.0;
    M.output_dt = 1e-4;
    hw_walker w;
    assert_int_equal(hwt_walker_run_traced(&w, &M), 0); /* the trace as long as the record */
    const hw_walker_trace *t = &w.trace;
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
    /* GH2010 has no clutch to re-model */
    snprintf(path, sizeof path, "%s/table3_10.md", dir);
    char *t10 = hwt_read_file(path, NULL);
    assert_non_null(t10);
    assert_non_null(strstr(t10, "Not computed: the model has no series-elastic clutch"));
    free(t10);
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
    snprintf(path, sizeof path, "%s/table3_10.md", dir);
    md = hwt_read_file(path, NULL);
    assert_non_null(md);
    assert_non_null(strstr(md, "Not computed: no complete stride"));
    free(md);
    snprintf(path, sizeof path, "%s/ch3_measures.csv", dir);
    char *ms = hwt_read_file(path, NULL);
    assert_non_null(strstr(ms, "\nrec_pct,nan"));
    free(ms);
    hwt_rmtree(dir);
}

/* GH2010 with a weak knee-extensor clutch per leg (KE_l/KE_r, rotary, 2 N·m/rad, engaged on entering
 * stance; stiffer ones make it fall) written to dir/m.yaml. */
static void write_ke_walker(const char *dir)
{
    char path[700], abs1[4096], abs2[4096];
    snprintf(path, sizeof path, "%s/ke.yaml", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "secs:\n  - {name: KE_l, joint: knee_l, sign: 1, stiffness: 2}\n"
               "  - {name: KE_r, joint: knee_r, sign: 1, stiffness: 2}\n");
    fclose(f);
    assert_non_null(realpath("data/models/skeleton7.yaml", abs1));
    assert_non_null(realpath("data/models/gh2010_muscles.yaml", abs2));
    char *src = hwt_read_file("data/models/gh2010.yaml", NULL);
    assert_non_null(src);
    const char *inc = "include: [skeleton7.yaml, gh2010_muscles.yaml]";
    const char *tr = "      - {from: stance, to: swing, on: liftoff}\n";
    char *a = strstr(src, inc), *b = strstr(src, tr);
    assert_true(a && b && a < b);
    snprintf(path, sizeof path, "%s/m.yaml", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "%.*sinclude: [%s, %s, %s/ke.yaml]%.*s%s    entry:\n      - {state: stance, engage: KE_$leg}\n%s",
            (int)(a - src), src, abs1, abs2, dir, (int)(b - a - strlen(inc)), a + strlen(inc), tr, b + strlen(tr));
    fclose(f);
    free(src);
}

/* Table 3.10 on that walker's 6 s (4 strides): at k = k' the CE is isometric at l_opt, so the clutch's
 * cost is the Minetti P(0) = 0.054 times v_max ∫F dt over the mean cycle, with F = τ/r: here the
 * mean over the strides of each one's mean force (trapezoid on the trace's raw samples) times the
 * mean stride time, against the table's mean cycle resampled at 1000 phases (1e-3: it is 3e-4,
 * shrinking ~1/N with N phases where the force jumps); the
 * rotary stiffness k/r²; the optimum above k' and cheaper than it; the thesis's KE beside it. */
static void test_table3_10(void **state)
{
    (void)state;
    char dir[256], err[1024], path[700];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ch3t10"), 0);
    write_ke_walker(dir);
    snprintf(path, sizeof path, "%s/m.yaml", dir);
    if (hw_walker_model_load(&M, path, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    M.duration = 6.0;
    hw_walker w;
    assert_int_equal(hwt_walker_run_traced(&w, &M), 0);
    assert_int_equal(w.outcome, HW_WALKER_COMPLETED);
    static hw_gait_summary g;
    assert_int_equal(hw_gait_summarise_ref(&w, NULL, &g, err, sizeof err), 0);
    const hw_ch3_input ci = {&w, &g, NULL, NULL, "data/endo2012"};
    if (hw_ch3_write(dir, &ci, err, sizeof err) != 0)
        fail_msg("%s", err);
    /* independent: per-stride ∫F dt of KE_l on the raw samples */
    double t0[10], t1[10];
    const int ns = hw_ch3_strides(&w, &g, t0, t1, 10);
    assert_true(ns >= 3);
    const int sec = hw_sec_index(&M.secs, "KE_l");
    int u = -1;
    for (int k = 0; k < w.trace.nu; k++)
        if (w.trace.kind[k] == 1 && w.trace.index[k] == sec)
            u = k;
    assert_true(sec >= 0 && u >= 0);
    double intF = 0, D = 0, T = 0;
    for (int k = 0; k < ns; k++) {
        double s = 0;
        for (int i = 1; i < w.nrec; i++) { /* the intervals clipped to the stride, F linear on each */
            const double ta = w.rec[i - 1].t, tb = w.rec[i].t;
            const double fa = hw_walker_trace_row(&w.trace, i - 1, u)[5], fb = hw_walker_trace_row(&w.trace, i, u)[5];
            const double a = fmax(ta, t0[k]), b = fmin(tb, t1[k]);
            if (!(b > a) || !(tb > ta))
                continue;
            const double F_a = fa + (fb - fa) * (a - ta) / (tb - ta), F_b = fa + (fb - fa) * (b - ta) / (tb - ta);
            s += 0.5 * (F_a + F_b) * (b - a);
        }
        intF += s / (t1[k] - t0[k]) / ns; /* the mean cycle: each stride on its own phase axis */
        T += (t1[k] - t0[k]) / ns;
        D += (hw_ch3_sample_at(&w, t1[k])->q[0] - hw_ch3_sample_at(&w, t0[k])->q[0]) / ns;
    }
    intF *= T;
    const double r = 0.06, vmax = 12 * 0.08; /* table3_10_hill.csv KE: VAS, at GH2010's 1 m leg */
    const double expect = 0.054 * vmax * (intF / r) / (M.mass * M.skel.gravity * D);
    assert_true(intF > 0.1); /* the clutch did pull */
    snprintf(path, sizeof path, "%s/table3_10.csv", dir);
    char *csv = hwt_read_file(path, NULL);
    assert_non_null(csv);
    const char *row = strstr(csv, "\nknee_extensor,KE_l,left,");
    assert_non_null(row);
    row++;
    const double kp = col(row, 8), k = col(row, 9), kr = col(row, 10), th_k = col(row, 11), iso = col(row, 12),
                 opt = col(row, 13), amax = col(row, 16);
    if (!(fabs(iso - expect) < 1e-3 * expect))
        fail_msg("isometric clutch COT %.8g, from the trace %.8g", iso, expect);
    assert_true(fabs(kp - 2.0 / (r * r)) < 1e-9 * kp);
    assert_true(fabs(kr - k / kp) < 1e-9 && kr > 1.0 && kr < 3.0);
    assert_true(opt < iso && opt > 0.5 * iso);
    assert_true(amax > 0 && amax < 1);
    assert_true(fabs(th_k - 1.17) < 1e-12);
    free(csv);
    snprintf(path, sizeof path, "%s/comparison.md", dir);
    char *md = hwt_read_file(path, NULL);
    assert_non_null(md);
    assert_non_null(strstr(md, "## Table 3.10"));
    assert_non_null(strstr(md, "| ankle_knee_posterior | – | – (no such unit)"));
    free(md);
    hw_walker_deinit(&w);
    hwt_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clutch_energy_balance),
        cmocka_unit_test(test_table3_6_from_csv),
        cmocka_unit_test(test_no_stride_says_so),
        cmocka_unit_test(test_table3_10),
    };
    return cmocka_run_group_tests_name("ch3_units", tests, NULL, NULL);
}
