/* hillwalk — the outputs of a passive-dynamics run (`hillwalk passive`) written for people: q.csv
 * (generalised coordinates, rates and energies at every output time), summary.json (energy balance,
 * final posture, integrator statistics) and a printed summary. */
#ifndef HW_REPORT_PASSIVE_OUT_H
#define HW_REPORT_PASSIVE_OUT_H

#include <stdio.h>

#include "core/sim.h"
#include "model/passive.h"

/* q.csv as the run goes: the caller opens f, writes the header, and passes hw_passive_log_output
 * with the log as user data to hw_sim_set_output.  The log also keeps the energy balance. */
typedef struct hw_passive_log {
    FILE *f;
    hw_passive *pm;
    double e0, e_prev, max_rise, e_last; /* J: first, previous and last energy; largest rise */
    long rows;
    int io_error;                        /* 1: a row could not be written (the run stopped) */
} hw_passive_log;

/* The header line: t_s, every coordinate and rate with its unit, the energies. */
void hw_passive_csv_header(FILE *f, const hw_passive *pm);
/* Output callback (core/sim.h): one row at t; returns 1 (stop) on a write error. */
int hw_passive_log_output(double t, const double *y, void *user);

/* What summary.json reports besides the model and the run. */
typedef struct hw_passive_run {
    const char *model;  /* model file */
    const char *solver; /* "klu" or "dense" */
    double duration;    /* s asked for */
    int outcome;        /* hw_sim_run's result */
} hw_passive_run;

/* The name summary.json and the printed summary use for an outcome of hw_sim_run. */
const char *hw_passive_outcome_name(int outcome);
/* Write path (summary.json) for the finished run sim of pm: 0, or HW_ERR_IO with the path in err.
 * The final energies, centre of mass, posture and clinical angles come from hw_sim_state(sim). */
int hw_passive_write_summary(const char *path, const hw_passive_run *run, hw_passive *pm,
                             const hw_sim *sim, const hw_sim_config *cfg, const hw_passive_log *log,
                             char *err, size_t n);
/* Three lines: outcome and cost, energy balance and final state, the files written into dir. */
void hw_passive_print_summary(FILE *f, const hw_passive_run *run, hw_passive *pm, const hw_sim *sim,
                              const hw_passive_log *log, const char *dir);

#endif
