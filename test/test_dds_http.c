/* `monitor --http PORT` on loopback (CYCLONEDDS_URI = test/data/cyclonedds-loopback.xml; domain
 * 97..99 from the pid, apart from the other DDS tests').  A monitor with its page on 127.0.0.1
 * watches an `nsga2 --live` study and a `simulate --live` walk: /state.json holds the study's last
 * generation with its front point for point as front.csv has it (%.17g both), and the walk with
 * its summary and coordinates; headless Chromium, when installed (chromium, chromium-browser or
 * chromium-headless-shell on PATH; else the check is skipped, saying so), renders the page with the
 * study's line, one SVG circle per front point and the walk's stick figure.  Every child process is
 * waited for with a deadline and killed past it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <arpa/inet.h>
#include <limits.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "test/util.h"
#include "test/util_proc.h"

/* GET path from 127.0.0.1:port: the body (malloc'd) or NULL. */
static char *http_get(int port, const char *path)
{
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0)
        return NULL;
    struct timeval tv = {5, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
        close(fd);
        return NULL;
    }
    char req[256];
    int k = snprintf(req, sizeof req, "GET %s HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n", path);
    if (write(fd, req, (size_t)k) != k) {
        close(fd);
        return NULL;
    }
    size_t len = 0, cap = 1 << 16;
    char *buf = malloc(cap);
    ssize_t r;
    while (buf && (r = read(fd, buf + len, cap - len - 1)) > 0) {
        len += (size_t)r;
        if (len + 1 == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
            } else
                buf = nb;
        }
    }
    close(fd);
    if (!buf)
        return NULL;
    buf[len] = '\0';
    char *body = strstr(buf, "\r\n\r\n");
    if (!body || strncmp(buf, "HTTP/1.", 7) != 0 || strncmp(buf + 9, "200", 3) != 0) {
        free(buf);
        return NULL;
    }
    memmove(buf, body + 4, strlen(body + 4) + 1);
    return buf;
}

static int count_str(const char *hay, const char *needle)
{
    int c = 0;
    for (const char *p = hay; (p = strstr(p, needle)) != NULL; p += strlen(needle))
        c++;
    return c;
}

/* A headless Chromium on PATH, or NULL. */
static const char *find_chromium(char *buf, size_t n)
{
    static const char *const names[] = {"chromium", "chromium-browser", "chromium-headless-shell"};
    const char *path = getenv("PATH");
    for (size_t i = 0; path && i < sizeof names / sizeof names[0]; i++)
        for (const char *p = path; *p;) {
            const char *e = strchr(p, ':');
            size_t l = e ? (size_t)(e - p) : strlen(p);
            snprintf(buf, n, "%.*s/%s", (int)l, p, names[i]);
            if (access(buf, X_OK) == 0)
                return buf;
            p += l + (e ? 1 : 0);
        }
    return NULL;
}

/* The text of the rendered block that holds `label`: from label to the next block of the same
 * class (marker) or the end; malloc'd, NULL if label is absent. */
static char *own_block(const char *dom, const char *label, const char *marker)
{
    const char *a = strstr(dom, label);
    if (!a)
        return NULL;
    const char *b = strstr(a, marker);
    size_t len = b ? (size_t)(b - a) : strlen(a);
    char *out = malloc(len + 1);
    if (out) {
        memcpy(out, a, len);
        out[len] = '\0';
    }
    return out;
}

static void test_page_and_json_show_what_was_published(void **state)
{
    (void)state;
    char dir[256];
    assert_int_equal(hwt_set_loopback_uri(), 0); /* run from the repository root */
    assert_int_equal(hwt_mkdtemp(dir, sizeof dir, "ddshttp"), 0);
    const int domain = 97 + (int)(getpid() % 3), port = 20000 + (int)(getpid() % 20000);
    char dom[16], ports[16], mlog[300], out[300], id[64], run[64], args[1024], o[8192];
    snprintf(dom, sizeof dom, "%d", domain);
    snprintf(ports, sizeof ports, "%d", port);
    snprintf(mlog, sizeof mlog, "%s/monitor.log", dir);
    snprintf(id, sizeof id, "web-%ld", (long)getpid());
    snprintf(run, sizeof run, "walk-%ld", (long)getpid());
    const char *ma[] = {"monitor", "--domain", dom, "--http", ports, "--lines", "--duration", "90", NULL};
    pid_t mon = (pid_t)hwt_spawn_logged(mlog, ma);
    assert_true(mon > 0);
    int up = 0;
    for (double end = hwt_now() + 10.0; !up && hwt_now() < end; hwt_sleep(0.05))
        up = hwt_count_in_file(mlog, "page on http://127.0.0.1:", NULL) > 0;
    snprintf(out, sizeof out, "%s/zdt1", dir);
    /* the study takes milliseconds, less than discovery under load: it lingers 3 s so that the
     * monitor, once matched, receives the last generation (transient-local lives with its writer) */
    snprintf(args, sizeof args, "nsga2 --problem ZDT1 --pop 8 --generations 3 --workers 0 --quiet "
             "--out %s --live --live-linger 3 --domain %s --study-id %s", out, dom, id);
    int rn = up ? hwt_run(args, o, sizeof o) : -1;
    /* the walk too takes less than discovery under load: it waits (at most 10 s) for the monitor's
     * reader before it starts, else its samples (best-effort, volatile) may all precede the match
     * and only its summary (which lingers) reach the monitor, without coordinates */
    snprintf(args, sizeof args, "simulate --duration 1 --quiet --live --live-rate 20 --live-wait 10 "
             "--domain %s --run-id %s", dom, run);
    int rs = up ? hwt_run(args, o, sizeof o) : -1;
    char want[200], *json = NULL;
    snprintf(want, sizeof want, "\"id\":\"%s\",\"generation\":3,\"evaluations\":32", id);
    for (double end = hwt_now() + 10.0; hwt_now() < end; hwt_sleep(0.1)) {
        free(json);
        json = http_get(port, "/state.json");
        if (json && strstr(json, want) && strstr(json, "\"outcome\":\"completed\""))
            break;
    }
    if (!json || !strstr(json, want) || !strstr(json, "\"outcome\":\"completed\""))
        fprintf(stderr, "monitor up %d, nsga2 %d, simulate %d; /state.json:\n%s\n", up, rn, rs,
                json ? json : "(none)");
    assert_non_null(json);
    assert_non_null(strstr(json, want));
    /* every point of front.csv as published: (R, COT) = (f1, f2) */
    char fp[340];
    snprintf(fp, sizeof fp, "%s/front.csv", out);
    FILE *ff = fopen(fp, "r");
    assert_non_null(ff);
    char line[4096];
    int rows = 0;
    while (fgets(line, sizeof line, ff))
        if (line[0] != 'f' && line[0] != '#') {
            char *c1 = strchr(line, ','), *c2 = c1 ? strchr(c1 + 1, ',') : NULL;
            assert_non_null(c2);
            char pt[128];
            snprintf(pt, sizeof pt, "[%.*s,%.*s]", (int)(c1 - line), line, (int)(c2 - c1 - 1), c1 + 1);
            if (!strstr(json, pt))
                fprintf(stderr, "front point %s not in /state.json\n", pt);
            assert_non_null(strstr(json, pt));
            rows++;
        }
    fclose(ff);
    assert_true(rows > 0);
    snprintf(want, sizeof want, "{\"id\":\"%s\",", run);
    assert_non_null(strstr(json, want));
    assert_non_null(strstr(json, "\"outcome\":\"completed\""));
    char *q = strstr(strstr(json, want), "\"q\":[");
    assert_non_null(q);
    /* the coordinates of the walk's last sample: 9 numbers in its own q array */
    char *qend = strchr(q, ']');
    assert_non_null(qend);
    int commas = 0;
    for (const char *c = q; c < qend; c++)
        commas += *c == ',';
    if (commas < 8)
        fprintf(stderr, "walk %s's q in /state.json: %.*s]\n", run, (int)(qend - q), q);
    assert_true(commas >= 8);
    char *page = http_get(port, "/");
    assert_non_null(page);
    assert_non_null(strstr(page, "fetch('/state.json'"));
    free(page);

    char chrome[PATH_MAX];
    if (!find_chromium(chrome, sizeof chrome)) {
        fprintf(stderr, "test_dds_http: no chromium, chromium-browser or chromium-headless-shell on "
                        "PATH: the page's rendering is not checked (the JSON and the page are)\n");
    } else {
        char url[64], dom_out[300], profile[300];
        snprintf(url, sizeof url, "http://127.0.0.1:%d/", port);
        snprintf(dom_out, sizeof dom_out, "%s/dom.html", dir);
        snprintf(profile, sizeof profile, "--user-data-dir=%s/chrome", dir);
        fflush(NULL);
        pid_t c = fork();
        if (c == 0) {
            FILE *fo = freopen(dom_out, "w", stdout);
            FILE *fe = freopen("/dev/null", "w", stderr);
            (void)fo;
            (void)fe;
            execl(chrome, chrome, "--headless", "--no-sandbox", "--disable-gpu", profile,
                  "--virtual-time-budget=3000", "--dump-dom", url, (char *)NULL);
            _exit(127);
        }
        assert_true(c > 0);
        assert_int_equal(hwt_wait_exit(c, 90.0), 0);
        char *d = hwt_read_file(dom_out, NULL);
        assert_non_null(d);
        snprintf(want, sizeof want, "study %s: generation 3, 32 evaluations", id);
        if (!strstr(d, want))
            fprintf(stderr, "rendered page:\n%s\n", d);
        assert_non_null(strstr(d, want));
        /* count inside this study's and this walk's own blocks: another run on the same domain
         * (a concurrent test run) shows up on the page too, as it should */
        char *blk = own_block(d, want, "class=\"study\"");
        assert_non_null(blk);
        assert_int_equal(count_str(blk, "class=\"front-point\""), rows);
        free(blk);
        snprintf(want, sizeof want, "walk %s: t = 1.000 s", run);
        blk = own_block(d, want, "class=\"walk\"");
        assert_non_null(blk);
        assert_int_equal(count_str(blk, "class=\"segment\""), 3); /* trunk and two legs */
        free(blk);
        free(d);
    }
    free(json);
    kill(mon, SIGTERM);
    assert_int_equal(hwt_wait_exit(mon, 10.0), 0);
    assert_int_equal(rn, 0);
    assert_int_equal(rs, 0);
    hwt_rmtree(dir);
}

static void test_http_usage_errors(void **state)
{
    (void)state;
    char out[4096];
    assert_int_equal(hwt_run("monitor --http 0", out, sizeof out), 2);
    assert_non_null(strstr(out, "--http: expected a port 1..65535, got '0'"));
    assert_int_equal(hwt_run("monitor --http 70000", out, sizeof out), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_page_and_json_show_what_was_published),
        cmocka_unit_test(test_http_usage_errors),
    };
    return cmocka_run_group_tests_name("dds_http", tests, NULL, NULL);
}
