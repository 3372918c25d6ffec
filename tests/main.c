/* SPDX-License-Identifier: MIT */
#include "harness.h"
#include "suites.h"
#include "tire.h"

#include <stdio.h>

/* TESTS_FIXED_ONLY=1: the fixed-point suites alone and the integer node
 * (the Cortex-M0 image and its host twin, tests/target/run_m0.sh). The LSSVM suite is left out there:
 * its float ring-model case takes some 6 minutes in soft double on the
 * emulated M0; the map's fixed-point bits are pinned in suite_fixed. */
#ifndef TESTS_FIXED_ONLY
#define TESTS_FIXED_ONLY 0
#endif
/* TESTS_MAP_ONLY=1: the LSSVM suite alone, for a build on another map and
 * its vectors (gen/m0/, the Cortex-M0's: build/test-map-m0). */
#ifndef TESTS_MAP_ONLY
#define TESTS_MAP_ONLY 0
#endif

int main(void)
{
    printf("core tests, %s build%s\n", TIRE_REAL_DOUBLE ? "double" : "float",
           TESTS_FIXED_ONLY ? ", fixed-point suites" : (TESTS_MAP_ONLY ? ", the map's suite" : ""));
#if TESTS_MAP_ONLY
    suite_lssvm();
#else
#if !TESTS_FIXED_ONLY
    suite_math();
    suite_terrain();
    suite_model();
    suite_contact();
    suite_soil_id();
    suite_lssvm();
    suite_can();
    suite_node();
#endif
    suite_fixed();
    suite_terrain_q();
    suite_model_q();
#if TESTS_FIXED_ONLY
    suite_node_q(); /* these builds have the integer node (TIRE_NODE_Q=1) */
#endif
#endif
    return th_finish();
}
