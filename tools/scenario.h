/*
 * scenario.h - the vehicle-mode scenario CSV shared by tire-sim run and the
 * CAN scenario player:
 *   t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm
 * wheel 0-3, times non-decreasing, empty torque = not available, '#'
 * comments. nan/inf are accepted on purpose (to exercise the checks down
 * the line). Errors print "PROG: FILE:LINE: what" and exit with status 1.
 */
#ifndef SCENARIO_H
#define SCENARIO_H

#include <stdbool.h>
#include <stdio.h>

#include "tire.h"

#define SCENARIO_WHEELS 4U

typedef struct {
    double t_s;
    unsigned wheel;
    tire_input_t input;
} scenario_row_t;

typedef struct {
    FILE *file;
    const char *name;
    const char *prog;
    unsigned line;
    double last_t;
    char buf[512];
} scenario_reader_t;

extern const char scenario_header[];

/* Opens path ("-": stdin) and checks the header; false (message printed) on failure. */
bool scenario_open(scenario_reader_t *r, const char *path, const char *prog);
/* Next row; false at the end of the file. */
bool scenario_next(scenario_reader_t *r, scenario_row_t *row);
void scenario_close(scenario_reader_t *r);

#endif
