/* hillwalk CLI — the hand-over to hillwalk-dds (apps/nodds/handover.h), and `fit` through it.
 *
 * `hillwalk fit` needs NLopt, which study/clamped_fit.c loads with dlopen: in a statically linked
 * program dlopen loads a second C library beside the program's own, which works only with the very
 * glibc version it was linked with (the linker warns), so in build/hillwalk the command is this
 * definition of hw_cmd_fit, which runs the fit in hillwalk-dds with the same arguments.  `hillwalk verify` calls it too (its fit case, in a child process), and
 * the program then links neither cmd_fit.c nor the fit's NLopt loader. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apps/cmds.h"
#include "apps/nodds/handover.h"

int hw_handover(const char *what, const char *lib, char **argv)
{
    char path[4200];
    ssize_t len = readlink("/proc/self/exe", path, sizeof path - 16);
    if (len <= 0) {
        fprintf(stderr, "hillwalk: %s needs %s, in hillwalk-dds: cannot find this program's folder (%s)\n", what,
                lib, strerror(errno));
        return 1;
    }
    path[len] = '\0';
    char *slash = strrchr(path, '/');
    snprintf(slash ? slash + 1 : path, 16, "hillwalk-dds");
    fflush(NULL);
    execv(path, argv);
    fprintf(stderr, "hillwalk: %s needs %s, in hillwalk-dds (built and installed beside this program): %s: %s\n",
            what, lib, path, strerror(errno));
    return 1;
}

int hw_cmd_fit(int argc, char **argv)
{
    if (argc < 1 || argc > INT_MAX - 2)
        return 1;
    char **a = malloc(sizeof *a * ((size_t)argc + 2));
    if (a == NULL) {
        fprintf(stderr, "hillwalk fit: out of memory\n");
        return 1;
    }
    a[0] = "hillwalk";
    memcpy(a + 1, argv, sizeof *a * (size_t)argc); /* argv[0] is "fit" */
    a[argc + 1] = NULL;
    int st = hw_handover("fit", "NLopt", a);
    free(a);
    return st;
}
