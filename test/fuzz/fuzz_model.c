/* libFuzzer harness: the walker's model loader (core/doc.c YAML, model/sections.c includes, every
 * section loader, model/walker_params.c checks).  Each input is written as model.yaml into a
 * temporary folder that also holds copies of the shipped gh2010.yaml, skeleton7.yaml and
 * gh2010_muscles.yaml, so inputs may include them or derive from gh2010.yaml (base:, model/derive.c),
 * and include or derive from themselves (cycles).  Built and run by `make fuzz`; any crash, leak,
 * sanitizer report or timeout is a bug.  The loader must refuse bad input with a message, never
 * crash: its status is not checked here, only that the message is terminal-safe text. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/walker.h"

static char dir[64];
static char path[128];

static int copy(const char *from, const char *name)
{
    FILE *in = fopen(from, "rb");
    if (!in)
        return -1;
    char to[128];
    snprintf(to, sizeof to, "%s/%s", dir, name);
    FILE *out = fopen(to, "wb");
    char buf[8192];
    size_t k;
    while (out && (k = fread(buf, 1, sizeof buf, in)) > 0)
        fwrite(buf, 1, k, out);
    fclose(in);
    if (out)
        fclose(out);
    return out ? 0 : -1;
}

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(dir, sizeof dir, "/tmp/hw_fuzz_model_XXXXXX");
    if (!mkdtemp(dir))
        abort();
    /* make fuzz runs from build-fuzz/: the shipped models are one folder up */
    const char *models = getenv("HW_FUZZ_MODELS") ? getenv("HW_FUZZ_MODELS") : "../data/models";
    char src[512];
    snprintf(src, sizeof src, "%s/skeleton7.yaml", models);
    if (copy(src, "skeleton7.yaml"))
        abort();
    snprintf(src, sizeof src, "%s/gh2010_muscles.yaml", models);
    if (copy(src, "gh2010_muscles.yaml"))
        abort();
    snprintf(src, sizeof src, "%s/gh2010.yaml", models);
    if (copy(src, "gh2010.yaml"))
        abort();
    snprintf(path, sizeof path, "%s/model.yaml", dir);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        abort();
    fwrite(data, 1, size, f);
    fclose(f);
    static hw_walker_model m;
    char err[1024];
    err[0] = '\0';
    (void)hw_walker_model_load(&m, path, NULL, err, sizeof err);
    for (const unsigned char *p = (const unsigned char *)err; *p; p++)
        if ((*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f)
            abort(); /* a control byte would reach the terminal */
    return 0;
}
