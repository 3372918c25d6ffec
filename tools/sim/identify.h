/* SPDX-License-Identifier: MIT */
/*
 * identify.h - tire-sim identify: the core's online soil identification
 * (core/tire_soil_id.h) over a measured scenario, one identifier per wheel,
 * at the bus's input cycle (docs/identification.md).
 */
#ifndef IDENTIFY_H
#define IDENTIFY_H

#include "tire.h"

typedef struct {
    const char *scenario;   /* a scenario CSV, optionally with the sinkage_m column ('-': stdin) */
    const char *soil_name;  /* the initial guess's preset, for the messages */
    tire_soil_t initial;    /* the initial guess (--soil, --soil-set) */
    tire_wheel_t wheel;     /* the tyre's (--tire) */
} identify_options_t;

/* Runs the identification; progress per wheel on stderr, the result on
 * stdout, its last line the identified soil as --soil-set words. Returns
 * the exit status: 0 done (whatever the confidence), 1 a bad scenario (one
 * without any measured torque among them). */
int identify_run(const identify_options_t *o);

#endif /* IDENTIFY_H */
