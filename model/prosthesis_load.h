/* hillwalk — the prosthesis controller's parameters from a model or parameter file (YAML through
 * core/doc.h).  Kept out of prosthesis/, which depends on nothing but libm: the controller takes a
 * plain hw_pros_params, and this reader fills one.
 *
 *   params: {fmax: 4000, g_f: 1.2, delay: 0.020, ...}   # any field of hw_pros_params by its name
 *                                                       # (prosthesis/prosthesis.h), SI units;
 *                                                       # the others keep their values
 * Errors "file:line: prosthesis.params.NAME: what is wrong (expected ...)". */
#ifndef HW_MODEL_PROSTHESIS_LOAD_H
#define HW_MODEL_PROSTHESIS_LOAD_H

#include <stddef.h>

#include "core/doc.h"
#include "prosthesis/prosthesis.h"

/* Override *p with the numbers of the mapping `map` (keys = field names), then check the whole
 * set (hw_pros_check).  what names the mapping in messages ("prosthesis.params").  Returns 0 or a
 * negative status with "file:line: ..." in err; *p is then partly changed. */
int hw_pros_params_read(const hw_node *map, const char *what, hw_pros_params *p, char *err, size_t n);

/* A file whose top level holds `params:` (other keys refused): the defaults overridden by it. */
int hw_pros_params_load(const char *path, hw_pros_params *p, char *err, size_t n);

/* "NAME = v: expected (lo, hi] UNIT (meaning)" for hw_pros_check's code bad (1-based). */
void hw_pros_check_message(const hw_pros_params *p, int bad, char *msg, size_t n);

#endif
