/* SPDX-License-Identifier: MIT */
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned th_passed;
static unsigned th_failed;
static unsigned th_not_run;
static bool th_case_ok;
static const char *th_case_name = "";

/* TH_SUITES: comma-separated name prefixes ("contact:,terrain:"), the cases
 * to run; unset runs every case. For the slow emulated cells of
 * tests/matrix.sh, which say so. */
static bool th_selected(const char *name)
{
    const char *list = getenv("TH_SUITES");
    bool selected = (list == NULL) || (list[0] == '\0');
    while (!selected && (list != NULL) && (list[0] != '\0')) {
        const char *end = strchr(list, ',');
        const size_t n = (end != NULL) ? (size_t)(end - list) : strlen(list);
        selected = (n > 0U) && (strncmp(name, list, n) == 0);
        list = (end != NULL) ? (end + 1) : NULL;
    }
    return selected;
}

void th_run(const char *name, th_case_fn fn)
{
    if (!th_selected(name)) {
        th_not_run++;
        return;
    }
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
    if (th_not_run > 0U) {
        printf("%u cases not run: TH_SUITES=%s\n", th_not_run, getenv("TH_SUITES"));
    }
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
