/* hillwalk — report.html of a run folder: its summary.json as tables, its figures and links to its
 * data files. */
#ifndef HW_REPORT_REPORT_H
#define HW_REPORT_REPORT_H

#include <stddef.h>

#include "core/hw.h"

/* Build dir/report.html: dir/summary.json (if present) as tables (nested objects flattened to
 * "a.b" keys; arrays of numbers on one line), every *.svg of the folder embedded as <img> (sorted
 * by name), and links to every *.csv, *.sto, *.mot, *.json and *.txt file.  Static HTML, no
 * scripts.  Returns 0, HW_ERR_IO (no such folder, unwritable), HW_ERR_PARSE (summary.json
 * malformed: "summary.json:line: ..."), HW_ERR_INVALID (neither summary.json nor an SVG: not a run
 * folder; nothing is written).  *nsvg (may be NULL) gets the number of figures listed. */
int hw_report_build(const char *dir, int *nsvg, char *err, size_t n);

/* As hw_report_build, with another run folder `beside` (NULL: none) shown beside this one: its
 * headline.csv model values as a column named beside_name (NULL: the folder's path) in the headline
 * table, and a link to its report.html.  HW_ERR_IO if `beside` is not a folder, HW_ERR_PARSE if its
 * headline.csv is malformed. */
int hw_report_build_beside(const char *dir, const char *beside, const char *beside_name, int *nsvg,
                           char *err, size_t n);

#endif
