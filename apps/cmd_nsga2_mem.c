/* hw_cmd_nsga2_memory (apps/cmds.h): the process memory settings `hillwalk nsga2` makes first, also
 * made by bench/bench_nsga2_cmd before the algorithm it compares the command with. */
#define _DEFAULT_SOURCE /* madvise(MADV_POPULATE_WRITE) where available */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "apps/cmds.h"

/* The stack the command's frames reach below hw_cmd_nsga2_memory (path buffers, stdio's and the
 * hashing buffers: about 80 KiB) and the heap its own buffers take (stdio's, the reference front,
 * the checkpoint's, the rows and figures being built), made present in one call each. */
#define STACK_TOUCH (96 << 10)
#define HEAP_MARGIN (256 << 10)

/* [p, p + n) rounded inwards to whole pages, made present and writable at once (best effort). */
static void populate(void *p, size_t n)
{
#if defined(MADV_POPULATE_WRITE)
    const long pg = sysconf(_SC_PAGESIZE);
    if (pg <= 0)
        return;
    const uintptr_t a = ((uintptr_t)p + (uintptr_t)pg - 1) / (uintptr_t)pg * (uintptr_t)pg;
    const uintptr_t b = ((uintptr_t)p + n) / (uintptr_t)pg * (uintptr_t)pg;
    if (b > a)
        (void)madvise((void *)a, b - a, MADV_POPULATE_WRITE);
#else
    (void)p;
    (void)n;
#endif
}

void hw_cmd_nsga2_memory(void)
{
#if defined(__GLIBC__)
    (void)mallopt(M_MMAP_THRESHOLD, 256 << 20);
    (void)mallopt(M_TRIM_THRESHOLD, 256 << 20);
    /* the margin stays at the heap's top once freed (the trim threshold), present */
    void *m = malloc(HEAP_MARGIN);
    if (m != NULL) {
        populate(m, HEAP_MARGIN);
        free(m);
    }
#endif
    /* the stack around this frame (the caller's frame above it is not all touched yet), inside the
     * stack mapping a process starts with (128 KiB and more on Linux); a part outside it is left
     * alone */
    char here;
    const uintptr_t sp = (uintptr_t)&here;
    if (sp > STACK_TOUCH)
        populate((void *)(sp - STACK_TOUCH), STACK_TOUCH + (32 << 10));
}
