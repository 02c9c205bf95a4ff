/* hillwalk CLI — progress line of a long command (see apps/progress.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <time.h>
#include <unistd.h>

#include "apps/progress.h"

static double mono(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void hw_cli_progress_init(hw_cli_progress *p, FILE *f, hw_cli_progress_mode mode)
{
    p->f = f;
    p->tty = mode != HW_PROGRESS_OFF && f && isatty(fileno(f));
    p->lines = mode == HW_PROGRESS_LINES && !p->tty;
    p->shown = 0;
    p->last = -1e300;
}

void hw_cli_progress_update(hw_cli_progress *p, int force, const char *fmt, ...)
{
    if (!p->tty && !p->lines) return;
    if (p->tty) {
        double t = mono();
        if (!force && t - p->last < 0.1) return;
        p->last = t;
        fputc('\r', p->f);
    }
    va_list ap;
    va_start(ap, fmt);
    vfprintf(p->f, fmt, ap);
    va_end(ap);
    fputs(p->tty ? "\033[K" : "\n", p->f); /* erase the rest of a longer previous line */
    p->shown = p->tty;
    fflush(p->f);
}

void hw_cli_progress_clear(hw_cli_progress *p)
{
    if (p->tty && p->shown) {
        fputs("\r\033[K", p->f);
        fflush(p->f);
    }
    p->shown = 0;
}
