/* hillwalk CLI — one function per subcommand, each in apps/cmd_<name>.c.  argv[0] is the subcommand
 * name.  Exit status: 0 success, 1 runtime failure (bad input file, failed run), 2 usage error. */
#ifndef HW_APPS_CMDS_H
#define HW_APPS_CMDS_H

#include <stddef.h>

int hw_cmd_simulate(int argc, char **argv);
int hw_cmd_fit(int argc, char **argv);
int hw_cmd_optimize(int argc, char **argv);
int hw_cmd_nsga2(int argc, char **argv);
/* The process settings hw_cmd_nsga2 makes first: freed memory kept in the heap (glibc's mmap and
 * trim thresholds at 256 MiB, so every generation reuses the pages the first faulted in), a heap
 * margin and the stack its frames reach made present in one madvise each (MADV_POPULATE_WRITE,
 * where the system has it) instead of a page fault per page. */
void hw_cmd_nsga2_memory(void);
int hw_cmd_worker(int argc, char **argv);
int hw_cmd_monitor(int argc, char **argv);
int hw_cmd_energetics(int argc, char **argv);
int hw_cmd_report(int argc, char **argv);
int hw_cmd_passive(int argc, char **argv);
int hw_cmd_sweep(int argc, char **argv);
int hw_cmd_precision(int argc, char **argv);
int hw_cmd_robust(int argc, char **argv);
int hw_cmd_verify(int argc, char **argv);

/* Shared by the subcommands: print "hillwalk <cmd>: <msg>" and a usage hint to stderr; returns 2. */
int hw_cmd_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Whole-string number parsing for option values: 0 and *out set, or -1 (empty, trailing text, out of
 * range for strtod/strtol, non-finite, or outside [lo, hi]); *out is untouched on failure. */
int hw_cmd_parse_double(const char *s, double *out);
int hw_cmd_parse_long(const char *s, long lo, long hi, long *out);
/* The shipped data folder (models, reference data, fronts, participants), for every default path:
 *   1. $HILLWALK_DATA, if set and not empty (the one override; used as given, never searched past);
 *   2. next to the executable: <exe dir>/data, then <exe dir>/../data (build/hillwalk in a checkout);
 *   3. the installed data folder: <exe dir>/../share/hillwalk (make install PREFIX=...), then the
 *      PREFIX compiled in (HW_DATADIR);
 *   4. ./data.
 * The first candidate that holds `rel` wins (rel "" : the first that is a folder).  Writes
 * "<folder>/<rel>" into buf and returns buf; when no candidate holds it, the $HILLWALK_DATA path or
 * the ./data one, so the loader's message names a path. */
const char *hw_data_path(const char *rel, char *buf, size_t n);
/* The output folder of a command: created with its parents if missing, and writable.  0, or 1 with
 * "hillwalk <cmd>: --out '<dir>' names a file, not a folder" (or why it cannot be created or
 * written) on stderr. */
int hw_cmd_out_dir(const char *cmd, const char *dir);
/* `--participant N|all` against the participants file `file` (Table A.1 layout, default
 * DATA/participants.csv): sel[] gets participant N, or every participant of the file for "all"
 * (*nsel of them).  0; 2 with a usage message naming the valid numbers (not an integer, or no such
 * participant in the file); 1 with "file:line: ..." when the file cannot be read. */
struct hw_participant;
int hw_cmd_participants(const char *cmd, const char *usage, const char *arg, const char *file,
                        struct hw_participant *sel, int max, int *nsel);
/* Create a directory and its parents (mkdir -p); 0 or -1 with errno (ENOTDIR when path or one of
 * its parents exists and is not a folder). */
int hw_mkdirs(const char *path);

#endif
