/* The integrator's own builds of SUNDIALS' serial vector kernels (core/sim_vec.c) and dense LU and
 * matrix operations (core/sim_dense.c) against the library's, bit for bit: the GH2010 walk is
 * bit-identical to one on the library's kernels only if these pass (white box: through
 * core/sim_internal.h, which brings the SUNDIALS headers). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/sim_internal.h"
#include "test/util_sim.h"

/* ---- vector kernels ------------------------------------------------------------------------------ */

/* Bitwise comparison of two arrays. */
static int same_bits(const double *a, const double *b, sunindextype n)
{
    return memcmp(a, b, (size_t)n * sizeof *a) == 0;
}

/* Every replaced vector kernel against the library's on vectors of length n (1..4096) drawn from
 * `seed`, over all special cases of N_VLinearSum and N_VScale (a, b in {±1, 0, ±2, ...}, z aliased to
 * x or y).  Returns 0, HW_ERR_NUMERIC with the first difference in err, or another negative status. */
static int check_vector_ops(int n, unsigned seed, int set, char *err, size_t nerr)
{
    if (n < 1 || n > 4096)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "check_vector_ops: n = %d, expected 1..4096", n);
    SUNContext ctx = NULL;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return hw_errorf(err, nerr, HW_ERR_SOLVER, "check_vector_ops: SUNContext_Create failed");
    /* L*: the library's kernels (reference); M*: ours.  Inputs x, y, w; outputs z. */
    N_Vector L[4] = {NULL}, M[4] = {NULL};
    int bad = 0, st = 0;
    char what[160] = "";
    for (int k = 0; k < 4; k++) {
        L[k] = N_VNew_Serial(n, ctx);
        M[k] = N_VNew_Serial(n, ctx);
        if (L[k] == NULL || M[k] == NULL) {
            st = hw_errorf(err, nerr, HW_ERR_NOMEM, "check_vector_ops: out of memory");
            goto out;
        }
        if ((st = hw_sim_vec_install_set(M[k], set)) != 0) {
            hw_errorf(err, nerr, st, "check_vector_ops: kernel set %d not available", set);
            goto out;
        }
    }
    /* scalars that select every special case of N_VLinearSum and N_VScale, and plain ones */
    static const double sc[] = {1.0, -1.0, 0.0, 2.0, -2.0, 0.3, -0.3, 1e-300, 7.5e10};
    const int nsc = (int)(sizeof sc / sizeof sc[0]);
    unsigned s = seed ? seed : 1u;
    for (int trial = 0; trial < 8; trial++) {
        /* inputs: mixed magnitudes and signs, some exact zeros, ±0 */
        for (int k = 0; k < 3; k++) {
            double *l = NV_DATA_S(L[k]), *m = NV_DATA_S(M[k]);
            for (int i = 0; i < n; i++) {
                s = s * 1103515245u + 12345u;
                double u = (double)((s >> 8) & 0xffffff) / 16777216.0;
                s = s * 1103515245u + 12345u;
                int e = (int)((s >> 8) % 41) - 20;
                double v = (u - 0.5) * pow(10.0, e);
                if (k == 2)
                    v = fabs(v) + 1e-3; /* weights: positive */
                if ((s >> 4) % 17 == 0)
                    v = (s >> 5) % 2 ? 0.0 : -0.0;
                l[i] = m[i] = v;
            }
        }
#define CHECK_VEC(name, kz)                                                                            \
    do {                                                                                               \
        if (!same_bits(NV_DATA_S(L[kz]), NV_DATA_S(M[kz]), n) && bad++ == 0)         \
            snprintf(what, sizeof what, "%s (trial %d, a = %g, b = %g)", name, trial, a, b);           \
    } while (0)
#define CHECK_VAL(name, lv, mv)                                                                        \
    do {                                                                                               \
        double lv_ = (lv), mv_ = (mv);                                                                 \
        if (memcmp(&lv_, &mv_, sizeof lv_) != 0 && bad++ == 0)                                         \
            snprintf(what, sizeof what, "%s (trial %d)", name, trial);                                 \
    } while (0)
        double a = 0.0, b = 0.0;
        /* copy of the inputs so that aliased calls start from the same data */
        double *x0 = malloc((size_t)n * 2 * sizeof *x0);
        if (x0 == NULL) {
            st = hw_errorf(err, nerr, HW_ERR_NOMEM, "check_vector_ops: out of memory");
            goto out;
        }
        memcpy(x0, NV_DATA_S(L[0]), (size_t)n * sizeof *x0);
        memcpy(x0 + n, NV_DATA_S(L[1]), (size_t)n * sizeof *x0);
        for (int ia = 0; ia < nsc; ia++)
            for (int ib = 0; ib < nsc; ib++)
                for (int alias = 0; alias < 3; alias++) { /* z separate, z = x, z = y */
                    a = sc[ia];
                    b = sc[ib];
                    for (int k = 0; k < 2; k++) {
                        memcpy(NV_DATA_S(L[k]), x0 + (size_t)k * n, (size_t)n * sizeof *x0);
                        memcpy(NV_DATA_S(M[k]), x0 + (size_t)k * n, (size_t)n * sizeof *x0);
                    }
                    int kz = alias == 0 ? 3 : alias - 1;
                    N_VLinearSum_Serial(a, L[0], b, L[1], L[kz]);
                    M[0]->ops->nvlinearsum(a, M[0], b, M[1], M[kz]);
                    CHECK_VEC("N_VLinearSum", kz);
                    if (ib == 0 && alias < 2) {
                        N_VScale_Serial(a, L[0], L[alias == 0 ? 3 : 0]);
                        M[0]->ops->nvscale(a, M[0], M[alias == 0 ? 3 : 0]);
                        CHECK_VEC("N_VScale", alias == 0 ? 3 : 0);
                    }
                }
        memcpy(NV_DATA_S(L[0]), x0, (size_t)n * sizeof *x0);
        memcpy(NV_DATA_S(M[0]), x0, (size_t)n * sizeof *x0);
        free(x0);
        a = b = 0.0;
        N_VConst_Serial(0.37, L[3]);
        M[0]->ops->nvconst(0.37, M[3]);
        CHECK_VEC("N_VConst", 3);
        N_VProd_Serial(L[0], L[1], L[3]);
        M[0]->ops->nvprod(M[0], M[1], M[3]);
        CHECK_VEC("N_VProd", 3);
        N_VDiv_Serial(L[0], L[2], L[3]);
        M[0]->ops->nvdiv(M[0], M[2], M[3]);
        CHECK_VEC("N_VDiv", 3);
        N_VAbs_Serial(L[0], L[3]);
        M[0]->ops->nvabs(M[0], M[3]);
        CHECK_VEC("N_VAbs", 3);
        N_VInv_Serial(L[2], L[3]);
        M[0]->ops->nvinv(M[2], M[3]);
        CHECK_VEC("N_VInv", 3);
        N_VAddConst_Serial(L[0], -0.25, L[3]);
        M[0]->ops->nvaddconst(M[0], -0.25, M[3]);
        CHECK_VEC("N_VAddConst", 3);
        CHECK_VAL("N_VDotProd", N_VDotProd_Serial(L[0], L[1]), M[0]->ops->nvdotprod(M[0], M[1]));
        CHECK_VAL("N_VMaxNorm", N_VMaxNorm_Serial(L[0]), M[0]->ops->nvmaxnorm(M[0]));
        CHECK_VAL("N_VMin", N_VMin_Serial(L[0]), M[0]->ops->nvmin(M[0]));
        CHECK_VAL("N_VWrmsNorm", N_VWrmsNorm_Serial(L[0], L[2]), M[0]->ops->nvwrmsnorm(M[0], M[2]));
        CHECK_VAL("N_VWSqrSumLocal", N_VWSqrSumLocal_Serial(L[0], L[2]), M[0]->ops->nvwsqrsumlocal(M[0], M[2]));
        /* the mask: the sign of y */
        CHECK_VAL("N_VWrmsNormMask", N_VWrmsNormMask_Serial(L[0], L[2], L[1]),
                  M[0]->ops->nvwrmsnormmask(M[0], M[2], M[1]));
        CHECK_VAL("N_VWSqrSumMaskLocal", N_VWSqrSumMaskLocal_Serial(L[0], L[2], L[1]),
                  M[0]->ops->nvwsqrsummasklocal(M[0], M[2], M[1]));
        /* the zero vector: WrmsNorm's sqrt guard */
        N_VConst_Serial(0.0, L[3]);
        M[0]->ops->nvconst(0.0, M[3]);
        CHECK_VAL("N_VWrmsNorm(0)", N_VWrmsNorm_Serial(L[3], L[2]), M[0]->ops->nvwrmsnorm(M[3], M[2]));
#undef CHECK_VEC
#undef CHECK_VAL
    }
    if (bad)
        st = hw_errorf(err, nerr, HW_ERR_NUMERIC, "check_vector_ops: %d results differ from the library's; "
                       "first: %s", bad, what);
out:
    for (int k = 0; k < 4; k++) {
        if (L[k])
            N_VDestroy(L[k]);
        if (M[k])
            N_VDestroy(M[k]);
    }
    SUNContext_Free(&ctx);
    return st;
}

/* The driver's own serial vector kernels (core/sim_vec.c, installed in every vector CVODE uses)
 * against SUNDIALS' library kernels, bit for bit: every case of N_VLinearSum / N_VScale, with z
 * aliased, on lengths that are and are not multiples of a SIMD width, for each set of kernels this
 * build has (the baseline one and, on x86-64 with an AVX2 processor, the AVX2 one, which is what
 * the walk uses there).  Any kernel that rounds differently (e.g. a·x + a·y for a·(x + y), a
 * reassociated sum or a fused multiply-add) makes it return HW_ERR_NUMERIC, so the test fails;
 * exactness of the walk rests on this. */
static void test_vector_ops_match_library(void **state)
{
    (void)state;
    char err[256] = "";
    const int lengths[] = {1, 2, 3, 5, 7, 8, 9, 50, 257};
    int sets = 0;
    for (int set = HW_SIM_VEC_BASE; set <= HW_SIM_VEC_AVX2; set++) {
        for (size_t k = 0; k < sizeof lengths / sizeof lengths[0]; k++) {
            int st = check_vector_ops(lengths[k], 12345u + (unsigned)k, set, err, sizeof err);
            if (st == HW_ERR_INVALID && set != HW_SIM_VEC_BASE) {
                print_message("kernel set %d: not on this build or processor, not tested\n", set);
                break;
            }
            if (st != 0)
                fail_msg("set %d, n = %d: %s", set, lengths[k], err);
            sets |= k == 0 ? 1 << set : 0;
        }
    }
    assert_true(sets & 1 << HW_SIM_VEC_BASE);
    /* bad input: a clear message, a nonzero status */
    err[0] = '\0';
    assert_int_equal(check_vector_ops(0, 1u, HW_SIM_VEC_BASE, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "n = 0"));
    err[0] = '\0';
    assert_int_equal(check_vector_ops(3, 1u, 99, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "kernel set 99"));
}

/* The two sets are different functions (the AVX2 test above compares another build of the kernels,
 * not the baseline one again), and hw_sim_vec_install picks the AVX2 set wherever it installs. */
static void test_vector_sets_differ(void **state)
{
    (void)state;
    SUNContext ctx = NULL;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    N_Vector a = N_VNew_Serial(4, ctx), b = N_VNew_Serial(4, ctx), c = N_VNew_Serial(4, ctx);
    assert_non_null(a);
    assert_non_null(b);
    assert_non_null(c);
    assert_int_equal(hw_sim_vec_install_set(a, HW_SIM_VEC_BASE), 0);
    hw_sim_vec_install(c);
    if (hw_sim_vec_install_set(b, HW_SIM_VEC_AVX2) == 0) {
        assert_true(a->ops->nvlinearsum != b->ops->nvlinearsum);
        assert_true(a->ops->nvscale != b->ops->nvscale);
        assert_true(c->ops->nvlinearsum == b->ops->nvlinearsum);
    } else {
        print_message("kernel set AVX2: not on this build or processor\n");
        assert_true(c->ops->nvlinearsum == a->ops->nvlinearsum);
    }
    N_VDestroy(a);
    N_VDestroy(b);
    N_VDestroy(c);
    SUNContext_Free(&ctx);
}

/* ---- dense LU and matrix operations ---------------------------------------------------------------- */

/* The dense LU (set-up and solve) and the dense matrix's zero / copy / scale-add-identity / clone
 * against the library's, bit for bit, on 12 random n×n matrices (1..512) from `seed` (exact zeros,
 * pivoting, one singular matrix that both must refuse alike).  Returns 0, HW_ERR_NUMERIC with the
 * first difference in err, or another negative status. */
static int check_dense_ops(int n, unsigned seed, char *err, size_t nerr)
{
    if (n < 1 || n > 512)
        return hw_errorf(err, nerr, HW_ERR_INVALID, "check_dense_ops: n = %d, expected 1..512", n);
    SUNContext ctx = NULL;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return hw_errorf(err, nerr, HW_ERR_SOLVER, "check_dense_ops: SUNContext_Create failed");
    /* L*: library objects (reference), M*: with our operations */
    SUNMatrix LA = SUNDenseMatrix(n, n, ctx), MA = SUNDenseMatrix(n, n, ctx), LB = NULL, MB = NULL;
    N_Vector Lx = N_VNew_Serial(n, ctx), Mx = N_VNew_Serial(n, ctx), bv = N_VNew_Serial(n, ctx);
    SUNLinearSolver LS = NULL, MS = NULL;
    int st = 0;
    if (LA && MA && Lx && Mx && bv) {
        LS = SUNLinSol_Dense(Lx, LA, ctx);
        MS = SUNLinSol_Dense(Mx, MA, ctx);
    }
    if (!LS || !MS) {
        st = hw_errorf(err, nerr, HW_ERR_NOMEM, "check_dense_ops: out of memory");
        goto out;
    }
    hw_sim_dense_install(MS, MA);
    hw_sim_vec_install(Mx);
    LB = SUNMatClone(LA);
    MB = SUNMatClone(MA); /* our clone operation: our operations on the clone too */
    if (!LB || !MB || MB->ops->copy != MA->ops->copy || MB->ops->copy == LA->ops->copy) {
        st = hw_errorf(err, nerr, HW_ERR_NOMEM, "check_dense_ops: clone failed or lost the operations");
        goto out;
    }
    const size_t nn = (size_t)n * (size_t)n;
    unsigned s = seed ? seed : 1u;
    for (int trial = 0; trial < 12 && st == 0; trial++) {
        double *la = SM_DATA_D(LA), *ma = SM_DATA_D(MA), *b = NV_DATA_S(bv);
        for (size_t q = 0; q < nn; q++) {
            double v = (double)hwt_lcg(&s) / 8388608.0 - 1.0;
            if (hwt_lcg(&s) % 7u == 0)
                v = 0.0; /* exact zeros: the a_kj = 0 skips */
            la[q] = ma[q] = v;
        }
        for (int i = 0; i < n; i++)
            b[i] = (double)hwt_lcg(&s) / 8388608.0 - 1.0;
        const char *what = NULL;
        /* matrix operations: copy out, scale-add-identity, copy back, zero */
        SUNMatCopy(LA, LB);
        SUNMatCopy(MA, MB);
        SUNMatScaleAddI(-0.37 * (trial + 1), LB);
        SUNMatScaleAddI(-0.37 * (trial + 1), MB);
        if (memcmp(SM_DATA_D(LB), SM_DATA_D(MB), nn * sizeof(double)) != 0)
            what = "SUNMatCopy + SUNMatScaleAddI";
        SUNMatCopy(LB, LA);
        SUNMatCopy(MB, MA);
        if (!what && memcmp(la, ma, nn * sizeof(double)) != 0)
            what = "SUNMatCopy";
        if (trial == 11 && n > 1) /* a singular matrix: a zero column */
            for (int i = 0; i < n; i++)
                la[(size_t)(n / 2) * n + i] = ma[(size_t)(n / 2) * n + i] = 0.0;
        int rl = SUNLinSolSetup(LS, LA), rm = SUNLinSolSetup(MS, MA);
        if (!what && (rl != rm || SUNLinSolLastFlag(LS) != SUNLinSolLastFlag(MS)))
            what = "the set-up's return value";
        if (!what && memcmp(la, ma, nn * sizeof(double)) != 0)
            what = "the LU factors";
        if (!what && rl == 0) {
            SUNLinSolSolve(LS, LA, Lx, bv, 0.0);
            SUNLinSolSolve(MS, MA, Mx, bv, 0.0);
            if (memcmp(NV_DATA_S(Lx), NV_DATA_S(Mx), (size_t)n * sizeof(double)) != 0)
                what = "the solve";
        }
        if (!what && trial == 11 && n > 1 && rl == 0)
            what = "the singular matrix (not refused)";
        SUNMatZero(LB);
        SUNMatZero(MB);
        if (!what && memcmp(SM_DATA_D(LB), SM_DATA_D(MB), nn * sizeof(double)) != 0)
            what = "SUNMatZero";
        if (what)
            st = hw_errorf(err, nerr, HW_ERR_NUMERIC, "check_dense_ops: n = %d, trial %d: %s differs from "
                           "the library's", n, trial, what);
    }
out:
    if (LS)
        SUNLinSolFree(LS);
    if (MS)
        SUNLinSolFree(MS);
    if (LA)
        SUNMatDestroy(LA);
    if (MA)
        SUNMatDestroy(MA);
    if (LB)
        SUNMatDestroy(LB);
    if (MB)
        SUNMatDestroy(MB);
    if (Lx)
        N_VDestroy(Lx);
    if (Mx)
        N_VDestroy(Mx);
    if (bv)
        N_VDestroy(bv);
    SUNContext_Free(&ctx);
    return st;
}

/* The dense path's LU and matrix operations (core/sim_dense.c's copies of SUNDIALS' algorithms)
 * against the library's, bit for bit (check_dense_ops); a different operation order (e.g.
 * a·(1/p) for a/p in the solve, or a row-wise update) would fail it. */
static void test_dense_ops_match_library(void **state)
{
    (void)state;
    char err[256] = "";
    const int sizes[] = {1, 2, 5, 48, 130};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int st = check_dense_ops(sizes[k], 4242u + (unsigned)k, err, sizeof err);
        if (st != 0)
            fail_msg("%s", err);
    }
    err[0] = '\0';
    assert_int_equal(check_dense_ops(0, 1u, err, sizeof err), HW_ERR_INVALID);
    assert_non_null(strstr(err, "n = 0"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vector_ops_match_library),
        cmocka_unit_test(test_vector_sets_differ),
        cmocka_unit_test(test_dense_ops_match_library),
    };
    return cmocka_run_group_tests_name("sim_kernels", tests, NULL, NULL);
}
