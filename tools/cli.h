/*
 * cli.h - argument and number parsing shared by the host tools. Every error
 * names what was wrong; the tools print it and exit with status 2.
 */
#ifndef CLI_H
#define CLI_H

#include <stdbool.h>
#include <stddef.h>

#define CLI_RANGE_MAX 10000U /* points in one start:stop:step range */

typedef struct {
    double start;
    double step; /* 0 for a single value */
    size_t count;
} cli_range_t;

/* A whole-string finite number; false (and msg) otherwise. */
bool cli_number(const char *text, double *value, char *msg, size_t msg_size);
/* "v" or "start:stop:step" with both ends included, step > 0, stop >= start. */
bool cli_range(const char *text, cli_range_t *range, char *msg, size_t msg_size);
double cli_range_value(const cli_range_t *range, size_t i);

/* The number an option's text gives, inside [lo, hi]; otherwise prints
 * "PROG: OPT: what" and exits with status 2 (a usage error). */
double cli_option_number(const char *prog, const char *opt, const char *text, double lo, double hi);
/* The same for counts: also exits with "PROG: OPT: 'TEXT' is not a whole
 * number" when the value has a fractional part. */
double cli_option_whole(const char *prog, const char *opt, const char *text, double lo, double hi);

#endif /* CLI_H */
