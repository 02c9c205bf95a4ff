/* hillwalk — what built this program and what it runs on, for reproducibility stamps
 * (summary.json "build", `hillwalk --version`, `hillwalk verify`).
 *
 * The version, git revision, compiler flags are compiled in by the Makefile (HW_VERSION, HW_GIT_REV,
 * HW_BUILD_CFLAGS; "unknown" when built without them, e.g. from a tarball without .git); the compiler
 * is the one's own __VERSION__; the SUNDIALS and SuiteSparse versions are the headers' the integrator
 * was compiled against (core/sim.c); the CPU model is read from /proc/cpuinfo when asked. */
#ifndef HW_CORE_BUILD_H
#define HW_CORE_BUILD_H

#include <stddef.h>

typedef struct hw_build_info {
    const char *version;     /* hillwalk's version, e.g. "0.4.0" */
    const char *git_rev;     /* "abc123def456" or "abc123def456-dirty" or "unknown" */
    const char *compiler;    /* e.g. "gcc 12.2.0" */
    const char *cflags;      /* the CFLAGS the Makefile compiled with */
    const char *sundials;    /* e.g. "6.4.1" */
    const char *suitesparse; /* e.g. "5.12.0 (KLU 1.3.9)" */
    char cpu[128];           /* /proc/cpuinfo "model name" (or "unknown") */
    char os[256];            /* uname: system, release, machine */
} hw_build_info;

/* Fill *b (no allocation; the strings are static or in *b). */
void hw_build_info_get(hw_build_info *b);

#endif
