/* SPDX-License-Identifier: MIT */
/*
 * can_options.h - the command-line options that describe a node's CAN
 * configuration, parsed one way for every program that has them (tirenode,
 * tireplay, tire-candecode, tire-dbc): --ids, --sa, --priority, --base-id,
 * --vehicle-sa, --name. A bad value prints "PROG: OPT: what" and exits 2.
 */
#ifndef CAN_OPTIONS_H
#define CAN_OPTIONS_H

#include <stdbool.h>
#include <stdio.h>

#include "tire_can.h"
#include "tire_j1939.h"
#include "tire_node.h"

#define CAN_OPTIONS_VEHICLE_SA 0x27U /* the vehicle controller of the tests and the DBC */

typedef struct {
    tire_can_ids_t ids;           /* --ids, --sa, --priority, --base-id */
    tire_j1939_name_t name;       /* --name */
    unsigned vehicle_sa_count;    /* --vehicle-sa; 0: any */
    uint8_t vehicle_sa[TIRE_NODE_VEHICLE_SAS_MAX];
} can_options_t;

/* The node's defaults (tire_can_ids_default, tire_j1939_name_default, any vehicle SA). */
void can_options_default(can_options_t *o);

/* True when opt is one of the options in `accepted` (a NULL-terminated list
 * of the names this program takes) and was parsed from val into o. */
bool can_option(const char *prog, const char *const *accepted, const char *opt, const char *val, can_options_t *o);

/* A whole number (decimal or 0x hex) in 0 .. max, or "PROG: OPT: 'TEXT' is
 * not a number in 0 .. MAX" and exit 2. */
unsigned long can_option_uint(const char *prog, const char *opt, const char *text, unsigned long max);

/* Prints the help lines of the options in `accepted`. */
void can_options_help(FILE *f, const char *const *accepted);

#endif /* CAN_OPTIONS_H */
