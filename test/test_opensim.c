/* OpenSim files (report/opensim.h, report/walker_opensim.h): every file is read back by a reader that
 * applies OpenSim's storage rules (a name line, key=value lines with version=1, nRows, nColumns and
 * inDegrees, free text lines without '=', "endheader", one label line of nColumns unique labels
 * starting with "time", exactly nRows rows of nColumns numbers with increasing time); the walker's
 * coordinates are checked against the joint positions themselves (OpenSim's knee is flexion
 * negative), the pelvis origin against the hip, the feet's loads against the record, and
 * external_loads.xml against the columns of grf.mot. */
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
#include "report/opensim.h"
#include "report/walker_opensim.h"
#include "test/util.h"

/* ---- a reader with OpenSim's rules ------------------------------------------------------------- */

#define MAXC 48
#define MAXR 4096

typedef struct sto {
    int nrows, ncols, in_degrees, ntext;
    char label[MAXC][48];
    double *v; /* nrows × ncols, time in column 0 */
} sto;

/* 0, or the 1-based line that breaks a rule (message in why). */
static int sto_read(const char *path, sto *t, char *why, size_t nw)
{
    memset(t, 0, sizeof *t);
    t->nrows = t->ncols = t->in_degrees = -1;
    char *s = hwt_read_file(path, NULL);
    if (!s) return snprintf(why, nw, "cannot read"), 1;
    int line = 0, version = 0, ended = 0, row = 0, have_labels = 0;
    char *save = NULL;
    for (char *ln = strtok_r(s, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
        line++;
        if (line == 1) {
            if (!*ln || strchr(ln, '=')) goto bad_name;
            continue;
        }
        if (!ended) {
            if (!strcmp(ln, "endheader")) {
                ended = 1;
                continue;
            }
            char *eq = strchr(ln, '=');
            if (!eq) {
                t->ntext++;
                continue;
            }
            *eq = 0;
            if (!strcmp(ln, "version")) version = atoi(eq + 1);
            else if (!strcmp(ln, "nRows")) t->nrows = atoi(eq + 1);
            else if (!strcmp(ln, "nColumns")) t->ncols = atoi(eq + 1);
            else if (!strcmp(ln, "inDegrees")) t->in_degrees = !strcmp(eq + 1, "yes") ? 1 : !strcmp(eq + 1, "no") ? 0 : -2;
            else return snprintf(why, nw, "unknown key %s", ln), free(s), line;
            continue;
        }
        if (!have_labels) {
            if (version != 1 || t->nrows < 1 || t->ncols < 2 || t->ncols > MAXC || t->in_degrees < 0 ||
                t->nrows > MAXR)
                return snprintf(why, nw, "header: version %d nRows %d nColumns %d inDegrees %d", version, t->nrows,
                                t->ncols, t->in_degrees), free(s), line;
            int c = 0;
            for (char *p = ln, *e; p; p = e ? e + 1 : NULL, c++) {
                e = strchr(p, '\t');
                size_t L = e ? (size_t)(e - p) : strlen(p);
                if (c >= t->ncols || L == 0 || L >= sizeof t->label[0] || memchr(p, ' ', L))
                    return snprintf(why, nw, "label %d", c + 1), free(s), line;
                memcpy(t->label[c], p, L);
                t->label[c][L] = 0;
                for (int j = 0; j < c; j++)
                    if (!strcmp(t->label[j], t->label[c])) return snprintf(why, nw, "label %s twice", t->label[c]), free(s), line;
            }
            if (c != t->ncols || strcmp(t->label[0], "time"))
                return snprintf(why, nw, "%d labels for nColumns %d, first %s", c, t->ncols, t->label[0]), free(s), line;
            have_labels = 1;
            t->v = malloc(sizeof(double) * (size_t)t->nrows * (size_t)t->ncols);
            continue;
        }
        if (row >= t->nrows) return snprintf(why, nw, "more rows than nRows %d", t->nrows), free(s), line;
        char *p = ln;
        for (int c = 0; c < t->ncols; c++) {
            char *e;
            double x = strtod(p, &e);
            if (e == p || !isfinite(x) || (c + 1 < t->ncols ? *e != '\t' : *e != 0))
                return snprintf(why, nw, "row %d column %d", row + 1, c + 1), free(s), line;
            t->v[(size_t)row * (size_t)t->ncols + (size_t)c] = x;
            p = e + 1;
        }
        if (row > 0 && !(t->v[(size_t)row * (size_t)t->ncols] > t->v[(size_t)(row - 1) * (size_t)t->ncols]))
            return snprintf(why, nw, "time not increasing"), free(s), line;
        row++;
    }
    free(s);
    if (!ended || !have_labels || row != t->nrows) return snprintf(why, nw, "%d rows for nRows %d", row, t->nrows), line + 1;
    return 0;
bad_name:
    free(s);
    return snprintf(why, nw, "first line must be the name"), 1;
}

static int col(const sto *t, const char *name)
{
    for (int c = 0; c < t->ncols; c++)
        if (!strcmp(t->label[c], name)) return c;
    return -1;
}

static double at(const sto *t, int r, int c) { return t->v[(size_t)r * (size_t)t->ncols + (size_t)c]; }

static void read_ok(const char *path, sto *t)
{
    char why[200] = "";
    int line = sto_read(path, t, why, sizeof why);
    if (line) fprintf(stderr, "%s:%d: %s\n", path, line, why);
    assert_int_equal(line, 0);
}

/* ---- the generic writers ------------------------------------------------------------------------ */

static void test_table_and_grf(void **state)
{
    (void)state;
    char dir[256], p[300], err[256] = "";
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "osim"), 0);
    double t[5] = {0, 0.01, 0.02, 0.03, 0.04}, q[15];
    for (int i = 0; i < 15; i++) q[i] = 0.5 * i;
    const char *cn[3] = {"pelvis_tx", "hip_flexion_r", "knee_angle_r"};
    snprintf(p, sizeof p, "%s/k.sto", dir);
    assert_int_equal(hw_opensim_write_table(p, "kin", "two lines\nof text", 1, 5, t, 3, cn, q, err, sizeof err), 0);
    sto s;
    read_ok(p, &s);
    assert_int_equal(s.nrows, 5);
    assert_int_equal(s.ncols, 4);
    assert_int_equal(s.in_degrees, 1);
    assert_int_equal(s.ntext, 2);
    assert_int_equal(col(&s, "knee_angle_r"), 3);
    assert_true(at(&s, 4, 3) == 7 && at(&s, 4, 0) == 0.04);
    free(s.v);
    /* bad input: a note OpenSim would misread, non-finite data, time not increasing, bad labels */
    assert_int_equal(hw_opensim_write_table(p, "kin", "a=b", 1, 5, t, 3, cn, q, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "'='"));
    assert_int_equal(hw_opensim_write_table(p, "kin", "x endheader", 1, 5, t, 3, cn, q, err, sizeof err), HW_ERR_INVALID);
    q[7] = NAN;
    assert_int_equal(hw_opensim_write_table(p, "kin", NULL, 1, 5, t, 3, cn, q, err, sizeof err), HW_ERR_NONFINITE);
    assert_non_null(strstr(err, "row 3"));
    q[7] = 0;
    t[2] = 0.01;
    assert_int_equal(hw_opensim_write_table(p, "kin", NULL, 1, 5, t, 3, cn, q, err, sizeof err), HW_ERR_INVALID);
    t[2] = 0.02;
    const char *bad[3] = {"a", "b c", "d"};
    assert_int_equal(hw_opensim_write_table(p, "kin", NULL, 1, 5, t, 3, bad, q, err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hw_opensim_write_table("/nonexistent/k.sto", "kin", NULL, 1, 5, t, 3, cn, q, err, sizeof err),
                     HW_ERR_IO);

    /* GRF: 2 feet named by side, 3 rows */
    double f[18], pt[18];
    for (int i = 0; i < 18; i++) f[i] = 10 * i, pt[i] = 0.01 * i;
    const char *side[2] = {"r", "l"};
    snprintf(p, sizeof p, "%s/g.mot", dir);
    assert_int_equal(hw_opensim_write_grf(p, "note", 3, t, 2, side, f, pt, NULL, err, sizeof err), 0);
    read_ok(p, &s);
    assert_int_equal(s.nrows, 3);
    assert_int_equal(s.ncols, 19);
    assert_int_equal(s.in_degrees, 0);
    static const char *const want[19] = {
        "time", "ground_force_r_vx", "ground_force_r_vy", "ground_force_r_vz", "ground_force_r_px", "ground_force_r_py",
        "ground_force_r_pz", "ground_torque_r_x", "ground_torque_r_y", "ground_torque_r_z", "ground_force_l_vx",
        "ground_force_l_vy", "ground_force_l_vz", "ground_force_l_px", "ground_force_l_py", "ground_force_l_pz",
        "ground_torque_l_x", "ground_torque_l_y", "ground_torque_l_z"};
    for (int c = 0; c < 19; c++) assert_string_equal(s.label[c], want[c]);
    /* row 1, left foot (k = 1): force f[9..11], point pt[9..11] */
    assert_true(at(&s, 1, col(&s, "ground_force_l_vy")) == 100 && at(&s, 1, col(&s, "ground_force_l_pz")) == 0.11);
    assert_true(at(&s, 1, col(&s, "ground_torque_l_z")) == 0);
    free(s.v);
    const char *dup[2] = {"r", "r"}, *sp[2] = {"r", "l l"};
    assert_int_equal(hw_opensim_write_grf(p, NULL, 3, t, 2, dup, f, pt, NULL, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "both named"));
    assert_int_equal(hw_opensim_write_grf(p, NULL, 3, t, 2, sp, f, pt, NULL, err, sizeof err), HW_ERR_INVALID);
    pt[4] = NAN;
    assert_int_equal(hw_opensim_write_grf(p, NULL, 3, t, 2, side, f, pt, NULL, err, sizeof err), HW_ERR_NONFINITE);
    assert_non_null(strstr(err, "point of foot l"));

    /* the external loads name the same columns */
    const char *body[2] = {"calcn_r", "calcn_l"};
    snprintf(p, sizeof p, "%s/el.xml", dir);
    assert_int_equal(hw_opensim_write_external_loads(p, "g.mot", 2, side, body, err, sizeof err), 0);
    char *x = hwt_read_file(p, NULL);
    assert_non_null(x);
    const char *need[] = {"<OpenSimDocument Version=\"40000\">", "<ExternalForce name=\"r\">",
                          "<applied_to_body>calcn_l</applied_to_body>",
                          "<force_identifier>ground_force_r_v</force_identifier>",
                          "<point_identifier>ground_force_l_p</point_identifier>",
                          "<torque_identifier>ground_torque_l_</torque_identifier>", "<datafile>g.mot</datafile>",
                          "</ExternalLoads>\n</OpenSimDocument>\n"};
    for (size_t i = 0; i < sizeof need / sizeof *need; i++) {
        if (!strstr(x, need[i])) fprintf(stderr, "missing %s\n", need[i]);
        assert_non_null(strstr(x, need[i]));
    }
    free(x);
    const char *badbody[2] = {"calcn_r", "<x>"};
    assert_int_equal(hw_opensim_write_external_loads(p, "g.mot", 2, side, badbody, err, sizeof err), HW_ERR_INVALID);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* ---- a GH2010 walk ------------------------------------------------------------------------------- */

static hw_walker_model M;
static hw_walker W;

/* Rotation of segment a→b from pointing straight down, counter-clockwise (OpenSim's +z) positive. */
static double down_angle(const double a[2], const double b[2]) { return atan2(b[0] - a[0], -(b[1] - a[1])); }

static void point_of(const hw_kin *k, const char *name, double out[2])
{
    int p = hw_skeleton_point_index(&M.skel, name);
    double v[2], zero[2] = {0, 0};
    if (p >= 0) hw_kin_point(&M.skel, k, M.skel.point[p].body, M.skel.point[p].r, out, v);
    else hw_kin_point(&M.skel, k, hw_skeleton_body_index(&M.skel, name), zero, out, v);
}

static void test_walker_files(void **state)
{
    (void)state;
    char err[1024] = "", dir[256], p[300];
    int st = hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);
    M.duration = 1.5; /* one stride and a half: both knees flex in swing */
    assert_int_equal(hw_walker_init(&W, &M, err, sizeof err), 0);
    assert_int_equal(hw_walker_run(&W), 0);
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "osimw"), 0);
    st = hw_walker_opensim_write(dir, &W, err, sizeof err);
    if (st) fprintf(stderr, "%s\n", err);
    assert_int_equal(st, 0);

    sto k, g;
    snprintf(p, sizeof p, "%s/kinematics.sto", dir);
    read_ok(p, &k);
    snprintf(p, sizeof p, "%s/grf.mot", dir);
    read_ok(p, &g);
    assert_int_equal(k.in_degrees, 1);
    assert_true(k.ntext >= 3); /* the mapping is stated in the header */
    assert_int_equal(g.nrows, k.nrows);
    static const char *const coord[HW_OSIM_NCOORD] = {
        "pelvis_tilt", "pelvis_tx", "pelvis_ty", "hip_flexion_r", "hip_flexion_l", "knee_angle_r", "knee_angle_l",
        "ankle_angle_r", "ankle_angle_l", "lumbar_extension"};
    assert_int_equal(k.ncols, 1 + HW_OSIM_NCOORD);
    for (int c = 0; c < HW_OSIM_NCOORD; c++) assert_string_equal(k.label[1 + c], coord[c]);

    /* every row against the geometry of the recorded sample (the .sto keeps 8 digits) */
    const double s = 1.0 / HW_OSIM_LEG; /* GH2010: thigh 0.5 + shank 0.5 */
    double knee_min = 0, knee_max = -1e9;
    int stride = (int)(0.01 / M.output_dt + 0.5);
    for (int r = 0; r < k.nrows; r++) {
        const hw_walker_sample *sm = &W.rec[r * stride];
        assert_true(fabs(at(&k, r, 0) - sm->t) < 1e-7);
        hw_kin kin;
        hw_kin_update(&M.skel, sm->q, sm->qd, &kin);
        double hip[2], knee[2], ankle[2], heel[2], ball[2], top[2];
        const char *sd[2] = {"r", "l"};
        double tilt = at(&k, r, 1) * HW_DEG;
        for (int l = 0; l < 2; l++) {
            char n1[32], n2[32], n3[32], n4[32];
            snprintf(n1, sizeof n1, "shank_%s", sd[l]);
            snprintf(n2, sizeof n2, "foot_%s", sd[l]);
            snprintf(n3, sizeof n3, "heel_%s", sd[l]);
            snprintf(n4, sizeof n4, "ball_%s", sd[l]);
            hip[0] = sm->q[0], hip[1] = sm->q[1]; /* the HAT's origin is the hip */
            point_of(&kin, n1, knee);
            point_of(&kin, n2, ankle);
            point_of(&kin, n3, heel);
            point_of(&kin, n4, ball);
            double th = down_angle(hip, knee), sh = down_angle(knee, ankle);
            double foot = atan2(ball[1] - heel[1], ball[0] - heel[0]);
            int ci = 4 + l; /* hip_flexion_r, _l in columns 4, 5 */
            assert_true(fabs(at(&k, r, ci) * HW_DEG - (th - tilt)) < 1e-6);
            double kn = at(&k, r, ci + 2) * HW_DEG;
            assert_true(fabs(kn - (sh - th)) < 1e-6); /* flexion: the shank turns clockwise: negative */
            assert_true(fabs(at(&k, r, ci + 4) * HW_DEG - (foot - sh)) < 1e-6);
            knee_min = fmin(knee_min, kn / HW_DEG), knee_max = fmax(knee_max, kn / HW_DEG);
        }
        /* pelvis_tilt is the trunk's angle: hip to the HAT's top point, from straight up */
        double up[2] = {0, 0.8}, v[2];
        hw_kin_point(&M.skel, &kin, 0, up, top, v);
        assert_true(fabs(tilt - atan2(-(top[0] - hip[0]), top[1] - hip[1])) < 1e-6);
        /* the scaled model's hip centre (pelvis frame (−0.0707, −0.0661)·s) falls on our hip */
        double ox = -HW_OSIM_HIP_X * s, oy = -HW_OSIM_HIP_Y * s;
        double hx = at(&k, r, 2) + cos(tilt) * ox - sin(tilt) * oy, hy = at(&k, r, 3) + sin(tilt) * ox + cos(tilt) * oy;
        assert_true(fabs(hx - sm->q[0]) < 1e-6 && fabs(hy - sm->q[1]) < 1e-6);
        assert_true(at(&k, r, 10) == 0);

        /* feet: right is leg 1 of GH2010; forces as recorded, points on the ground at the foot */
        for (int f = 0; f < 2; f++) {
            int l = f == 0 ? 1 : 0;
            char pre[24];
            snprintf(pre, sizeof pre, "ground_force_%s_", sd[f]);
            char cvx[40], cvy[40], cvz[40], cpx[40], cpy[40], cpz[40];
            snprintf(cvx, 40, "%svx", pre), snprintf(cvy, 40, "%svy", pre), snprintf(cvz, 40, "%svz", pre);
            snprintf(cpx, 40, "%spx", pre), snprintf(cpy, 40, "%spy", pre), snprintf(cpz, 40, "%spz", pre);
            double fy = at(&g, r, col(&g, cvy)), px = at(&g, r, col(&g, cpx));
            if (isfinite(sm->cop[l])) {
                assert_true(fabs(fy - sm->grf[l][1]) <= 1e-7 * fmax(1, fabs(fy)));
                assert_true(fabs(at(&g, r, col(&g, cvx)) - sm->grf[l][0]) <= 1e-7 * fmax(1, fabs(fy)));
                assert_true(fabs(px - sm->cop[l]) < 1e-7);
            } else
                assert_true(fy == 0);
            char fn[32];
            snprintf(fn, sizeof fn, "foot_%s", sd[f]);
            point_of(&kin, fn, ankle);
            assert_true(fabs(px - ankle[0]) < 0.25); /* never at the world origin */
            assert_true(at(&g, r, col(&g, cvz)) == 0 && at(&g, r, col(&g, cpy)) == 0);
            assert_true(fabs(at(&g, r, col(&g, cpz)) - (f == 0 ? 1 : -1) * HW_OSIM_HIP_Z * s) < 1e-7);
        }
    }
    /* the knee flexes (in swing about 60 deg) and never leaves gait10dof18musc's range (−120..10 deg) */
    assert_true(knee_min < -40 && knee_max < 10);

    /* external_loads.xml names grf.mot's columns and the feet */
    snprintf(p, sizeof p, "%s/external_loads.xml", dir);
    char *x = hwt_read_file(p, NULL);
    assert_non_null(x);
    assert_non_null(strstr(x, "<datafile>grf.mot</datafile>"));
    for (int f = 0; f < 2; f++) {
        const char *sd = f ? "l" : "r";
        char e[80], c[40];
        snprintf(e, sizeof e, "<applied_to_body>calcn_%s</applied_to_body>", sd);
        assert_non_null(strstr(x, e));
        snprintf(e, sizeof e, "<force_identifier>ground_force_%s_v</force_identifier>", sd);
        assert_non_null(strstr(x, e));
        for (int a = 0; a < 3; a++) {
            snprintf(c, sizeof c, "ground_force_%s_v%c", sd, "xyz"[a]);
            assert_true(col(&g, c) > 0);
            snprintf(c, sizeof c, "ground_force_%s_p%c", sd, "xyz"[a]);
            assert_true(col(&g, c) > 0);
            snprintf(c, sizeof c, "ground_torque_%s_%c", sd, "xyz"[a]);
            assert_true(col(&g, c) > 0);
        }
    }
    free(x);
    free(k.v);
    free(g.v);

    /* a one-legged model: its foot keeps its side's names (here the left) */
    static hw_walker_model one;
    one = M;
    one.ctrl.nlegs = 1; /* leg 0 of GH2010 is "l" */
    hw_osim_map mp;
    assert_int_equal(hw_osim_map_init(&mp, &one, err, sizeof err), 0);
    assert_int_equal(mp.nfeet, 1);
    assert_string_equal(mp.side[0], "l");
    assert_int_equal(mp.ncol, 7);
    assert_string_equal(mp.name[3], "hip_flexion_l");
    assert_string_equal(mp.name[4], "knee_angle_l");
    hw_walker_deinit(&W);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_and_grf),
        cmocka_unit_test(test_walker_files),
    };
    return cmocka_run_group_tests_name("opensim", tests, NULL, NULL);
}
