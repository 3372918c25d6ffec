/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L
/* libFuzzer target: the tyre property file reader (tools/lib/tirefile.c) on
 * arbitrary bytes: it accepts or rejects with a message, never crashes, and
 * what it accepts is a tyre in range that tire_init takes. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "tirefile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fmemopen((void *)(uintptr_t)data, size, "r");
    if (f == NULL) {
        return 0;
    }
    tirefile_t t;
    tirefile_table1(&t);
    if (tirefile_read_stream("fuzz", "input", f, &t)) {
        tire_config_t c;
        tire_config_default(&c);
        c.wheel = t.wheel;
        c.link = tire_link_linear(&t.link);
        c.carcass_pressure_kpa = t.carcass_pressure_kpa;
        tire_model_t m;
        if (tire_init(&m, &c) != TIRE_OK) {
            abort(); /* a file that reads configures a model the core takes (docs/tire-file.md) */
        }
    }
    fclose(f);
    return 0;
}
