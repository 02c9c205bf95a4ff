/* nsga2 quality indicators: exact hypervolume (sweep for two objectives, HSO slicing — While et al.
 * 2006 — for more), IGD, and reference-front files. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "nsga2/internal.h"

/* Points are sorted as (row pointer, sort column) pairs, so the comparator needs no global state. */
typedef struct row {
    const double *p;
    int col;
} row;

static int cmp_row(const void *a, const void *b)
{
    const row *x = a, *y = b;
    double u = x->p[x->col], v = y->p[y->col];
    if (u < v)
        return -1;
    if (u > v)
        return 1;
    /* tie: secondary key is column 0 (or 1 when sorting by 0), then the address (a total order) */
    int c2 = x->col == 0 ? 1 : 0;
    u = x->p[c2];
    v = y->p[c2];
    if (u < v)
        return -1;
    if (u > v)
        return 1;
    return (x->p > y->p) - (x->p < y->p);
}

/* 2-D sweep over rows already sorted by column 0: strips between successive f2 levels. */
static double hv2_sorted(int n, const row *r, const double *ref)
{
    double hv = 0.0, cur = ref[1];
    for (int i = 0; i < n; i++) {
        double y = r[i].p[1];
        if (y < cur) {
            hv += (ref[0] - r[i].p[0]) * (cur - y);
            cur = y;
        }
    }
    return hv;
}

/* HSO: slice along the last objective; the slab between successive levels has the (m-1)-D volume of
 * the points at or below it.  For m = 3 the 2-D set is kept sorted by insertion: O(n^2) in all. */
static int hv_rec(int n, int m, const double *const *p, const double *ref, double *out)
{
    if (n == 0) {
        *out = 0.0;
        return 0;
    }
    if (m == 1) {
        double lo = p[0][0];
        for (int i = 1; i < n; i++)
            lo = p[i][0] < lo ? p[i][0] : lo;
        *out = ref[0] - lo;
        return 0;
    }
    row *r = malloc(sizeof *r * (size_t)n);
    if (r == NULL)
        return HW_ERR_NOMEM;
    for (int i = 0; i < n; i++) {
        r[i].p = p[i];
        r[i].col = m - 1;
    }
    if (m == 2) {
        for (int i = 0; i < n; i++)
            r[i].col = 0;
        qsort(r, (size_t)n, sizeof *r, cmp_row);
        *out = hv2_sorted(n, r, ref);
        free(r);
        return 0;
    }
    qsort(r, (size_t)n, sizeof *r, cmp_row);
    double hv = 0.0;
    int status = 0;
    if (m == 3) {
        row *s = malloc(sizeof *s * (size_t)n); /* projected set, sorted by column 0 */
        if (s == NULL) {
            free(r);
            return HW_ERR_NOMEM;
        }
        for (int i = 0; i < n; i++) {
            row q = {r[i].p, 0};
            int pos = i;
            while (pos > 0 && cmp_row(&s[pos - 1], &q) > 0) {
                s[pos] = s[pos - 1];
                pos--;
            }
            s[pos] = q;
            double top = i + 1 < n ? r[i + 1].p[2] : ref[2];
            double depth = top - r[i].p[2];
            if (depth > 0.0)
                hv += hv2_sorted(i + 1, s, ref) * depth;
        }
        free(s);
    } else {
        const double **q = malloc(sizeof *q * (size_t)n);
        if (q == NULL) {
            free(r);
            return HW_ERR_NOMEM;
        }
        for (int i = 0; i < n && status == 0; i++) {
            q[i] = r[i].p;
            double top = i + 1 < n ? r[i + 1].p[m - 1] : ref[m - 1];
            double depth = top - r[i].p[m - 1], a = 0.0;
            if (depth > 0.0) {
                status = hv_rec(i + 1, m - 1, q, ref, &a);
                hv += a * depth;
            }
        }
        free(q);
    }
    free(r);
    *out = hv;
    return status;
}

int hw_nsga2_hypervolume(int n, int m, const double *f, const double *ref, double *hv)
{
    *hv = 0.0;
    if (n <= 0)
        return 0;
    const double **p = malloc(sizeof *p * (size_t)n);
    if (p == NULL)
        return HW_ERR_NOMEM;
    int k = 0;
    for (int i = 0; i < n; i++) {
        const double *x = f + (size_t)i * m;
        int in = 1;
        for (int j = 0; j < m; j++)
            if (!(x[j] < ref[j]))
                in = 0;
        if (in)
            p[k++] = x;
    }
    int status = hv_rec(k, m, p, ref, hv);
    free(p);
    return status;
}

/* Squared distance of front point i to reference point r, summed in objective order (the
 * brute-force and the pruned search compute the same values). */
static double igd_d2(int m, const double *a, const double *b)
{
    double d2 = 0.0;
    for (int j = 0; j < m; j++) {
        double d = a[j] - b[j];
        d2 += d * d;
    }
    return d2;
}

static int cmp_f1(const void *a, const void *b)
{
    double x = **(const double *const *)a, y = **(const double *const *)b;
    return (x > y) - (x < y);
}

/* Lower bound of the squared distance from q to every point of a 2-D staircase segment whose f1
 * lie on one side of q[0] (from f1 at its near end dx away) and whose f2 span [lo2, hi2]: the sum of
 * the squared gaps to the segment's bounding box.  Each gap is a rounded difference no larger than
 * the same difference for any point inside (rounding is monotone and |fl(a-b)| = fl(|a-b|)), so the
 * bound, rounded the way igd_d2 rounds, is never above a point's computed d². */
static inline double box_d2(double dx, double lo2, double hi2, double q2)
{
    double above = lo2 - q2, below = q2 - hi2; /* at most one is positive */
    double dy = above > below ? above : below;
    dy = dy > 0.0 ? dy : 0.0;
    return 0.0 + dx * dx + dy * dy;
}

/* Bound of the unvisited staircase segment pt[i], pt[i+s], .., pt[k] (see stair_side). */
static inline double stair_bound(const double *const *pt, int i, int k, int s, const double *q)
{
    const double *ni = pt[i], *nk = pt[k];
    return s > 0 ? box_d2(ni[0] - q[0], nk[1], ni[1], q[1]) : box_d2(q[0] - ni[0], ni[1], nk[1], q[1]);
}

/* Lowers *best to the nearest squared distance from q to the staircase points pt[i], pt[i+s], ..,
 * pt[k] if one is nearer: s = +1 for the points right of q[0] (f1 growing and f2 falling with the
 * index), s = -1 for those left of it walked down from the nearest.  Branch and bound: the
 * unvisited points are always a segment between two ends; it is dropped once its bounding box is
 * no nearer than the best point found, else the end whose removal leaves the larger bound is
 * visited next (the near end when the front is close, the far end of a front far above or below). */
static inline void stair_side(const double *const *pt, int i, int k, int s, const double *q, double *best, int *arg)
{
    if (s > 0 ? i > k : i < k)
        return;
    double b = stair_bound(pt, i, k, s, q);
    while (b < *best) {
        if (i == k) {
            double d2 = igd_d2(2, pt[i], q);
            if (d2 < *best)
                *best = d2, *arg = i;
            return;
        }
        double bi = stair_bound(pt, i + s, k, s, q), bk = stair_bound(pt, i, k - s, s, q);
        int v = bk > bi ? k : i;
        double d2 = igd_d2(2, pt[v], q);
        if (d2 < *best)
            *best = d2, *arg = v;
        if (v == i)
            i += s, b = bi;
        else
            k -= s, b = bk;
    }
}

/* IGD = mean over the reference points of the distance to the nearest front point.  The front is
 * sorted by f1 and each search walks outwards from the reference point's f1, stopping in a
 * direction once the f1 difference alone, squared, is no less than the best squared distance:
 * d² is a sum of non-negative rounded terms, so it is never below its first term, and that term
 * grows along the walk, so the pruned points could not have been nearer.  A two-objective front
 * whose f2 does not rise along f1 (a non-dominated set: the usual case) is searched by
 * stair_side's tighter bounds instead, which also prune a front far from the reference points.
 * The minimum is over the same computed values as the all-pairs search's, hence the same bits; the
 * all-pairs search is the fallback without memory or with a non-finite f1. */
double hw_nsga2_igd(int n, int m, const double *f, int nref, const double *ref_front)
{
    if (n <= 0)
        return HUGE_VAL;
    const double **pt = malloc(sizeof *pt * (size_t)n);
    int finite = pt != NULL;
    for (int i = 0; i < n && finite; i++) {
        finite = isfinite(f[(size_t)i * m]);
        pt[i] = f + (size_t)i * m;
    }
    double sum = 0.0;
    if (!finite) {
        for (int r = 0; r < nref; r++) {
            double best = HUGE_VAL;
            for (int i = 0; i < n; i++) {
                double d2 = igd_d2(m, f + (size_t)i * m, ref_front + (size_t)r * m);
                best = d2 < best ? d2 : best;
            }
            sum += sqrt(best);
        }
        free(pt);
        return nref > 0 ? sum / nref : 0.0;
    }
    qsort(pt, (size_t)n, sizeof *pt, cmp_f1);
    int stair = m == 2 && isfinite(pt[0][1]);
    for (int i = 1; i < n && stair; i++)
        stair = isfinite(pt[i][1]) && pt[i][1] <= pt[i - 1][1];
    int lo = 0, arg = 0;
    for (int r = 0; r < nref; r++) {
        const double *q = ref_front + (size_t)r * m;
        /* lo = the first point with f1 >= q[0]: by a step from the previous reference point's when
         * the reference front comes sorted by f1 (the usual file), else by bisection */
        if (r > 0 && q[0] >= q[-m]) {
            while (lo < n && pt[lo][0] < q[0])
                lo++;
        } else {
            int hi = n;
            lo = 0;
            while (lo < hi) {
                int mid = lo + (hi - lo) / 2;
                if (pt[mid][0] < q[0])
                    lo = mid + 1;
                else
                    hi = mid;
            }
        }
        double best = HUGE_VAL;
        if (stair) {
            /* the previous reference point's nearest first: a near bound from the start */
            best = igd_d2(2, pt[arg], q);
            stair_side(pt, lo, n - 1, 1, q, &best, &arg);
            stair_side(pt, lo - 1, 0, -1, q, &best, &arg);
            sum += sqrt(best);
            continue;
        }
        for (int i = lo; i < n; i++) {
            double d = pt[i][0] - q[0];
            if (d * d >= best)
                break;
            double d2 = igd_d2(m, pt[i], q);
            best = d2 < best ? d2 : best;
        }
        for (int i = lo - 1; i >= 0; i--) {
            double d = pt[i][0] - q[0];
            if (d * d >= best)
                break;
            double d2 = igd_d2(m, pt[i], q);
            best = d2 < best ? d2 : best;
        }
        sum += sqrt(best);
    }
    free(pt);
    return nref > 0 ? sum / nref : 0.0;
}

/* strtod's value and end for the plain decimals of front files ("0.968377", "-1.5e-3") whose digits
 * fit 19 places as an integer M < 2^53 and whose decimal exponent q is within ±22: M and 10^|q| are
 * exact doubles and M·10^q one correctly rounded product or quotient (Clinger), as strtod rounds
 * in the default mode.  Anything else (more digits, larger exponents, hex, inf, a number not
 * followed by a blank or the line's end) is strtod's own.  errno is left to strtod's path. */
static double front_number(const char *s, char **end)
{
    static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char *p = s;
    while (*p == ' ' || *p == '\t')
        p++;
    int neg = *p == '-';
    if (*p == '-' || *p == '+')
        p++;
    uint64_t M = 0;
    int nd = 0, q = 0, any = 0;
    for (; *p >= '0' && *p <= '9'; p++, any = 1)
        if (M != 0 || *p != '0') {
            if (++nd > 19)
                return strtod(s, end);
            M = M * 10 + (uint64_t)(*p - '0');
        }
    if (*p == '.')
        for (p++; *p >= '0' && *p <= '9'; p++, any = 1) {
            q--;
            if (M != 0 || *p != '0') {
                if (++nd > 19)
                    return strtod(s, end);
                M = M * 10 + (uint64_t)(*p - '0');
            }
        }
    if (!any)
        return strtod(s, end);
    if (*p == 'e' || *p == 'E') {
        const char *e = p + 1;
        int eneg = *e == '-', x = 0, ed = 0;
        if (*e == '-' || *e == '+')
            e++;
        for (; *e >= '0' && *e <= '9' && ed < 4; e++, ed++)
            x = x * 10 + (*e - '0');
        if (ed == 0 || (*e >= '0' && *e <= '9'))
            return strtod(s, end);
        q += eneg ? -x : x;
        p = e;
    }
    if (!(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == '\0') || M > (UINT64_C(1) << 53) ||
        q < -22 || q > 22)
        return strtod(s, end);
    double v = (double)M;
    v = q < 0 ? v / p10[-q] : v * p10[q];
    *end = (char *)p;
    return neg ? -v : v;
}

int hw_nsga2_front_load(const char *path, int m, double **f, int *n, char *err, size_t errn)
{
    *f = NULL;
    *n = 0;
    FILE *fp = hw_input_open(path, 0, "reference front", err, errn);
    if (fp == NULL)
        return HW_ERR_IO;
    size_t cap = 1024, cnt = 0;
    double *a = malloc(sizeof *a * cap * (size_t)m);
    char line[4096];
    int lineno = 0, status = 0;
    if (a == NULL) {
        fclose(fp);
        return HW_ERR_NOMEM;
    }
    while (fgets(line, sizeof line, fp) != NULL) {
        lineno++;
        char *s = line;
        if (lineno == 1 && strncmp(s, "\xEF\xBB\xBF", 3) == 0)
            s += 3;
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == '#' || *s == '\n' || *s == '\r' || *s == '\0')
            continue;
        if (cnt == cap) {
            double *b = realloc(a, sizeof *a * cap * 2 * (size_t)m);
            if (b == NULL) {
                status = HW_ERR_NOMEM;
                break;
            }
            a = b;
            cap *= 2;
        }
        for (int j = 0; j < m; j++) {
            char *end;
            errno = 0;
            double v = front_number(s, &end);
            if (end == s || errno != 0 || !isfinite(v)) {
                status = hw_errorf(err, errn, HW_ERR_PARSE, "%s:%d: expected %d finite numbers per line",
                                   path, lineno, m);
                break;
            }
            a[cnt * (size_t)m + (size_t)j] = v;
            s = end;
        }
        if (status != 0)
            break;
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n')
            s++;
        if (*s != '\0') {
            status = hw_errorf(err, errn, HW_ERR_PARSE, "%s:%d: more than %d numbers on the line", path,
                               lineno, m);
            break;
        }
        cnt++;
    }
    fclose(fp);
    if (status != 0) {
        free(a);
        return status;
    }
    *f = a;
    *n = (int)cnt;
    return 0;
}

typedef struct frow {
    const double *f;
    int m, i;
} frow;

static int cmp_frow(const void *a, const void *b)
{
    const frow *x = a, *y = b;
    for (int j = 0; j < x->m; j++) {
        if (x->f[j] < y->f[j])
            return -1;
        if (x->f[j] > y->f[j])
            return 1;
    }
    return (x->i > y->i) - (x->i < y->i);
}

/* The feasible first front (see hw_nsga2_front_indices); ranked: from pop->rank (1 = first front)
 * instead of sorting the feasible members again. */
static int front_of(const hw_nsga2_pop *pop, int ranked, int **idx)
{
    int n = pop->n, m = pop->nobj, nf = 0;
    *idx = NULL;
    int *feas = malloc(sizeof *feas * (size_t)(n > 0 ? n : 1));
    double *ff = ranked ? NULL : malloc(sizeof *ff * (size_t)(n > 0 ? n : 1) * (size_t)m);
    int *rank = ranked ? NULL : malloc(sizeof *rank * (size_t)(n > 0 ? n : 1));
    frow *fr = malloc(sizeof *fr * (size_t)(n > 0 ? n : 1));
    int status = HW_ERR_NOMEM;
    if (feas == NULL || (!ranked && (ff == NULL || rank == NULL)) || fr == NULL)
        goto done;
    int k = 0;
    if (ranked) {
        for (int i = 0; i < n; i++)
            if (pop->cv[i] <= 0.0 && pop->rank[i] == 1) {
                fr[k].f = pop->f + (size_t)i * m;
                fr[k].m = m;
                fr[k].i = i;
                k++;
            }
    } else {
        for (int i = 0; i < n; i++)
            if (pop->cv[i] <= 0.0) {
                memcpy(ff + (size_t)nf * m, pop->f + (size_t)i * m, sizeof *ff * (size_t)m);
                feas[nf++] = i;
            }
        if (hw_nsga2_sort(nf, m, ff, NULL, rank) < 0)
            goto done;
        for (int j = 0; j < nf; j++)
            if (rank[j] == 1) {
                fr[k].f = pop->f + (size_t)feas[j] * m;
                fr[k].m = m;
                fr[k].i = feas[j];
                k++;
            }
    }
    qsort(fr, (size_t)k, sizeof *fr, cmp_frow);
    int u = 0;
    for (int j = 0; j < k; j++)
        if (u == 0 || memcmp(fr[j].f, fr[u - 1].f, sizeof(double) * (size_t)m) != 0)
            fr[u++] = fr[j];
    for (int j = 0; j < u; j++)
        feas[j] = fr[j].i;
    *idx = feas;
    feas = NULL;
    status = u;
done:
    free(feas);
    free(ff);
    free(rank);
    free(fr);
    return status;
}

int hw_nsga2_front_indices(const hw_nsga2_pop *pop, int **idx)
{
    return front_of(pop, 0, idx);
}

/* A run's population was ranked by constrained domination over the parents and offspring it was
 * chosen from (feasible = cv <= 0, ahead of every infeasible one), and its feasible members' objectives
 * are finite (a non-finite value fails the evaluation, which makes it infeasible).  Its feasible
 * first front is then its feasible members of rank 1: when the feasible first front of the larger
 * set has at least N members the survivors are all in it and none dominates another; when it has
 * fewer it survives whole and every other feasible survivor is dominated by one of its members
 * (domination is transitive), so it is again the survivors' own. */
int hw_nsga2_front_indices_ranked(const hw_nsga2_pop *pop, int **idx)
{
    return front_of(pop, 1, idx);
}

int hw_nsga2_best(const hw_nsga2_pop *pop, int obj)
{
    int best = -1;
    for (int i = 0; i < pop->n; i++)
        if (pop->cv[i] <= 0.0 &&
            (best < 0 || pop->f[(size_t)i * pop->nobj + obj] < pop->f[(size_t)best * pop->nobj + obj]))
            best = i;
    return best;
}
