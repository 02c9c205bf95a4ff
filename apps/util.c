/* hillwalk CLI — helpers shared by the subcommands. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "gait/refdata.h"

int hw_cmd_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "hillwalk %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nusage: %s\n", usage);
    return 2;
}

int hw_cmd_parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int hw_cmd_parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0 || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

int hw_mkdirs(const char *path)
{
    char buf[4096];
    size_t len = strlen(path);
    if (len == 0 || len >= sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(buf, path, len + 1);
    for (size_t i = 1; i <= len; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return -1;
            buf[i] = c;
        }
    }
    struct stat sb;
    if (stat(path, &sb) != 0)
        return -1;
    if (!S_ISDIR(sb.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

int hw_cmd_out_dir(const char *cmd, const char *dir)
{
    struct stat sb;
    if (stat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
        fprintf(stderr, "hillwalk %s: --out '%s' names a file, not a folder; expected a folder "
                "(created if missing)\n", cmd, dir);
        return 1;
    }
    if (hw_mkdirs(dir) != 0) {
        fprintf(stderr, "hillwalk %s: --out: cannot create folder '%s': %s\n", cmd, dir,
                strerror(errno));
        return 1;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        fprintf(stderr, "hillwalk %s: --out: folder '%s' is not writable: %s\n", cmd, dir,
                strerror(errno));
        return 1;
    }
    return 0;
}

#ifndef HW_DATADIR
#define HW_DATADIR "/usr/local/share/hillwalk"
#endif

static int holds(const char *dir, const char *rel, char *buf, size_t n)
{
    int w = snprintf(buf, n, "%s%s%s", dir, *rel ? "/" : "", rel);
    if (w < 0 || (size_t)w >= n)
        return 0;
    struct stat sb;
    return stat(buf, &sb) == 0 && (*rel || S_ISDIR(sb.st_mode));
}

const char *hw_data_path(const char *rel, char *buf, size_t n)
{
    const char *env = getenv("HILLWALK_DATA");
    if (env != NULL && *env) {
        snprintf(buf, n, "%s%s%s", env, *rel ? "/" : "", rel);
        return buf;
    }
    char exe[4096];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len > 0) {
        exe[len] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash)
            *slash = '\0';
        static const char *const sub[] = {"/data", "/../data", "/../share/hillwalk"};
        char dir[4200];
        for (size_t i = 0; i < sizeof sub / sizeof sub[0]; i++) {
            snprintf(dir, sizeof dir, "%s%s", exe, sub[i]);
            if (holds(dir, rel, buf, n))
                return buf;
        }
    }
    if (holds(HW_DATADIR, rel, buf, n))
        return buf;
    snprintf(buf, n, "data%s%s", *rel ? "/" : "", rel);
    return buf;
}

int hw_cmd_participants(const char *cmd, const char *usage, const char *arg, const char *file,
                        hw_participant *sel, int max, int *nsel)
{
    hw_participant pp[HW_MAX_PARTICIPANTS];
    int np = 0;
    char err[1024];
    *nsel = 0;
    if (hw_refdata_participants_load(file, pp, HW_MAX_PARTICIPANTS, &np, err, sizeof err) != 0) {
        fprintf(stderr, "hillwalk %s: --participant: %s\n", cmd, err);
        return 1;
    }
    const int all = strcmp(arg, "all") == 0;
    long v = 0;
    if (!all && hw_cmd_parse_long(arg, 1, HW_MAX_PARTICIPANTS, &v) != 0)
        v = -1;
    for (int k = 0; k < np && *nsel < max; k++)
        if (all || pp[k].id == v)
            sel[(*nsel)++] = pp[k];
    if (*nsel == 0) {
        int lo = np ? pp[0].id : 0, hi = np ? pp[np - 1].id : 0;
        return hw_cmd_usage_error(cmd, usage, "--participant '%s': expected a participant number "
                                  "%d..%d of %s, or all", arg, lo, hi, file);
    }
    return 0;
}
