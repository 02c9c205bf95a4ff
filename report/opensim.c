/* hillwalk — OpenSim 4 files (see report/opensim.h).  Header as OpenSim's Storage and STOFileAdapter
 * readers expect:
 *   name / version=1 / nRows=N / nColumns=M (time included) / inDegrees=yes|no / free text / endheader
 * followed by one tab-separated line of column labels and N rows. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/opensim.h"

#define GRF_COLS 9
#define MAX_FEET 4
#define SIDE_MAX 16

static int check_note(const char *path, const char *note, char *err, size_t n)
{
    if (note && (strchr(note, '=') || strstr(note, "endheader")))
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: a header note may contain neither '=' nor \"endheader\" "
                         "(OpenSim would read it as a key or as the end of the header)", path);
    return 0;
}

static void write_header(FILE *f, const char *name, const char *note, int in_degrees, int nrows, int ncolumns)
{
    fprintf(f, "%s\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=%s\n", name ? name : "hillwalk", nrows, ncolumns,
            in_degrees ? "yes" : "no");
    if (note && *note) {
        fputs(note, f);
        if (note[strlen(note) - 1] != '\n') fputc('\n', f);
    }
    fputs("endheader\n", f);
}

static int check_time(const char *path, int nrows, const double *time, char *err, size_t n)
{
    for (int r = 0; r < nrows; r++)
        if (!isfinite(time[r]) || (r > 0 && !(time[r] > time[r - 1])))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: row %d: time %g is not finite or not increasing", path,
                             r + 1, time[r]);
    return 0;
}

int hw_opensim_write_table(const char *path, const char *name, const char *note, int in_degrees, int nrows,
                           const double *time, int ncol, const char *const *colname, const double *data,
                           char *err, size_t n)
{
    if (!path || nrows < 1 || ncol < 1 || !time || !colname || !data)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need at least one row and one column (got %d rows, %d columns)",
                         path ? path : "(null)", nrows, ncol);
    for (int c = 0; c < ncol; c++)
        if (!colname[c] || !*colname[c] || strpbrk(colname[c], " \t\n"))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: column %d has an empty name or whitespace in it", path, c + 1);
    int st = check_note(path, note, err, n);
    if (!st) st = check_time(path, nrows, time, err, n);
    if (st) return st;
    for (int r = 0; r < nrows; r++)
        for (int c = 0; c < ncol; c++)
            if (!isfinite(data[(size_t)r * (size_t)ncol + (size_t)c]))
                return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: row %d, column %s is not finite (OpenSim cannot "
                                 "read it)", path, r + 1, colname[c]);
    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    write_header(f, name, note, in_degrees, nrows, ncol + 1);
    fputs("time", f);
    for (int c = 0; c < ncol; c++) fprintf(f, "\t%s", colname[c]);
    fputc('\n', f);
    for (int r = 0; r < nrows; r++) {
        fprintf(f, "%.8g", time[r]);
        for (int c = 0; c < ncol; c++) fprintf(f, "\t%.8g", data[(size_t)r * (size_t)ncol + (size_t)c]);
        fputc('\n', f);
    }
    if (fclose(f)) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    return 0;
}

static int check_sides(const char *path, int nfeet, const char *const *side, char *err, size_t n)
{
    if (nfeet < 1 || nfeet > MAX_FEET || !side)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need 1..%d feet, each with a side name", path, MAX_FEET);
    for (int k = 0; k < nfeet; k++) {
        if (!side[k] || !*side[k] || strlen(side[k]) >= SIDE_MAX || strpbrk(side[k], " \t\n<>&\"'="))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: foot %d: side name \"%s\" is empty, longer than %d "
                             "characters or has whitespace or markup in it", path, k, side[k] ? side[k] : "",
                             SIDE_MAX - 1);
        for (int j = 0; j < k; j++)
            if (strcmp(side[j], side[k]) == 0)
                return hw_errorf(err, n, HW_ERR_INVALID, "%s: feet %d and %d are both named \"%s\"", path, j, k,
                                 side[k]);
    }
    return 0;
}

int hw_opensim_write_grf(const char *path, const char *note, int nrows, const double *time, int nfeet,
                         const char *const *side, const double *force, const double *point,
                         const double *torque, char *err, size_t n)
{
    if (!path || nrows < 1 || !time || !force || !point)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need at least one row with forces and points",
                         path ? path : "(null)");
    int st = check_sides(path, nfeet, side, err, n);
    if (!st) st = check_note(path, note, err, n);
    if (!st) st = check_time(path, nrows, time, err, n);
    if (st) return st;
    static const char *const what[3] = {"force", "point", "torque"};
    for (int r = 0; r < nrows; r++)
        for (size_t i = 0; i < (size_t)nfeet * 3; i++) {
            size_t j = (size_t)r * (size_t)nfeet * 3 + i;
            const double v[3] = {force[j], point[j], torque ? torque[j] : 0};
            for (int w = 0; w < 3; w++)
                if (!isfinite(v[w]))
                    return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: row %d: %s of foot %s is not finite", path,
                                     r + 1, what[w], side[i / 3]);
        }
    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    write_header(f, "hillwalk ground reaction forces", note, 0, nrows, 1 + GRF_COLS * nfeet);
    fputs("time", f);
    static const char *const kind[GRF_COLS] = {"force", "force", "force", "force", "force", "force",
                                               "torque", "torque", "torque"};
    static const char *const comp[GRF_COLS] = {"vx", "vy", "vz", "px", "py", "pz", "x", "y", "z"};
    for (int k = 0; k < nfeet; k++)
        for (int c = 0; c < GRF_COLS; c++) fprintf(f, "\tground_%s_%s_%s", kind[c], side[k], comp[c]);
    fputc('\n', f);
    for (int r = 0; r < nrows; r++) {
        fprintf(f, "%.8g", time[r]);
        for (int k = 0; k < nfeet; k++) {
            size_t j = ((size_t)r * (size_t)nfeet + (size_t)k) * 3;
            fprintf(f, "\t%.8g\t%.8g\t%.8g\t%.8g\t%.8g\t%.8g", force[j], force[j + 1], force[j + 2], point[j],
                    point[j + 1], point[j + 2]);
            if (torque) fprintf(f, "\t%.8g\t%.8g\t%.8g", torque[j], torque[j + 1], torque[j + 2]);
            else fputs("\t0\t0\t0", f);
        }
        fputc('\n', f);
    }
    if (fclose(f)) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    return 0;
}

int hw_opensim_write_external_loads(const char *path, const char *datafile, int nfeet,
                                    const char *const *side, const char *const *body, char *err, size_t n)
{
    if (!path || !datafile || !*datafile || strpbrk(datafile, "<>&\"'\n") || !body)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need a data file name without markup and the bodies",
                         path ? path : "(null)");
    int st = check_sides(path, nfeet, side, err, n);
    if (st) return st;
    for (int k = 0; k < nfeet; k++)
        if (!body[k] || !*body[k] || strpbrk(body[k], " \t\n<>&\"'"))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: foot %s: body name \"%s\" is empty or has whitespace or "
                             "markup in it", path, side[k], body[k] ? body[k] : "");
    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">\n"
          "\t<ExternalLoads name=\"hillwalk_grf\">\n\t\t<objects>\n", f);
    for (int k = 0; k < nfeet; k++) {
        fprintf(f, "\t\t\t<ExternalForce name=\"%s\">\n", side[k]);
        fprintf(f, "\t\t\t\t<applied_to_body>%s</applied_to_body>\n", body[k]);
        fputs("\t\t\t\t<force_expressed_in_body>ground</force_expressed_in_body>\n"
              "\t\t\t\t<point_expressed_in_body>ground</point_expressed_in_body>\n", f);
        fprintf(f, "\t\t\t\t<force_identifier>ground_force_%s_v</force_identifier>\n", side[k]);
        fprintf(f, "\t\t\t\t<point_identifier>ground_force_%s_p</point_identifier>\n", side[k]);
        fprintf(f, "\t\t\t\t<torque_identifier>ground_torque_%s_</torque_identifier>\n", side[k]);
        fputs("\t\t\t</ExternalForce>\n", f);
    }
    fprintf(f, "\t\t</objects>\n\t\t<groups />\n\t\t<datafile>%s</datafile>\n\t</ExternalLoads>\n"
               "</OpenSimDocument>\n", datafile);
    if (fclose(f)) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    return 0;
}
