/* SPDX-License-Identifier: MIT */
/*
 * scenario.h - the vehicle-mode scenario CSV shared by tire-sim run and the
 * CAN scenario player:
 *   t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm
 * wheel 0-3, times non-decreasing, empty torque = not available, '#'
 * comments, t_s in 0 .. SCENARIO_T_MAX_S, at least one data row. nan/inf
 * are accepted on purpose in the inputs (to exercise the checks down the
 * line), and so are finite inputs beyond the core's ranges (it clamps and
 * flags them) up to SCENARIO_INPUT_MAX in magnitude; a negative pressure is
 * refused. Comma-separated decimal numbers, no BOM, no NUL byte, no hex
 * floats or denormals (csvnum.h). Errors print "PROG: FILE:LINE: what", or
 * "PROG: FILE:LINE:COLUMN: column NAME: what" for a field, and exit with
 * status 1. A measured scenario (tire-sim identify) may carry one more
 * column, sinkage_m, read by scenario_open_measured only.
 */
#ifndef SCENARIO_H
#define SCENARIO_H

#include <stdbool.h>
#include <stdio.h>

#include "tire.h"

#define SCENARIO_WHEELS 4U
#define SCENARIO_T_MAX_S 86400.0 /* one day: later times are taken for garbage */
#define SCENARIO_INPUT_MAX 1e9 /* far beyond every range of the core: a larger input is garbage */

typedef struct {
    double t_s;
    unsigned wheel;
    tire_input_t input;
    double sinkage_m; /* the sinkage column of scenario_open_measured; NaN when absent or empty */
} scenario_row_t;

typedef struct {
    FILE *file;
    const char *name;
    const char *prog;
    unsigned line;
    double last_t;
    unsigned long rows; /* data rows read so far */
    size_t columns;     /* 7, or 8 with the sinkage column */
    char buf[512];
} scenario_reader_t;

extern const char scenario_header[];

/* Opens path ("-": stdin) and checks the header; false (message printed) on failure. */
bool scenario_open(scenario_reader_t *r, const char *path, const char *prog);
/* The same, for a measured scenario: the header may end in ",sinkage_m",
 * the measured sinkage (m, >= 0; empty = not measured). */
bool scenario_open_measured(scenario_reader_t *r, const char *path, const char *prog);
/* Next row; false at the end of the file. */
bool scenario_next(scenario_reader_t *r, scenario_row_t *row);
void scenario_close(scenario_reader_t *r);

#endif
