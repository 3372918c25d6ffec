/* SPDX-License-Identifier: MIT */
/*
 * tirefile.h - the tyre property file (docs/tire-file.md): one tyre's
 * geometry, inertia, linear link, carcass pressure and ratings, as
 * `key = value` lines with `#` comments and the units in the key names.
 * Read by tire-sim, tire-datagen, tire-train and tirenode (--tire FILE).
 */
#ifndef TIREFILE_H
#define TIREFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "tire.h"
#include "tire_q.h"

typedef struct {
    tire_wheel_t wheel;                /* the keys are its field names */
    tire_link_linear_t link;           /* stiffness_*, damping_* */
    tire_real_t carcass_pressure_kpa;  /* p_c of the flexible contact */
    tire_real_t rated_load_n;          /* the load the rating names */
    tire_real_t rated_pressure_kpa;    /* the inflation pressure at that load */
    char name[64];                     /* the file's `name`, or its path's base name */
    char path[256];                    /* where it was read, "" for the built-in Table 1 tyre */
} tirefile_t;

/* The paper's Table 1 tyre (tire_config_default's wheel and
 * tire_link_table1), what every program uses without --tire. */
void tirefile_table1(tirefile_t *t);

/* Reads PATH into *t. An unknown or repeated key, a missing required key, a
 * line that is not `key = value`, a value that is not a decimal number or
 * outside its range: false, with "PROG: PATH:LINE: what" on stderr (LINE 0
 * for a missing key) and *t unchanged. */
bool tirefile_read(const char *prog, const char *path, tirefile_t *t);
/* The same from an open stream, PATH naming it in messages; f stays open. */
bool tirefile_read_stream(const char *prog, const char *path, FILE *f, tirefile_t *t);

/* The tyre in the integer tick's formats (tire_q.h): the wheel rounded to
 * its Q formats, the linear link to whole units. false, with "PROG: PATH:
 * what" on stderr, for a value the formats cannot hold (a stiffness above
 * 8e6, a damping above 1e6, a radius above 2.5 m, ...). */
bool tirefile_to_q(const char *prog, const tirefile_t *t, tire_wheel_q_t *wheel, tire_link_linear_q_t *link);

#endif /* TIREFILE_H */
