/* hillwalk CLI — progress of a long command: on a terminal one line that updates in place (at most
 * ten times a second), with --progress on any stream one line per update (for logs), otherwise
 * nothing; the command's one-line summary is printed by the command itself, always. */
#ifndef HW_APPS_PROGRESS_H
#define HW_APPS_PROGRESS_H

#include <stdio.h>

typedef enum hw_cli_progress_mode {
    HW_PROGRESS_AUTO = 0,  /* updating line when the stream is a terminal, else nothing */
    HW_PROGRESS_LINES = 1, /* --progress: one line per update (a terminal still gets the updating line) */
    HW_PROGRESS_OFF = 2    /* --quiet */
} hw_cli_progress_mode;

typedef struct hw_cli_progress {
    FILE *f;
    int tty, lines, shown; /* shown: an updating line is on the screen */
    double last;           /* monotonic time of the last update on the terminal, s */
} hw_cli_progress;

void hw_cli_progress_init(hw_cli_progress *p, FILE *f, hw_cli_progress_mode mode);
/* One update ("gen 12/250, evals 1200, ..."); force = 1 draws it even within 0.1 s of the last. */
void hw_cli_progress_update(hw_cli_progress *p, int force, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Clear the updating line (before the summary or a message is printed). */
void hw_cli_progress_clear(hw_cli_progress *p);

#endif
