/* SPDX-License-Identifier: MIT */
#include "harness.h"

#include <math.h>
#include <stdio.h>

static unsigned th_passed;
static unsigned th_failed;
static bool th_case_ok;
static const char *th_case_name = "";

void th_run(const char *name, th_case_fn fn)
{
    th_case_name = name;
    th_case_ok = true;
    fn();
    if (th_case_ok) {
        th_passed++;
        printf("ok   %s\n", name);
    } else {
        th_failed++;
        printf("FAIL %s\n", name);
    }
}

int th_finish(void)
{
    printf("%u passed, %u failed\n", th_passed, th_failed);
    return (th_failed == 0U) ? 0 : 1;
}

bool th_check_(bool ok, const char *file, int line, const char *what)
{
    if (!ok) {
        th_case_ok = false;
        printf("  %s:%d: %s: check failed: %s\n", file, line, th_case_name, what);
    }
    return ok;
}

bool th_near_(double actual, double expected, double tolerance, const char *file, int line,
              const char *what)
{
    const bool ok = fabs(actual - expected) <= tolerance; /* false for NaN */
    if (!ok) {
        th_case_ok = false;
        printf("  %s:%d: %s: %s = %.9g, expected %.9g +- %.3g\n", file, line, th_case_name, what,
               actual, expected, tolerance);
    }
    return ok;
}

bool th_rel_(double actual, double expected, double rel_tolerance, const char *file, int line,
             const char *what)
{
    const bool ok = fabs(actual - expected) <= rel_tolerance * fabs(expected);
    if (!ok) {
        th_case_ok = false;
        printf("  %s:%d: %s: %s = %.9g, expected %.9g (rel. error %.3g > %.3g)\n", file, line,
               th_case_name, what, actual, expected, fabs(actual - expected) / fabs(expected),
               rel_tolerance);
    }
    return ok;
}
