#include "harness.h"
#include "suites.h"
#include "tire.h"

#include <stdio.h>

/* TESTS_FIXED_ONLY=1: the fixed-point suites and the LSSVM map's (the
 * Cortex-M0 image and its host twin, tests/target/run_m0.sh). */
#ifndef TESTS_FIXED_ONLY
#define TESTS_FIXED_ONLY 0
#endif

int main(void)
{
    printf("core tests, %s build%s\n", TIRE_REAL_DOUBLE ? "double" : "float",
           TESTS_FIXED_ONLY ? ", fixed-point suites" : "");
#if !TESTS_FIXED_ONLY
    suite_math();
    suite_terrain();
    suite_model();
#endif
    suite_lssvm();
#if !TESTS_FIXED_ONLY
    suite_can();
#endif
    suite_fixed();
    suite_terrain_q();
    return th_finish();
}
