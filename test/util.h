/* hillwalk — helpers shared by the test programs: running the CLI, temporary folders, small files.
 *
 * test/util_*.c are linked into every test binary (Makefile).  Nothing here uses cmocka: every
 * function returns a status (or NULL) and the test asserts on it, so a helper never hides which
 * check failed.  No global state.  All paths are relative to the working directory (the repo root
 * under `make test`). */
#ifndef HW_TEST_UTIL_H
#define HW_TEST_UTIL_H

#include <stddef.h>

/* The hillwalk binary under test: $HILLWALK, or "build/hillwalk" when unset. */
const char *hwt_hillwalk(void);

/* Run `hillwalk <args>` through the shell with stderr merged into stdout; the first n−1 bytes of the
 * output go to out (NUL-terminated; the rest is read and dropped so the child never blocks).  Returns
 * the exit status, or −1 if the command could not be started or did not exit normally (a signal). */
int hwt_run(const char *args, char *out, size_t n);
/* Start `hillwalk args...` (args NULL-terminated, at most 38) in a child process with stdout and
 * stderr to the file log (created); returns the child's pid (or -1), without waiting. */
int hwt_spawn_logged(const char *log, const char *const *args);
/* Generation number recorded in the checkpoint file at path (its "generation N" line), -1 if the
 * file is absent or has none.  Checkpoints are replaced atomically: a reader never sees half of one. */
int hwt_checkpoint_generation(const char *path);
/* Start `hillwalk args...` (output discarded), wait until dir/checkpoint.txt records generation
 * min_gen or later (polling every nap_ms, at most max_naps times), then SIGKILL it and reap it.
 * Returns the generation of the checkpoint it left, or -1 if it never reached min_gen, exited by
 * itself or was not killed by the signal (the child is killed and reaped in every case). */
int hwt_kill_after_checkpoint(const char *const *args, const char *dir, int min_gen, int nap_ms,
                              int max_naps);

/* Create a fresh folder /tmp/hw_<tag>_XXXXXX (mkdtemp) and write its path to dir[n].  0 or −1. */
int hwt_mkdtemp(char *dir, size_t n, const char *tag);

/* Remove a folder and everything below it (no symlink is followed).  0 or −1. */
int hwt_rmtree(const char *dir);

/* Whole file as a NUL-terminated malloc'd buffer (the caller frees it); *len = bytes read (may be
 * NULL).  NULL if the file cannot be read. */
char *hwt_read_file(const char *path, size_t *len);

/* Write text to path (created or truncated).  0 or −1. */
int hwt_write_file(const char *path, const char *text);

/* Occurrences of needle in the file, and its line count in *lines (may be NULL); −1 if the file
 * cannot be read. */
int hwt_count_in_file(const char *path, const char *needle, int *lines);

struct hw_skeleton;
/* Load data/models/skeleton7.yaml into *s; on failure print the loader's message to stderr and
 * return its (nonzero) status. */
int hwt_load_skeleton7(struct hw_skeleton *s);

struct hw_muscle_set;
/* Load data/models/skeleton7.yaml into *s and data/models/gh2010_muscles.yaml on it into *set; on
 * failure print the loader's message to stderr and return its (nonzero) status. */
int hwt_load_gh2010_muscles(struct hw_skeleton *s, struct hw_muscle_set *set);

struct hw_walker;
struct hw_walker_model;
/* hw_walker_init(w, m) with the unit trace on (w->trace_units), then hw_walker_run; on failure the
 * reason on stderr and its (nonzero) status.  −1 if the trace's length is not the record's. */
int hwt_walker_run_traced(struct hw_walker *w, const struct hw_walker_model *m);

/* Write model file src to path with the entries of its `include: [...]` list made absolute
 * (resolved from src's folder) and the first occurrence of `from` after that list replaced by `to`.
 * 0, or −1 if src cannot be read, an include does not exist, `from` is absent or path cannot be
 * written. */
int hwt_write_model_variant(const char *src, const char *path, const char *from, const char *to);

#endif
