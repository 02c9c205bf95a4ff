/* nsga2 internal: the run object shared by run.c and checkpoint.c. */
#ifndef HW_NSGA2_INTERNAL_H
#define HW_NSGA2_INTERNAL_H

#include "nsga2/nsga2.h"

#define HW_NSGA2_NKIND 6

struct hw_nsga2 {
    hw_nsga2_config cfg;
    hw_nsga2_problem prob;
    double *lower, *upper;   /* (nvar) owned copies of the bounds */
    hw_nsga2_rng rng;
    hw_nsga2_rand rand;      /* uniform draws from rng */
    hw_nsga2_pop arena[2];   /* (2N each) owners of the rows: arena[cur] holds the population in
                              * rows 0..N-1 and its offspring in N..2N-1, so the two together are the
                              * 2N rows survival ranks without a copy; the survivors go to the other
                              * arena's first half, which becomes arena[cur] */
    int cur;
    hw_nsga2_pop pop;        /* current population (N): a view of arena[cur]'s first half */
    hw_nsga2_pop off;        /* offspring (N): a view of its second half */
    int *parents;            /* (N) */
    int *idx;                /* (2N) front members / order workspace */
    double *best;            /* (nobj) progress: best feasible value per objective */
    int generation;          /* -1 before the initial population */
    long evals, failures;
    long fail_kind[HW_NSGA2_NKIND];
    int stop;                /* on_generation asked to stop */
    double ckpt_time;        /* CLOCK_MONOTONIC seconds of the last checkpoint write (of the start
                              * before the first; 0 after a resume: the next generation writes) */
    int ck_generations;      /* the budget of the checkpoint loaded when it was smaller than the */
    long ck_max_evals;       /* run's (an extension), else -1 */
    int ck_generation;       /* the generation that checkpoint had reached */
    char hash_alt[24];       /* cfg.identity.hash_alt as the hash entry writes it ("" = none) */
    int nid;                 /* identity entries (checkpoint.c) */
    char **id_key, **id_val; /* (nid) owned copies */
};

/* C99 %a of v exactly as glibc's printf writes it, into out (HW_NSGA2_HEX_MAX bytes, no NUL);
 * returns the length (checkpoint.c). */
#define HW_NSGA2_HEX_MAX 24
int hw_nsga2_fmt_hex(char *out, double v);

/* hw_nsga2_front_indices of a run's own population, from the ranks its survival gave it (the same
 * indices without sorting again; indicators.c). */
int hw_nsga2_front_indices_ranked(const hw_nsga2_pop *pop, int **idx);

/* Build the run's identity from cfg.identity and its own settings (checkpoint.c); free it. */
int hw_nsga2_identity_build(hw_nsga2 *r, char *err, size_t errn);
void hw_nsga2_identity_free(hw_nsga2 *r);
/* 1 for the identity entries of the budget ("generations", "max_evals"), which the load compares
 * by its own rule. */
int hw_nsga2_is_budget_key(const char *key);
/* Compare the run's identity (but the budget) with the n entries key/val read from a checkpoint: the number of
 * entries that differ (or are missing on one side), each described in msg ("; "-separated). */
int hw_nsga2_identity_compare(const hw_nsga2 *r, int n, char *const *key, char *const *val, char *msg,
                              size_t msgn);

#endif
