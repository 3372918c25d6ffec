/* SPDX-License-Identifier: MIT */
/*
 * can_options.h - the command-line options that describe a node's CAN
 * configuration, parsed one way for every program that has them (tirenode,
 * tireplay, tire-candecode, tire-dbc): --ids, --sa, --priority, --base-id,
 * --vehicle-sa, --name. A bad value prints "PROG: OPT: what" and exits 2.
 * A program lists the ones it takes in its cli option table (CAN_OPTION_*)
 * and its help (CAN_HELP_*), and hands what cli_next_option returns for them
 * to can_option.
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

/* True when name (a long option name without "--") is one of the CAN
 * options; then val was parsed into o. */
bool can_option(const char *prog, const char *name, const char *val, can_options_t *o);

/* A whole number (decimal or 0x hex) in 0 .. max, or "PROG: OPT: 'TEXT' is
 * not a number in 0 .. MAX" and exit 2. */
unsigned long can_option_uint(const char *prog, const char *opt, const char *text, unsigned long max);

/* Entries of a program's cli_option_t table (cli.h). */
#define CAN_OPTION_IDS {"ids", true}
#define CAN_OPTION_SA {"sa", true}
#define CAN_OPTION_PRIORITY {"priority", true}
#define CAN_OPTION_BASE_ID {"base-id", true}
#define CAN_OPTION_VEHICLE_SA {"vehicle-sa", true}
#define CAN_OPTION_NAME {"name", true}

/* Their help lines, for the node's own configuration. */
#define CAN_HELP_IDS "  --ids j1939|11bit   identifier scheme (default j1939)\n"
#define CAN_HELP_SA "  --sa N              J1939 source address, 0 .. 253 (default 0x8A, the node's preferred address)\n"
#define CAN_HELP_PRIORITY "  --priority N        J1939 priority 0 .. 7 (default 6)\n"
#define CAN_HELP_BASE_ID "  --base-id N         11-bit scheme: first identifier, 0 .. 0x7C0 (default 0x300)\n"
#define CAN_HELP_VEHICLE_SA "  --vehicle-sa N,...  inputs only from these source addresses (default: any)\n"
#define CAN_HELP_NAME                                                                                   \
    "  --name K=V,...      J1939 NAME fields: identity, manufacturer, function, function-instance,\n"   \
    "                      ecu-instance, vehicle-system, vehicle-system-instance, industry-group\n"     \
    "                      (default 2), aac (arbitrary-address capable, default 1); others 0\n"

#endif /* CAN_OPTIONS_H */
