/* hillwalk — reference gait data loader and resampling; the participants file.
 * Format: see gait/refdata.h and data/reference/README.md. */
#include "gait/refdata.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REF_MAX_ROWS 1024
#define REF_MAX_FIELDS 32
#define REF_G 9.81 /* m/s², for grf=BW */

static const char *const col_names[HW_REF_NCOL] = {
    "hip_angle",  "knee_angle",  "ankle_angle", "hip_moment", "knee_moment", "ankle_moment",
    "hip_power",  "knee_power",  "ankle_power", "grf_x",      "grf_y",
};

const char *hw_refdata_col_name(int col)
{
    return (col >= 0 && col < HW_REF_NCOL) ? col_names[col] : NULL;
}

static int col_kind(int c) /* 0 angle, 1 moment, 2 power, 3 grf */
{
    if (c <= HW_REF_ANKLE_ANGLE)
        return 0;
    if (c <= HW_REF_ANKLE_MOMENT)
        return 1;
    if (c <= HW_REF_ANKLE_POWER)
        return 2;
    return 3;
}

int hw_refdata_load(hw_refdata *r, const char *path, char *err, size_t n)
{
    size_t len = 0;
    char *text = NULL;
    int st = hw_input_read(path, 0, "reference data file", &text, &len, err, n);
    if (st != 0)
        return st;
    st = hw_refdata_parse(r, text, path, err, n);
    free(text);
    return st;
}

/* Trim leading/trailing blanks in place; returns the start. */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t l = strlen(s);
    while (l > 0 && (s[l - 1] == ' ' || s[l - 1] == '\t' || s[l - 1] == '\r'))
        s[--l] = '\0';
    return s;
}

/* Units directive: "#! units angle=deg moment=Nm/kg ...".  line is the text after "#!". */
static int parse_units(char *line, const char *line0, const char *name, int lineno, double scale[4],
                       int *seen, char *err, size_t n)
{
    static const char *const keys[4] = {"angle", "moment", "power", "grf"};
    char *save = NULL;
    char *tok = strtok_r(line, " \t\r", &save); /* "units" */
    for (tok = strtok_r(NULL, " \t\r", &save); tok; tok = strtok_r(NULL, " \t\r", &save)) {
        int col = (int)(tok - line0) + 1;
        char *eq = strchr(tok, '=');
        if (!eq)
            return hw_errorf(err, n, HW_ERR_PARSE,
                             "%s:%d: column %d: units entry '%s' is not key=value, expected e.g. "
                             "angle=deg",
                             name, lineno, col, tok);
        *eq = '\0';
        const char *val = eq + 1;
        int k = -1;
        for (int i = 0; i < 4; i++)
            if (strcmp(tok, keys[i]) == 0)
                k = i;
        if (k < 0)
            return hw_errorf(err, n, HW_ERR_PARSE,
                             "%s:%d: column %d: unknown units key '%s', expected one of angle, "
                             "moment, power, grf",
                             name, lineno, col, tok);
        double s = NAN;
        if (k == 0 && strcmp(val, "deg") == 0)
            s = HW_DEG;
        else if (k == 0 && strcmp(val, "rad") == 0)
            s = 1.0;
        else if (k == 1 && strcmp(val, "Nm/kg") == 0)
            s = 1.0;
        else if (k == 2 && strcmp(val, "W/kg") == 0)
            s = 1.0;
        else if (k == 3 && strcmp(val, "N/kg") == 0)
            s = 1.0;
        else if (k == 3 && strcmp(val, "BW") == 0)
            s = REF_G;
        if (isnan(s)) {
            static const char *const expect[4] = {"deg or rad", "Nm/kg", "W/kg", "N/kg or BW"};
            return hw_errorf(err, n, HW_ERR_PARSE,
                             "%s:%d: column %d: wrong units marker %s=%s, expected %s", name, lineno,
                             col + (int)strlen(tok) + 1, tok, val, expect[k]);
        }
        scale[k] = s;
        seen[k] = 1;
    }
    return 0;
}

static int parse_meta(char *line, hw_refdata *r, const char *name, int lineno, char *err, size_t n)
{
    char *p = line + 4; /* after "meta" */
    while (*p) {
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p || *p == '\r')
            break;
        char *eq = strchr(p, '=');
        if (!eq)
            return hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: meta entry '%s' is not key=value", name,
                             lineno, p);
        *eq = '\0';
        char *val = eq + 1;
        if (strcmp(p, "source") == 0) { /* the rest of the line */
            snprintf(r->source, sizeof r->source, "%s", trim(val));
            return 0;
        }
        char *end = val;
        while (*end && *end != ' ' && *end != '\t' && *end != '\r')
            end++;
        char c = *end;
        *end = '\0';
        char *q = NULL;
        double x = strtod(val, &q);
        if (q == val || *q || !isfinite(x) || x <= 0)
            return hw_errorf(err, n, HW_ERR_PARSE,
                             "%s:%d: meta %s=%s: expected a finite number > 0", name, lineno, p,
                             val);
        if (strcmp(p, "stride_time_s") == 0)
            r->stride_time = x;
        else if (strcmp(p, "speed_m_per_s") == 0)
            r->speed = x;
        else
            return hw_errorf(err, n, HW_ERR_PARSE,
                             "%s:%d: unknown meta key '%s', expected stride_time_s, speed_m_per_s "
                             "or source",
                             name, lineno, p);
        *end = c;
        p = end;
    }
    return 0;
}

/* Periodic cubic Hermite (Catmull–Rom slopes on non-uniform knots) of m knots x[0..m) in [0, 100)
 * with period 100, evaluated at t in [0, 100]. */
static double periodic_hermite(const double *x, const double *y, int m, double t)
{
    int k = 0;
    while (k + 1 < m && x[k + 1] <= t)
        k++;
    /* interval [x_k, x_{k+1}] with x_m = 100 (wraps to knot 0) */
    double x0 = x[k], x1 = (k + 1 < m) ? x[k + 1] : 100.0 + x[0];
    double y0 = y[k], y1 = y[(k + 1) % m];
    double xm = (k > 0) ? x[k - 1] : x[m - 1] - 100.0, ym = y[(k - 1 + m) % m];
    double x2 = (k + 2 < m) ? x[k + 2] : x[(k + 2) % m] + 100.0, y2 = y[(k + 2) % m];
    double m0 = (y1 - ym) / (x1 - xm), m1 = (y2 - y0) / (x2 - x0);
    double h = x1 - x0, u = (t - x0) / h;
    double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * h * m0 + (-2 * u3 + 3 * u2) * y1 +
           (u3 - u2) * h * m1;
}

int hw_refdata_parse(hw_refdata *r, const char *text, const char *name, char *err, size_t n)
{
    HW_ASSERT(r != NULL && text != NULL);
    memset(r, 0, sizeof *r);
    if (!name)
        name = "<reference>";
    snprintf(r->source, sizeof r->source, "%s", name);

    size_t len = strlen(text);
    char *buf = malloc(len + 1);
    double *rows = malloc(sizeof(double) * REF_MAX_ROWS * REF_MAX_FIELDS);
    if (!buf || !rows) {
        free(buf);
        free(rows);
        return hw_errorf(err, n, HW_ERR_NOMEM, "%s: out of memory", name);
    }
    memcpy(buf, text, len + 1);
    if (strncmp(buf, "\xEF\xBB\xBF", 3) == 0) /* a UTF-8 byte order mark: text as without it */
        memmove(buf, buf + 3, len - 2);

    int st = 0, lineno = 0, have_magic = 0, have_header = 0, nfield = 0, nrow = 0;
    int units_seen[4] = {0, 0, 0, 0};
    double scale[4] = {1, 1, 1, 1};
    int field_col[REF_MAX_FIELDS]; /* -1 percent, c data, 100 + c sd */
    int header_line = 0;
    char *next = buf;
    while (next && st == 0) {
        char *line = next;
        char *nl = strchr(line, '\n');
        if (nl) {
            *nl = '\0';
            next = nl + 1;
        } else {
            next = NULL;
        }
        lineno++;
        char *l = trim(line);
        if (!*l)
            continue;
        if (l[0] == '#') {
            if (l[1] != '!')
                continue;
            char *d = l + 2;
            while (*d == ' ')
                d++;
            if (strncmp(d, "hillwalk-refdata", 16) == 0) {
                if (strcmp(trim(d + 16), "1") != 0)
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: unsupported format version '%s', expected "
                                   "'hillwalk-refdata 1'",
                                   name, lineno, trim(d + 16));
                have_magic = 1;
            } else if (strncmp(d, "units", 5) == 0) {
                st = parse_units(d, line, name, lineno, scale, units_seen, err, n);
            } else if (strncmp(d, "meta", 4) == 0) {
                st = parse_meta(d, r, name, lineno, err, n);
            } else {
                st = hw_errorf(err, n, HW_ERR_PARSE,
                               "%s:%d: unknown directive '#! %s', expected hillwalk-refdata, units "
                               "or meta",
                               name, lineno, d);
            }
            continue;
        }
        /* split fields */
        char *fields[REF_MAX_FIELDS + 1];
        int nf = 0;
        for (char *p = l;;) {
            if (nf > REF_MAX_FIELDS) {
                st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: more than %d columns", name, lineno,
                               REF_MAX_FIELDS);
                break;
            }
            fields[nf++] = p;
            char *c = strchr(p, ',');
            if (!c)
                break;
            *c = '\0';
            p = c + 1;
        }
        if (st)
            break;
        if (!have_header) {
            if (!have_magic) {
                st = hw_errorf(err, n, HW_ERR_PARSE,
                               "%s:%d: missing '#! hillwalk-refdata 1' line before the header",
                               name, lineno);
                break;
            }
            if (!units_seen[0] || !units_seen[1]) /* power and grf units only if used */
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: missing '#! units' line (with angle= and moment=) before "
                                   "the header",
                                   name, lineno);
            if (st)
                break;
            unsigned seen = 0, seen_sd = 0;
            int have_pct = 0;
            for (int f = 0; f < nf && !st; f++) {
                char *h = trim(fields[f]);
                int c = -1, sd = 0;
                if (strcmp(h, "percent") == 0) {
                    if (have_pct)
                        st = hw_errorf(err, n, HW_ERR_PARSE,
                                       "%s:%d: column %d: duplicate column 'percent'", name,
                                       lineno, f + 1);
                    have_pct = 1;
                    field_col[f] = -1;
                    continue;
                }
                size_t hl = strlen(h);
                char base[64];
                snprintf(base, sizeof base, "%s", h);
                /* a name longer than base is no known column (and must not be cut into one) */
                if (hl >= sizeof base)
                    base[0] = '\0';
                else if (hl > 3 && strcmp(h + hl - 3, "_sd") == 0) {
                    base[hl - 3] = '\0';
                    sd = 1;
                }
                for (int k = 0; k < HW_REF_NCOL; k++)
                    if (strcmp(base, col_names[k]) == 0)
                        c = k;
                if (c < 0) {
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: column %d: unknown column '%s', expected percent, "
                                   "hip/knee/ankle_angle, _moment, _power, grf_x, grf_y (or <col>_sd)",
                                   name, lineno, f + 1, h);
                    break;
                }
                unsigned *m = sd ? &seen_sd : &seen;
                if (*m & (1u << c)) {
                    st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: column %d: duplicate column '%s'",
                                   name, lineno, f + 1, h);
                    break;
                }
                *m |= 1u << c;
                if (col_kind(c) == 2 && !units_seen[2]) {
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: column %d: '%s' needs power= in the '#! units' line",
                                   name, lineno, f + 1, h);
                    break;
                }
                if (col_kind(c) == 3 && !units_seen[3]) {
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: column %d: '%s' needs grf= in the '#! units' line", name,
                                   lineno, f + 1, h);
                    break;
                }
                field_col[f] = sd ? 100 + c : c;
            }
            if (st)
                break;
            if (!have_pct) {
                st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: missing column 'percent'", name,
                               lineno);
                break;
            }
            for (int c = 0; c <= HW_REF_ANKLE_MOMENT; c++)
                if (!(seen & (1u << c))) {
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: missing required column '%s' (required: percent, "
                                   "hip/knee/ankle_angle, hip/knee/ankle_moment)",
                                   name, lineno, col_names[c]);
                    break;
                }
            for (int c = 0; c < HW_REF_NCOL && !st; c++)
                if ((seen_sd & (1u << c)) && !(seen & (1u << c)))
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: column '%s_sd' without column '%s'", name, lineno,
                                   col_names[c], col_names[c]);
            r->has = seen;
            r->has_sd = seen_sd;
            nfield = nf;
            have_header = 1;
            header_line = lineno;
            continue;
        }
        /* data row */
        if (nf != nfield) {
            st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: %d columns, expected %d as in the header",
                           name, lineno, nf, nfield);
            break;
        }
        if (nrow >= REF_MAX_ROWS) {
            st = hw_errorf(err, n, HW_ERR_LIMIT, "%s:%d: more than %d data rows", name, lineno,
                           REF_MAX_ROWS);
            break;
        }
        for (int f = 0; f < nf; f++) {
            char *s = trim(fields[f]);
            char *end = NULL;
            double x = strtod(s, &end);
            int fc = field_col[f];
            const char *cn = fc < 0 ? "percent" : col_names[fc % 100];
            if (end == s || *end) {
                st = hw_errorf(err, n, HW_ERR_PARSE,
                               "%s:%d: column %d (%s%s): '%s' is not a number, expected a finite "
                               "decimal value",
                               name, lineno, f + 1, cn, fc >= 100 ? "_sd" : "", s);
                break;
            }
            if (!isfinite(x)) {
                st = hw_errorf(err, n, HW_ERR_NONFINITE,
                               "%s:%d: column %d (%s%s): non-finite value '%s', expected a finite "
                               "number",
                               name, lineno, f + 1, cn, fc >= 100 ? "_sd" : "", s);
                break;
            }
            /* plausibility: a joint angle (or its SD) beyond one turn is a unit mistake, most
             * likely degrees under '#! units angle=rad' */
            if (fc >= 0 && col_kind(fc % 100) == 0 && fabs(x * scale[0]) > 2.0 * HW_PI) {
                st = hw_errorf(err, n, HW_ERR_INVALID,
                               "%s:%d: column %d (%s%s): %g is %g rad, beyond 2*pi: degree values "
                               "under '#! units angle=rad'? expected |angle| <= 2*pi rad (use "
                               "angle=deg for degrees)",
                               name, lineno, f + 1, cn, fc >= 100 ? "_sd" : "", x, x * scale[0]);
                break;
            }
            rows[nrow * REF_MAX_FIELDS + f] = x;
            if (fc < 0) {
                double prev = nrow > 0 ? rows[(nrow - 1) * REF_MAX_FIELDS + f] : -1.0;
                if (nrow == 0 && fabs(x) > 1e-9)
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: column %d (percent): first row is %g, expected 0 (heel "
                                   "strike)",
                                   name, lineno, f + 1, x);
                else if (nrow > 0 && !(x > prev))
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: column %d (percent): %g after %g, expected strictly "
                                   "increasing gait-cycle percent",
                                   name, lineno, f + 1, x, prev);
                else if (x > 100.0 + 1e-9)
                    st = hw_errorf(err, n, HW_ERR_PARSE,
                                   "%s:%d: column %d (percent): %g, expected at most 100", name,
                                   lineno, f + 1, x);
                if (st)
                    break;
            } else if (fc >= 100 && x < 0) {
                st = hw_errorf(err, n, HW_ERR_PARSE,
                               "%s:%d: column %d (%s_sd): negative standard deviation %g", name,
                               lineno, f + 1, cn, x);
                break;
            }
        }
        nrow++;
    }
    if (st == 0 && !have_header)
        st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: no header line, expected "
                       "'percent,hip_angle,...'", name, lineno);
    if (st == 0 && nrow < 4)
        st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: %d data rows, expected at least 4", name,
                       header_line, nrow);
    if (st == 0) {
        r->nrows = nrow;
        int pf = 0;
        while (field_col[pf] != -1)
            pf++;
        int m = nrow;
        if (fabs(rows[(nrow - 1) * REF_MAX_FIELDS + pf] - 100.0) < 1e-9)
            m--; /* the 100 % row closes the cycle: periodic interpolation uses row 0 there */
        double x[REF_MAX_ROWS], y[REF_MAX_ROWS];
        for (int i = 0; i < m; i++)
            x[i] = rows[i * REF_MAX_FIELDS + pf];
        for (int f = 0; f < nfield; f++) {
            int fc = field_col[f];
            if (fc < 0)
                continue;
            int c = fc % 100;
            double sc = scale[col_kind(c)];
            for (int i = 0; i < m; i++)
                y[i] = rows[i * REF_MAX_FIELDS + f] * sc;
            double *dst = fc >= 100 ? r->sd[c] : r->v[c];
            for (int i = 0; i < HW_REF_N - 1; i++) {
                dst[i] = periodic_hermite(x, y, m, (double)i);
                if (fc >= 100 && dst[i] < 0)
                    dst[i] = 0;
            }
            dst[HW_REF_N - 1] = dst[0];
        }
    }
    free(buf);
    free(rows);
    return st;
}

void hw_refdata_other_leg(const hw_refdata *r, int col, double out[HW_REF_N])
{
    HW_ASSERT(r != NULL && col >= 0 && col < HW_REF_NCOL);
    for (int i = 0; i < HW_REF_N; i++)
        out[i] = r->v[col][(i + 50) % (HW_REF_N - 1)];
}

void hw_refdata_dpercent(const double in[HW_REF_N], double out[HW_REF_N])
{
    const int m = HW_REF_N - 1;
    for (int i = 0; i < m; i++)
        out[i] = 0.5 * (in[(i + 1) % m] - in[(i + m - 1) % m]);
    out[m] = out[0];
}

void hw_refdata_label(const char *source, char *out, size_t n)
{
    if (!out || n == 0) return;
    const char *s = source && *source ? source : "reference";
    const char *slash = strrchr(s, '/');
    if (slash && slash[1]) s = slash + 1;
    size_t word = strcspn(s, " ,(");
    const char *year = NULL;
    for (const char *p = s; *p && !year; p++)
        if ((p[0] == '1' && p[1] == '9') || (p[0] == '2' && p[1] == '0'))
            if (isdigit((unsigned char)p[2]) && isdigit((unsigned char)p[3]) && !isdigit((unsigned char)p[4]) &&
                (p == s || !isdigit((unsigned char)p[-1])))
                year = p;
    if (year && word > 0 && word < 40 && year > s + word) {
        snprintf(out, n, "%.*s %.4s", (int)word, s, year);
        return;
    }
    size_t len = strcspn(s, ",");
    if (len > 40) len = 40;
    snprintf(out, n, "%.*s", (int)len, s);
}

int hw_refdata_check_powers(const hw_refdata *r, double corr[3], char *msg, size_t n)
{
    HW_ASSERT(r != NULL);
    static const char *const joint[3] = {"hip", "knee", "ankle"};
    static const char *const moment_sign[3] = {"extensor +", "extensor +", "plantarflexor +"};
    static const char *const angle_sign[3] = {"flexion +", "flexion +", "dorsiflexion +"};
    int bad = 0;
    size_t used = 0;
    if (msg && n) msg[0] = 0;
    for (int j = 0; j < 3; j++) {
        if (corr) corr[j] = NAN;
        unsigned need = (1u << (HW_REF_HIP_ANGLE + j)) | (1u << (HW_REF_HIP_MOMENT + j)) |
                        (1u << (HW_REF_HIP_POWER + j));
        if ((r->has & need) != need) continue;
        double d[HW_REF_N];
        hw_refdata_dpercent(r->v[HW_REF_HIP_ANGLE + j], d);
        /* q = −M·dθ/d(percent); the file's power P = q·100/T */
        double sq = 0, sp = 0, sqq = 0, spp = 0, sqp = 0;
        const int m = HW_REF_N - 1;
        for (int i = 0; i < m; i++) {
            double q = -r->v[HW_REF_HIP_MOMENT + j][i] * d[i], p = r->v[HW_REF_HIP_POWER + j][i];
            sq += q, sp += p, sqq += q * q, spp += p * p, sqp += q * p;
        }
        double cov = sqp - sq * sp / m, vq = sqq - sq * sq / m, vp = spp - sp * sp / m;
        double c = vq > 0 && vp > 0 ? cov / sqrt(vq * vp) : (double)NAN;
        if (corr) corr[j] = c;
        char line[400] = "";
        if (!(c >= 0.5))
            snprintf(line, sizeof line,
                     "%s: %s_power contradicts %s_moment x angular velocity (correlation %.2f over the cycle, "
                     "expected near +1): check the signs of %s_moment (%s), %s_angle (%s) and %s_power\n",
                     joint[j], joint[j], joint[j], c, joint[j], moment_sign[j], joint[j], angle_sign[j], joint[j]);
        else if (r->stride_time > 0 && sqp > 0) {
            double t_implied = 100.0 * sqq / sqp; /* least squares of P = q·100/T */
            if (fabs(t_implied / r->stride_time - 1) > 0.25)
                snprintf(line, sizeof line,
                         "%s: %s_power is %.2f times %s_moment x angular velocity at the file's stride time %.4g s "
                         "(the powers imply %.3g s): check the units of the moment, angle and power columns\n",
                         joint[j], joint[j], r->stride_time / t_implied, joint[j], r->stride_time, t_implied);
        }
        if (line[0]) {
            bad++;
            if (msg && used < n) {
                snprintf(msg + used, n - used, "%s", line);
                used += strlen(msg + used);
            }
        }
    }
    if (msg && used > 0 && msg[used - 1] == '\n') msg[used - 1] = 0;
    return bad;
}

/* ---- participants ----------------------------------------------------------------------------- */

int hw_refdata_participants_load(const char *path, hw_participant *p, int max, int *count,
                                 char *err, size_t n)
{
    HW_ASSERT(p != NULL && count != NULL);
    *count = 0;
    FILE *f = hw_input_open(path, 0, "participants file", err, n);
    if (!f)
        return HW_ERR_IO;
    char line[512];
    int lineno = 0, header = 0, st = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        size_t ll = strlen(line);
        if (ll && line[ll - 1] == '\n')
            line[--ll] = '\0';
        else if (!feof(f)) {
            st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: line longer than %zu bytes; expected a "
                           "participants CSV line", path, lineno, sizeof line - 2);
            break;
        }
        char *l = trim(lineno == 1 && strncmp(line, "\xEF\xBB\xBF", 3) == 0 ? line + 3 : line);
        if (!*l || l[0] == '#')
            continue;
        if (!header) {
            if (strcmp(l, "participant,mass_kg,speed_m_per_s,cm_height_m,leg_length_m") != 0) {
                st = hw_errorf(err, n, HW_ERR_PARSE,
                               "%s:%d: header '%s', expected "
                               "participant,mass_kg,speed_m_per_s,cm_height_m,leg_length_m",
                               path, lineno, l);
                break;
            }
            header = 1;
            continue;
        }
        if (*count >= max) {
            st = hw_errorf(err, n, HW_ERR_LIMIT, "%s:%d: more than %d participants", path, lineno,
                           max);
            break;
        }
        hw_participant q;
        char extra;
        if (sscanf(l, "%d,%lf,%lf,%lf,%lf%c", &q.id, &q.mass, &q.speed, &q.cm_height,
                   &q.leg_length, &extra) != 5 ||
            !(q.mass > 0) || !(q.speed > 0) || !(q.cm_height > 0) || !(q.leg_length > 0) ||
            !isfinite(q.mass + q.speed + q.cm_height + q.leg_length)) {
            st = hw_errorf(err, n, HW_ERR_PARSE,
                           "%s:%d: '%s', expected id and four finite numbers > 0", path, lineno, l);
            break;
        }
        p[(*count)++] = q;
    }
    fclose(f);
    if (st == 0 && !header)
        st = hw_errorf(err, n, HW_ERR_PARSE, "%s: no header line", path);
    return st;
}
