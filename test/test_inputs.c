/* Inputs that cannot mislead (loader side):
 *  - bounded reads: a device (/dev/zero), a directory, a FIFO and a file over HW_INPUT_MAX are
 *    refused at once, naming the file, for model, reference and participants files;
 *  - a UTF-8 byte order mark and CRLF line ends give the same model and reference data as the plain
 *    files; binary content in a refused file never reaches a message (no control bytes);
 *  - includes: nested includes are followed, a cycle is refused naming the file, the same section
 *    in two included files is refused naming both, a section an include cannot hold is refused
 *    (it used to be ignored), and passive reads its skeleton through includes;
 *  - values outside physics: a body mass below the floor, a zero-length segment, a negative
 *    fall_height (model file and parameter file) are refused with file:line.
 *  - a resumed run's log (hw_log_truncate): cut back to its generation, a partial last line
 *    dropped, fields of the last kept row emptied on request.
 * Temporary files live in hwt_mkdtemp folders. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/hw.h"
#include "gait/refdata.h"
#include "model/passive.h"
#include "model/walker.h"
#include "test/util.h"

static hw_walker_model M, M2; /* large: static storage */
static hw_refdata R, R2;

static int has_control_bytes(const char *s)
{
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if ((*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f)
            return 1;
    return 0;
}

static void test_devices_dirs_fifos_and_size(void **state)
{
    (void)state;
    char err[1024], dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "inputs"), 0);
    /* /dev/zero would grow memory without bound if it were read: refused before reading */
    assert_int_not_equal(hw_walker_model_load(&M, "/dev/zero", NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "/dev/zero"));
    assert_non_null(strstr(err, "is a device"));
    assert_int_not_equal(hw_refdata_load(&R, "/dev/zero", err, sizeof err), 0);
    assert_non_null(strstr(err, "/dev/zero: reference data file is a device"));
    assert_int_not_equal(hw_walker_model_load(&M, dir, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "is a directory"));
    assert_non_null(strstr(err, dir));
    hw_participant pp[4];
    int np = 0;
    assert_int_not_equal(hw_refdata_participants_load(dir, pp, 4, &np, err, sizeof err), 0);
    assert_non_null(strstr(err, "participants file is a directory"));
    /* a FIFO without a writer: refused at once (opening it must not wait for a writer) */
    snprintf(path, sizeof path, "%s/fifo.yaml", dir);
    assert_int_equal(mkfifo(path, 0600), 0);
    alarm(10); /* a hang fails the test instead of stalling make test */
    assert_int_not_equal(hw_walker_model_load(&M, path, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "fifo.yaml: YAML file is a FIFO"));
    alarm(0);
    /* over the limit (a sparse file: no disk used) */
    snprintf(path, sizeof path, "%s/big.yaml", dir);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    assert_true(fd >= 0);
    assert_int_equal(ftruncate(fd, (off_t)HW_INPUT_MAX + 1), 0);
    close(fd);
    assert_int_not_equal(hw_walker_model_load(&M, path, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "big.yaml"));
    assert_non_null(strstr(err, "more than the limit of 16777216 bytes"));
    /* exactly at the limit is not refused for its size (it then fails as YAML: NUL bytes) */
    fd = open(path, O_WRONLY | O_TRUNC);
    assert_int_equal(ftruncate(fd, (off_t)HW_INPUT_MAX), 0);
    close(fd);
    assert_int_not_equal(hw_walker_model_load(&M, path, NULL, err, sizeof err), 0);
    assert_null(strstr(err, "limit"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* text with every "\n" as "\r\n" and a UTF-8 BOM in front */
static char *bom_crlf(const char *text)
{
    size_t n = strlen(text), lines = 0;
    for (size_t i = 0; i < n; i++)
        lines += text[i] == '\n';
    char *o = malloc(n + lines + 4), *p = o;
    memcpy(p, "\xEF\xBB\xBF", 3);
    p += 3;
    for (size_t i = 0; i < n; i++) {
        if (text[i] == '\n')
            *p++ = '\r';
        *p++ = text[i];
    }
    *p = '\0';
    return o;
}

static void test_bom_and_crlf(void **state)
{
    (void)state;
    char err[1024], dir[256], path[512], inc[600];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "inputs"), 0);
    /* the skeleton and the muscles as BOM + CRLF files, included by a BOM + CRLF gh2010.yaml */
    static const char *const parts[] = {"skeleton7.yaml", "gh2010_muscles.yaml", "gh2010.yaml"};
    for (int i = 0; i < 3; i++) {
        snprintf(inc, sizeof inc, "data/models/%s", parts[i]);
        char *t = hwt_read_file(inc, NULL);
        assert_non_null(t);
        char *c = bom_crlf(t);
        snprintf(path, sizeof path, "%s/%s", dir, parts[i]);
        assert_int_equal(hwt_write_file(path, c), 0);
        free(t);
        free(c);
    }
    assert_int_equal(hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    int st = hw_walker_model_load(&M2, path, NULL, err, sizeof err);
    if (st)
        print_error("%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(M2.skel.nb, M.skel.nb);
    assert_int_equal(M2.mus.n, M.mus.n);
    for (int b = 0; b < M.skel.nb; b++)
        assert_memory_equal(&M2.skel.body[b].mass, &M.skel.body[b].mass, sizeof(double));
    assert_memory_equal(&M2.duration, &M.duration, sizeof(double));
    /* reference data */
    char *t = hwt_read_file("data/reference/winter1991_normal.csv", NULL);
    char *c = bom_crlf(t);
    snprintf(path, sizeof path, "%s/ref.csv", dir);
    assert_int_equal(hwt_write_file(path, c), 0);
    assert_int_equal(hw_refdata_load(&R, "data/reference/winter1991_normal.csv", err, sizeof err), 0);
    st = hw_refdata_load(&R2, path, err, sizeof err);
    if (st)
        print_error("%s\n", err);
    assert_int_equal(st, 0);
    assert_memory_equal(R2.v, R.v, sizeof R.v);
    assert_memory_equal(R2.sd, R.sd, sizeof R.sd);
    free(t);
    free(c);
    /* participants */
    t = hwt_read_file("data/participants.csv", NULL);
    c = bom_crlf(t);
    snprintf(path, sizeof path, "%s/participants.csv", dir);
    assert_int_equal(hwt_write_file(path, c), 0);
    hw_participant p1[16], p2[16];
    int n1 = 0, n2 = 0;
    assert_int_equal(hw_refdata_participants_load("data/participants.csv", p1, 16, &n1, err, sizeof err), 0);
    st = hw_refdata_participants_load(path, p2, 16, &n2, err, sizeof err);
    if (st)
        print_error("%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(n1, n2);
    assert_memory_equal(p1, p2, (size_t)n1 * sizeof p1[0]);
    free(t);
    free(c);
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void test_binary_never_echoed(void **state)
{
    (void)state;
    char err[1024], dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "inputs"), 0);
    snprintf(path, sizeof path, "%s/bin.csv", dir);
    /* an escape sequence and invalid UTF-8 inside a token the parser quotes back */
    assert_int_equal(hwt_write_file(path, "#! hillwalk-refdata 1\n#! units \x1b[2Jangle=\xff\xfe\n"), 0);
    assert_int_not_equal(hw_refdata_load(&R, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "bin.csv:2"));
    assert_false(has_control_bytes(err));
    assert_null(strstr(err, "\xff"));
    snprintf(path, sizeof path, "%s/bin.yaml", dir);
    assert_int_equal(hwt_write_file(path, "\x1b]0;title\x07: 1\n"), 0);
    assert_int_not_equal(hw_walker_model_load(&M, path, NULL, err, sizeof err), 0);
    assert_false(has_control_bytes(err));
    /* a column name longer than any known one, ending in _sd (found by fuzz_refdata: it was cut
     * to its known prefix past the end of a 64-byte buffer) */
    char csv[512];
    snprintf(csv, sizeof csv, "#! hillwalk-refdata 1\n#! units angle=deg moment=Nm/kg\npercent,%0100d_sd\n0,1\n", 0);
    snprintf(path, sizeof path, "%s/long.csv", dir);
    assert_int_equal(hwt_write_file(path, csv), 0);
    assert_int_not_equal(hw_refdata_load(&R, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "long.csv:3: column 2: unknown column"));
    /* the sanitiser keeps valid UTF-8 and replaces the rest */
    char s[] = "ok \xc2\xb5m \x1b[31m \xc3 end\tx";
    hw_text_sanitize(s);
    assert_string_equal(s, "ok \xc2\xb5m ?[31m ? end\tx");
    assert_int_equal(hwt_rmtree(dir), 0);
}

static void write_in(const char *dir, const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    assert_int_equal(hwt_write_file(path, text), 0);
}

static int load_in(const char *dir, const char *name, char *err, size_t n)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return hw_walker_model_load(&M2, path, NULL, err, n);
}

static void test_includes(void **state)
{
    (void)state;
    char err[2048], dir[256], abs[PATH_MAX], text[16384];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "inputs"), 0);
    assert_non_null(realpath("data/models", abs));
    /* gh2010.yaml with its two includes behind one more level: same model, bit for bit */
    char *g = hwt_read_file("data/models/gh2010.yaml", NULL);
    assert_non_null(g);
    char *incl = strstr(g, "include: [skeleton7.yaml, gh2010_muscles.yaml]");
    assert_non_null(incl);
    snprintf(text, sizeof text, "include: [%s/skeleton7.yaml, %s/gh2010_muscles.yaml]\n", abs, abs);
    write_in(dir, "body.yaml", text);
    size_t pre = (size_t)(incl - g);
    snprintf(text, sizeof text, "%.*sinclude: [body.yaml]%s", (int)pre, g,
             incl + strlen("include: [skeleton7.yaml, gh2010_muscles.yaml]"));
    write_in(dir, "nested.yaml", text);
    assert_int_equal(hw_walker_model_load(&M, "data/models/gh2010.yaml", NULL, err, sizeof err), 0);
    int st = load_in(dir, "nested.yaml", err, sizeof err);
    if (st)
        print_error("%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(M2.mus.n, M.mus.n);
    assert_memory_equal(&M2.skel.body[1].mass, &M.skel.body[1].mass, sizeof(double));
    assert_memory_equal(&M2.skel.q0, &M.skel.q0, sizeof M.skel.q0);

    /* a cycle: a -> b -> a */
    write_in(dir, "a.yaml", "include: [b.yaml]\n");
    write_in(dir, "b.yaml", "include: [a.yaml]\n");
    assert_int_not_equal(load_in(dir, "a.yaml", err, sizeof err), 0);
    assert_non_null(strstr(err, "b.yaml:1: include "));
    assert_non_null(strstr(err, "a.yaml: an include cycle"));
    /* a file including itself */
    write_in(dir, "self.yaml", "include: [self.yaml]\n");
    assert_int_not_equal(load_in(dir, "self.yaml", err, sizeof err), 0);
    assert_non_null(strstr(err, "include cycle"));

    /* the same section in two included files: both named */
    snprintf(text, sizeof text, "include: [%s/skeleton7.yaml, m1.yaml, m2.yaml]\n", abs);
    write_in(dir, "dup.yaml", text);
    snprintf(text, sizeof text, "include: [%s/gh2010_muscles.yaml]\n", abs);
    write_in(dir, "m1.yaml", text);
    write_in(dir, "m2.yaml", "muscles: {}\n");
    assert_int_not_equal(load_in(dir, "dup.yaml", err, sizeof err), 0);
    assert_non_null(strstr(err, "m2.yaml:1: section 'muscles' is also defined in"));
    assert_non_null(strstr(err, "gh2010_muscles.yaml:"));

    /* a section only the model file itself is read for, in an include: refused, not ignored */
    snprintf(text, sizeof text, "include: [%s/skeleton7.yaml, ctl.yaml]\n", abs);
    write_in(dir, "ctl_main.yaml", text);
    write_in(dir, "ctl.yaml", "# comment\ncontrollers: {}\n");
    assert_int_not_equal(load_in(dir, "ctl_main.yaml", err, sizeof err), 0);
    assert_non_null(strstr(err, "ctl.yaml:2: section 'controllers' is read from the model file itself"));

    /* passive honours includes: gh2010.yaml has no bodies of its own */
    hw_skeleton s;
    st = hw_passive_load_skeleton(&s, "data/models/gh2010.yaml", err, sizeof err);
    if (st)
        print_error("%s\n", err);
    assert_int_equal(st, 0);
    assert_int_equal(s.nb, M.skel.nb);
    char path[512];
    snprintf(path, sizeof path, "%s/a.yaml", dir);
    assert_int_not_equal(hw_passive_load_skeleton(&s, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "include cycle"));
    free(g);
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* skeleton7.yaml copied into dir/name with `from` replaced by `to` (first occurrence) */
static void skeleton_variant(const char *dir, const char *name, const char *from, const char *to)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    assert_int_equal(hwt_write_model_variant("data/models/skeleton7.yaml", path, from, to), 0);
}

static void test_values_outside_physics(void **state)
{
    (void)state;
    char err[1024], dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "inputs"), 0);
    hw_skeleton s;
    /* the foot (mass: 1.25) at 0.1 g */
    skeleton_variant(dir, "light.yaml", "mass: 1.25", "mass: 0.0001");
    snprintf(path, sizeof path, "%s/light.yaml", dir);
    assert_int_not_equal(hw_passive_load_skeleton(&s, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "light.yaml:58: mass 0.0001 kg; expected 0.001..10000 kg"));
    skeleton_variant(dir, "neg.yaml", "mass: 1.25", "mass: -1");
    snprintf(path, sizeof path, "%s/neg.yaml", dir);
    assert_int_not_equal(hw_passive_load_skeleton(&s, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "neg.yaml:58: mass -1"));
    /* the knee at the hip: a thigh of zero length */
    skeleton_variant(dir, "zero.yaml", "joint: [0.0, -0.50]", "joint: [0.0, 0.0]");
    snprintf(path, sizeof path, "%s/zero.yaml", dir);
    assert_int_not_equal(hw_passive_load_skeleton(&s, path, err, sizeof err), 0);
    assert_non_null(strstr(err, "zero.yaml:45: joint [0, 0]: at the joint of"));
    assert_non_null(strstr(err, "zero length"));
    /* a negative fall height: in the model file and in a parameter file */
    snprintf(path, sizeof path, "%s/fall.yaml", dir);
    assert_int_equal(hwt_write_model_variant("data/models/gh2010.yaml", path, "fall_height: 0.7",
                                             "fall_height: -0.1"), 0);
    assert_int_not_equal(hw_walker_model_load(&M, path, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "fall.yaml:"));
    assert_non_null(strstr(err, "0 <= fall_height <= 10 m"));
    snprintf(path, sizeof path, "%s/p.yaml", dir);
    assert_int_equal(hwt_write_file(path, "set:\n  run.fall_height: -1\n"), 0);
    assert_int_not_equal(hw_walker_model_load(&M, "data/models/gh2010.yaml", path, err, sizeof err), 0);
    assert_non_null(strstr(err, "p.yaml:2:"));
    assert_non_null(strstr(err, "fall_height"));
    assert_int_equal(hwt_rmtree(dir), 0);
}

/* hw_log_truncate: the header and the complete rows up to a generation are kept (a partial last
 * line dropped), and in the row of that generation the fields named by the mask are emptied, from
 * the end, the first never; a missing file is -1 with ENOENT. */
static void test_log_truncate(void **state)
{
    (void)state;
    char dir[256], path[512];
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "log_truncate"), 0);
    snprintf(path, sizeof path, "%s/log.csv", dir);
    static const struct {
        const char *in;
        long gen;
        unsigned blank;
        const char *out;
    } cases[] = {
        {"g,a,b\n0,1,2\n1,3,4\n2,5,6\n3,7", 1, 0, "g,a,b\n0,1,2\n1,3,4\n"},
        {"g,a,b\n0,1,2\n1,3,4\n2,5,6\n3,7", 9, 0, "g,a,b\n0,1,2\n1,3,4\n2,5,6\n"},
        {"g,a,b\n0,1,2\n1,3,4\n2,5,6\n", 1, 1, "g,a,b\n0,1,2\n1,3,\n"},
        {"g,a,b\n0,1,2\n1,3,4\n2,5,6\n", 1, 2, "g,a,b\n0,1,2\n1,,4\n"},
        {"g,a,b\n0,1,2\n1,3,4\n2,5,6\n", 1, 3, "g,a,b\n0,1,2\n1,,\n"},
        {"g,a,b\n0,1,2\n1,3,4\n", 1, 4 | 1, "g,a,b\n0,1,2\n1,3,\n"}, /* the generation stays */
        {"g,a,b\n0,1,2\n1,,\n", 1, 1, "g,a,b\n0,1,2\n1,,\n"},
        {"g,a,b,c\n0,1.5,x,\n", 0, 2, "g,a,b,c\n0,1.5,,\n"},
        {"g,a\n", 0, 1, "g,a\n"},
        {"g,a", 0, 0, ""},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        assert_int_equal(hwt_write_file(path, cases[k].in), 0);
        assert_int_equal(hw_log_truncate(path, cases[k].gen, cases[k].blank), 0);
        char *got = hwt_read_file(path, NULL);
        assert_non_null(got);
        if (strcmp(got, cases[k].out) != 0)
            fail_msg("case %zu: '%s', expected '%s'", k, got, cases[k].out);
        free(got);
    }
    snprintf(path, sizeof path, "%s/none.csv", dir);
    errno = 0;
    assert_int_equal(hw_log_truncate(path, 3, 0), -1);
    assert_int_equal(errno, ENOENT);
    assert_int_equal(hwt_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_devices_dirs_fifos_and_size),
        cmocka_unit_test(test_bom_and_crlf),
        cmocka_unit_test(test_binary_never_echoed),
        cmocka_unit_test(test_includes),
        cmocka_unit_test(test_values_outside_physics),
        cmocka_unit_test(test_log_truncate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
