/* hillwalk — OpenSim 4 storage files: .sto kinematics and .mot ground reaction forces (see
 * report/opensim.h).  Header as OpenSim's Storage reader expects:
 *   name / version=1 / nRows=N / nColumns=M (time included) / inDegrees=yes|no / endheader
 * followed by one tab-separated line of column labels and N rows. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/opensim.h"

static int write_header(FILE *f, const char *name, int in_degrees, int nrows, int ncolumns)
{
    fprintf(f, "%s\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=%s\nendheader\n", name ? name : "hillwalk",
            nrows, ncolumns, in_degrees ? "yes" : "no");
    return 0;
}

int hw_opensim_write_table(const char *path, const char *name, int in_degrees, int nrows,
                           const double *time, int ncol, const char *const *colname,
                           const double *data, char *err, size_t n)
{
    if (!path || nrows < 1 || ncol < 1 || !time || !colname || !data)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need at least one row and one column (got %d rows, %d columns)",
                         path ? path : "(null)", nrows, ncol);
    for (int c = 0; c < ncol; c++)
        if (!colname[c] || !*colname[c] || strpbrk(colname[c], " \t\n"))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: column %d has an empty name or whitespace in it", path, c + 1);
    for (int r = 0; r < nrows; r++) {
        if (!isfinite(time[r]) || (r > 0 && !(time[r] > time[r - 1])))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: row %d: time %g is not finite or not increasing", path,
                             r + 1, time[r]);
        for (int c = 0; c < ncol; c++)
            if (!isfinite(data[(size_t)r * (size_t)ncol + (size_t)c]))
                return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: row %d, column %s is not finite (OpenSim cannot "
                                 "read it)", path, r + 1, colname[c]);
    }
    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    write_header(f, name, in_degrees, nrows, ncol + 1);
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

#define GRF_COLS 9
#define MAX_FEET 4

int hw_opensim_write_grf(const char *path, int nrows, const double *time, int nfeet,
                         const double *force, const double *cop, char *err, size_t n)
{
    if (nfeet < 1 || nfeet > MAX_FEET || !force || !cop)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need 1..%d feet with forces and centres of pressure",
                         path ? path : "(null)", MAX_FEET);
    static const char *const suffix[GRF_COLS] = {"ground_force_vx", "ground_force_vy", "ground_force_vz",
                                                 "ground_force_px", "ground_force_py", "ground_force_pz",
                                                 "ground_torque_x", "ground_torque_y", "ground_torque_z"};
    char names[MAX_FEET * GRF_COLS][40];
    const char *cn[MAX_FEET * GRF_COLS];
    for (int k = 0; k < nfeet; k++)
        for (int c = 0; c < GRF_COLS; c++) {
            char *d = names[k * GRF_COLS + c];
            if (k == 0) snprintf(d, 40, "%s", suffix[c]);
            else snprintf(d, 40, "%d_%s", k, suffix[c]);
            cn[k * GRF_COLS + c] = d;
        }
    if (!path || nrows < 1 || !time)
        return hw_errorf(err, n, HW_ERR_INVALID, "%s: need at least one row", path ? path : "(null)");
    for (int r = 0; r < nrows; r++) {
        if (!isfinite(time[r]) || (r > 0 && !(time[r] > time[r - 1])))
            return hw_errorf(err, n, HW_ERR_INVALID, "%s: row %d: time %g is not finite or not increasing", path,
                             r + 1, time[r]);
        for (int k = 0; k < 2 * nfeet; k++)
            if (!isfinite(force[(size_t)r * (size_t)(2 * nfeet) + (size_t)k]))
                return hw_errorf(err, n, HW_ERR_NONFINITE, "%s: row %d: force of foot %d is not finite", path, r + 1,
                                 k / 2);
    }
    FILE *f = fopen(path, "w");
    if (!f) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    write_header(f, "hillwalk ground reaction forces", 0, nrows, 1 + GRF_COLS * nfeet);
    fputs("time", f);
    for (int c = 0; c < GRF_COLS * nfeet; c++) fprintf(f, "\t%s", cn[c]);
    fputc('\n', f);
    for (int r = 0; r < nrows; r++) {
        fprintf(f, "%.8g", time[r]);
        for (int k = 0; k < nfeet; k++) {
            const double *fk = force + (size_t)r * (size_t)(2 * nfeet) + 2 * (size_t)k;
            double px = cop[(size_t)r * (size_t)nfeet + (size_t)k];
            if (!isfinite(px)) px = 0;
            fprintf(f, "\t%.8g\t%.8g\t0\t%.8g\t0\t0\t0\t0\t0", fk[0], fk[1], px);
        }
        fputc('\n', f);
    }
    if (fclose(f)) return hw_errorf(err, n, HW_ERR_IO, "cannot write %s", path);
    return 0;
}
