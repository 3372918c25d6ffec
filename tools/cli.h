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

/* Whether renaming TMP onto PATH can succeed, checked before anything is
 * written: TMP = PATH.tmp can be created (a TMP already there is left as it
 * was, one made here is removed again) and PATH is not a directory. Otherwise
 * prints "PROG: cannot write 'TMP': why (NOTE)" or "PROG: cannot replace
 * 'PATH': Is a directory (NOTE)" and returns false. */
bool cli_replaceable(const char *prog, const char *path, const char *note);
/* Whether two output paths name one file: the same text; the same device
 * and inode when both exist ("a.csv" and "./a.csv", a symbolic link, a hard
 * link); the same name in the same directory when neither exists yet. */
bool cli_same_file(const char *a, const char *b);

#endif /* CLI_H */
