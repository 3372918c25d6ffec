/* SPDX-License-Identifier: MIT */
/*
 * harness.h - a minimal unit-test harness that runs unchanged on the host and
 * on an emulated Cortex-M (printf through semihosting). The last line it
 * prints is "N passed, N failed"; th_finish() returns the process exit code.
 */
#ifndef TH_HARNESS_H
#define TH_HARNESS_H

#include <stdbool.h>

typedef void (*th_case_fn)(void);

/* Runs one test case; it fails if any check inside it fails. */
void th_run(const char *name, th_case_fn fn);
/* Prints the summary line; returns 0 when everything passed. */
int th_finish(void);

bool th_check_(bool ok, const char *file, int line, const char *what);
bool th_near_(double actual, double expected, double tolerance, const char *file, int line,
              const char *what);
bool th_rel_(double actual, double expected, double rel_tolerance, const char *file, int line,
             const char *what);

/* Condition must hold. */
#define TH_CHECK(cond) th_check_((cond), __FILE__, __LINE__, #cond)
/* |actual - expected| <= tol (also fails on NaN). */
#define TH_NEAR(actual, expected, tol) \
    th_near_((double)(actual), (double)(expected), (double)(tol), __FILE__, __LINE__, #actual)
/* |actual - expected| <= rel * |expected|. */
#define TH_REL(actual, expected, rel) \
    th_rel_((double)(actual), (double)(expected), (double)(rel), __FILE__, __LINE__, #actual)

#endif /* TH_HARNESS_H */
