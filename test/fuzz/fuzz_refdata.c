/* libFuzzer harness: the reference-data parser (gait/refdata.c hw_refdata_parse: the
 * hillwalk-refdata CSV with its #! directives, units, columns and SD columns).  Built and run by
 * `make fuzz`; any crash, leak, sanitizer report or timeout is a bug; a refused input's message
 * must be terminal-safe text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "gait/refdata.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    static hw_refdata r;
    char err[1024];
    err[0] = '\0';
    (void)hw_refdata_parse(&r, text, "fuzz.csv", err, sizeof err);
    for (const unsigned char *p = (const unsigned char *)err; *p; p++)
        if ((*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f)
            abort();
    free(text);
    return 0;
}
