/* SPDX-License-Identifier: MIT */
/*
 * can_options.c - the node's CAN options (can_options.h).
 */
#include "can_options.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void can_options_default(can_options_t *o)
{
    memset(o, 0, sizeof *o);
    tire_can_ids_default(&o->ids);
    tire_j1939_name_default(&o->name);
}

unsigned long can_option_uint(const char *prog, const char *opt, const char *text, unsigned long max)
{
    char *end = NULL;
    errno = 0;
    const unsigned long v = isdigit((unsigned char)text[0]) ? strtoul(text, &end, 0) : 0UL;
    if (end == NULL || end == text || *end != '\0' || errno != 0 || v > max) {
        fprintf(stderr, max > 255UL ? "%s: %s: '%s' is not a number in 0 .. 0x%lX\n" : "%s: %s: '%s' is not a number in 0 .. %lu\n",
                prog, opt, text, max);
        exit(2);
    }
    return v;
}

/* --name KEY=VALUE[,KEY=VALUE...]: the J1939-81 NAME fields. */
static void parse_name(const char *prog, const char *text, tire_j1939_name_t *name)
{
    static const struct {
        const char *key;
        unsigned long max;
    } keys[] = {{"identity", 0x1FFFFFUL}, {"manufacturer", 0x7FFUL}, {"ecu-instance", 7UL},
                {"function-instance", 0x1FUL}, {"function", 0xFFUL}, {"vehicle-system", 0x7FUL},
                {"vehicle-system-instance", 0xFUL}, {"industry-group", 7UL}, {"aac", 1UL}};
    char buf[256];
    if (strlen(text) >= sizeof buf) {
        fprintf(stderr, "%s: --name: longer than %zu characters\n", prog, sizeof buf - 1U);
        exit(2);
    }
    strcpy(buf, text);
    for (char *item = strtok(buf, ","); item != NULL; item = strtok(NULL, ",")) {
        char *eq = strchr(item, '=');
        if (eq == NULL) {
            fprintf(stderr, "%s: --name needs KEY=VALUE, got '%s' (keys: identity, manufacturer, function, "
                            "function-instance, ecu-instance, vehicle-system, vehicle-system-instance, industry-group, aac)\n",
                    prog, item);
            exit(2);
        }
        *eq = '\0';
        size_t k = 0;
        while (k < sizeof keys / sizeof keys[0] && strcmp(keys[k].key, item) != 0) {
            k++;
        }
        if (k == sizeof keys / sizeof keys[0]) {
            fprintf(stderr, "%s: --name: unknown key '%s' (identity, manufacturer, function, function-instance, "
                            "ecu-instance, vehicle-system, vehicle-system-instance, industry-group, aac)\n", prog, item);
            exit(2);
        }
        char opt[64];
        snprintf(opt, sizeof opt, "--name %s", item);
        const unsigned long v = can_option_uint(prog, opt, eq + 1, keys[k].max);
        switch (k) {
        case 0: name->identity_number = (uint32_t)v; break;
        case 1: name->manufacturer_code = (uint16_t)v; break;
        case 2: name->ecu_instance = (uint8_t)v; break;
        case 3: name->function_instance = (uint8_t)v; break;
        case 4: name->function = (uint8_t)v; break;
        case 5: name->vehicle_system = (uint8_t)v; break;
        case 6: name->vehicle_system_instance = (uint8_t)v; break;
        case 7: name->industry_group = (uint8_t)v; break;
        default: name->arbitrary_address_capable = (v != 0UL); break;
        }
    }
}

/* --vehicle-sa N[,N...] */
static void parse_vehicle_sas(const char *prog, const char *text, can_options_t *o)
{
    char buf[128];
    if (strlen(text) >= sizeof buf) {
        fprintf(stderr, "%s: --vehicle-sa: longer than %zu characters\n", prog, sizeof buf - 1U);
        exit(2);
    }
    strcpy(buf, text);
    o->vehicle_sa_count = 0;
    for (char *item = strtok(buf, ","); item != NULL; item = strtok(NULL, ",")) {
        if (o->vehicle_sa_count == TIRE_NODE_VEHICLE_SAS_MAX) {
            fprintf(stderr, "%s: --vehicle-sa: more than %u addresses\n", prog, TIRE_NODE_VEHICLE_SAS_MAX);
            exit(2);
        }
        o->vehicle_sa[o->vehicle_sa_count++] = (uint8_t)can_option_uint(prog, "--vehicle-sa", item, 253UL);
    }
    if (o->vehicle_sa_count == 0) {
        fprintf(stderr, "%s: --vehicle-sa needs one address or more, comma-separated\n", prog);
        exit(2);
    }
}

bool can_option(const char *prog, const char *name, const char *val, can_options_t *o)
{
    if (strcmp(name, "ids") == 0) {
        if (strcmp(val, "j1939") != 0 && strcmp(val, "11bit") != 0) {
            fprintf(stderr, "%s: --ids takes j1939 or 11bit, not '%s'\n", prog, val);
            exit(2);
        }
        o->ids.j1939 = (strcmp(val, "j1939") == 0);
    } else if (strcmp(name, "sa") == 0) {
        o->ids.source_address = (uint8_t)can_option_uint(prog, "--sa", val, 253UL);
    } else if (strcmp(name, "priority") == 0) {
        o->ids.priority = (uint8_t)can_option_uint(prog, "--priority", val, 7UL);
    } else if (strcmp(name, "base-id") == 0) {
        o->ids.base_id = (uint16_t)can_option_uint(prog, "--base-id", val, TIRE_CAN_BASE_ID_MAX);
    } else if (strcmp(name, "vehicle-sa") == 0) {
        parse_vehicle_sas(prog, val, o);
    } else if (strcmp(name, "name") == 0) {
        parse_name(prog, val, &o->name);
    } else {
        return false;
    }
    return true;
}
