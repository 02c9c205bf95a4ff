/* hillwalk — build and machine identity (see core/build.h). */
#include "core/build.h"

#include <stdio.h>
#include <string.h>
#include <sys/utsname.h>

#include "core/sim.h"

#ifndef HW_VERSION
#define HW_VERSION "unknown"
#endif
#ifndef HW_GIT_REV
#define HW_GIT_REV "unknown"
#endif
#ifndef HW_BUILD_CFLAGS
#define HW_BUILD_CFLAGS "unknown"
#endif

#if defined(__clang__)
#define HW_COMPILER "clang " __clang_version__
#elif defined(__GNUC__)
#define HW_COMPILER "gcc " __VERSION__
#else
#define HW_COMPILER "unknown C compiler"
#endif

static void cpu_model(char *out, size_t n)
{
    snprintf(out, n, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        /* x86: "model name"; arm64: no model name, "CPU part" is the closest */
        if (strncmp(line, "model name", 10) == 0 || strncmp(line, "Model", 5) == 0) {
            const char *c = strchr(line, ':');
            if (!c)
                continue;
            c++;
            while (*c == ' ' || *c == '\t')
                c++;
            snprintf(out, n, "%s", c);
            out[strcspn(out, "\n")] = '\0';
            break;
        }
    }
    fclose(f);
}

void hw_build_info_get(hw_build_info *b)
{
    memset(b, 0, sizeof *b);
    b->version = HW_VERSION;
    b->git_rev = HW_GIT_REV;
    b->compiler = HW_COMPILER;
    b->cflags = HW_BUILD_CFLAGS;
    b->sundials = hw_sim_sundials_version();
    b->suitesparse = hw_sim_suitesparse_version();
    cpu_model(b->cpu, sizeof b->cpu);
    struct utsname u;
    if (uname(&u) == 0)
        snprintf(b->os, sizeof b->os, "%s %s %s", u.sysname, u.release, u.machine);
    else
        snprintf(b->os, sizeof b->os, "unknown");
}
