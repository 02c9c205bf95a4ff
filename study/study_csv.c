/* hillwalk — the study's evaluation record files (evaluations.csv, archive.csv, front.csv):
 * writing, truncating for a resume, reading back (study/internal.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nsga2/nsga2.h"
#include "study/internal.h"

static const char *const aux_names[HW_STUDY_NAUX] = {
    "outcome", "steady", "time", "distance", "D", "N", "strides", "speed", "cot_metab",
    "cot_mech", "R_hip", "R_knee", "R_ankle", "R_mean", "R_moment_mean", "cost1", "limit_work"};

void hw_study_csv_header(FILE *fp, const hw_study *s)
{
    fprintf(fp, "generation,index,status,outcome");
    for (int i = 0; i < s->nvar; i++)
        fprintf(fp, ",%s", s->var[i].key);
    for (int j = 0; j < s->nobj; j++)
        fprintf(fp, ",f_%s", hw_study_obj_name(s->obj[j]));
    fprintf(fp, ",cv,v_fall,v_speed,v_limit");
    for (int k = 1; k < HW_STUDY_NAUX; k++)
        fprintf(fp, ",%s", aux_names[k]);
    fputc('\n', fp);
}

void hw_study_csv_row(FILE *fp, const hw_study *s, int gen, int idx, int status, const double *x,
                      const double *f, const double *cvs, const double *aux)
{
    int ok = status == HW_NSGA2_EVAL_OK;
    const char *outcome = ok ? hw_walker_outcome_name((hw_walker_outcome)(int)aux[0]) : "-";
    fprintf(fp, "%d,%d,%s,%s", gen, idx, hw_nsga2_eval_kind_string(status), outcome);
    for (int i = 0; i < s->nvar; i++)
        fprintf(fp, ",%.17g", x[i]);
    for (int j = 0; j < s->nobj; j++)
        fprintf(fp, ok ? ",%.17g" : ",nan", ok ? f[j] : 0.0);
    for (int k = 0; k < HW_STUDY_NFIXED; k++)
        fprintf(fp, ok ? ",%.17g" : ",nan", ok ? cvs[k] : 0.0);
    for (int k = 1; k < HW_STUDY_NAUX; k++)
        fprintf(fp, ok ? ",%.17g" : ",nan", ok ? aux[k] : 0.0);
    fputc('\n', fp);
}

static char *header_text(const hw_study *s, size_t *len)
{
    char *buf = NULL;
    FILE *m = open_memstream(&buf, len);
    if (!m)
        return NULL;
    hw_study_csv_header(m, s);
    if (fclose(m) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

int hw_study_csv_truncate(const char *path, const hw_study *s, int maxgen, char *err, size_t n)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        if (errno == ENOENT && maxgen < 0)
            return 0;
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
    }
    size_t hlen = 0;
    char *hdr = header_text(s, &hlen);
    char *keep = NULL, *line = NULL;
    size_t nkeep = 0, cap = 0;
    ssize_t len;
    int lineno = 0, st = hdr ? 0 : HW_ERR_NOMEM;
    while (st == 0 && (len = getline(&line, &cap, fp)) > 0) {
        lineno++;
        if (line[len - 1] != '\n') /* partial last line of a killed run */
            break;
        if (lineno == 1) {
            if ((size_t)len != hlen || memcmp(line, hdr, hlen) != 0)
                st = hw_errorf(err, n, HW_ERR_PARSE,
                               "%s:1: the header is not this study's (expected its columns: %.*s)",
                               path, (int)(hlen > 0 ? hlen - 1 : 0), hdr);
        } else if (atoi(line) > maxgen)
            continue;
        char *nk = st == 0 ? realloc(keep, nkeep + (size_t)len) : NULL;
        if (st == 0 && !nk)
            st = HW_ERR_NOMEM;
        if (st)
            break;
        keep = nk;
        memcpy(keep + nkeep, line, (size_t)len);
        nkeep += (size_t)len;
    }
    fclose(fp);
    free(line);
    free(hdr);
    if (st == 0) {
        fp = fopen(path, "w");
        if (!fp || (nkeep && fwrite(keep, 1, nkeep, fp) != nkeep) || fclose(fp) != 0)
            st = hw_errorf(err, n, HW_ERR_IO, "%s: cannot rewrite: %s", path, strerror(errno));
    } else if (st == HW_ERR_NOMEM)
        hw_errorf(err, n, st, "out of memory");
    free(keep);
    return st;
}

void hw_study_rows_free(hw_study_rows *r)
{
    free(r->row);
    free(r->data);
    memset(r, 0, sizeof *r);
}

static int grow(hw_study_rows *r)
{
    int cap = r->cap ? 2 * r->cap : 256;
    hw_study_row *nr = realloc(r->row, sizeof *nr * (size_t)cap);
    if (!nr)
        return HW_ERR_NOMEM;
    r->row = nr;
    double *nd = realloc(r->data, sizeof *nd * (size_t)cap * (size_t)r->ncols);
    if (!nd)
        return HW_ERR_NOMEM;
    r->data = nd;
    r->cap = cap;
    return 0;
}

static int outcome_of(const char *t)
{
    for (int o = HW_WALKER_COMPLETED; o <= HW_WALKER_SOLVER; o++)
        if (strcmp(t, hw_walker_outcome_name((hw_walker_outcome)o)) == 0)
            return o;
    return -1;
}

int hw_study_csv_load(const char *path, const hw_study *s, hw_study_rows *r, char *err, size_t n)
{
    memset(r, 0, sizeof *r);
    r->ncols = HW_STUDY_NUMCOLS(s);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return hw_errorf(err, n, HW_ERR_IO, "%s: %s", path, strerror(errno));
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    int lineno = 0, st = 0;
    while (st == 0 && (len = getline(&line, &cap, fp)) > 0) {
        if (++lineno == 1)
            continue;
        if (line[len - 1] != '\n')
            break;
        if (r->n == r->cap && grow(r) != 0) {
            st = hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
            break;
        }
        hw_study_row *w = &r->row[r->n];
        char *p = line, *end;
        w->gen = (int)strtol(p, &end, 10);
        if (*end != ',')
            goto bad;
        w->idx = (int)strtol(end + 1, &end, 10);
        if (*end != ',')
            goto bad;
        p = end + 1;
        char *c = strchr(p, ',');
        if (!c)
            goto bad;
        *c = '\0';
        w->ok = strcmp(p, "ok") == 0;
        p = c + 1;
        if (!(c = strchr(p, ',')))
            goto bad;
        *c = '\0';
        w->outcome = outcome_of(p);
        p = c + 1;
        double *v = r->data + (size_t)r->n * (size_t)r->ncols;
        for (int k = 0; k < r->ncols; k++) {
            v[k] = strtod(p, &end);
            if (end == p || *end != (k + 1 < r->ncols ? ',' : '\n'))
                goto bad;
            p = end + 1;
        }
        r->n++;
        continue;
    bad:
        st = hw_errorf(err, n, HW_ERR_PARSE, "%s:%d: expected %d comma-separated columns of this "
                       "study", path, lineno, r->ncols + 4);
    }
    fclose(fp);
    free(line);
    for (int i = 0; i < r->n; i++)
        r->row[i].v = r->data + (size_t)i * (size_t)r->ncols;
    if (st)
        hw_study_rows_free(r);
    return st;
}
