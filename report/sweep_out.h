/* hillwalk — the files of a robustness map (study/sweep.h): sweep.csv (one row per walk) and
 * sweep.svg (1-D: time walked and speed against the varied value; a 2-D grid: a cell per walk,
 * completed walks coloured and labelled by speed or COT (hw_sweep.map_cot), falls red to yellow by
 * the time walked; random samples or more axes: the same colours as dots and crosses over the first
 * two axes).  Deterministic: the same map gives byte-identical files. */
#ifndef HW_REPORT_SWEEP_OUT_H
#define HW_REPORT_SWEEP_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "study/sweep.h"

/* CSV header and rows: axis values (named by the axes), outcome, status, time_s, distance_m,
 * speed_m_s, steps, strides, cot, r_angles, r_moments ("nan" where undefined). */
int hw_sweep_write_csv(FILE *out, const hw_sweep *s);
/* The figure of the map as an SVG document. */
int hw_sweep_write_svg(FILE *out, const hw_sweep *s, char *err, size_t n);
/* dir/sweep.csv and dir/sweep.svg; 0 or a negative status with a message naming the file. */
int hw_sweep_write_files(const char *dir, const hw_sweep *s, char *err, size_t n);

#endif
