/* SPDX-License-Identifier: MIT */
/*
 * cli.h - argument and number parsing shared by the host tools. Every error
 * names what was wrong; the tools print it and exit with status 2.
 */
#ifndef CLI_H
#define CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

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
/* --contact's value: TIRE_CONTACT_RIGID for "rigid", TIRE_CONTACT_FLEXIBLE
 * for "flexible"; anything else prints "PROG: unknown contact 'X' (rigid,
 * flexible)" and exits 2. */
uint8_t cli_option_contact(const char *prog, const char *text);

/* The end of every program that writes to stdout: flushes and closes it and
 * returns status, or 1 after "PROG: cannot write stdout: why" when that
 * failed (a full disk, /dev/full): an output lost is never a success. */
int cli_close_stdout(const char *prog, int status);

/* ------------------------------------------------------------ options --- */

/* One option of a program: --name (long only; -h is the one short option). */
typedef struct {
    const char *name;
    bool has_value;
} cli_option_t;

/* What every program shares: -h/--help prints help to stdout and exits 0;
 * --version prints "PROG VERSION" (the core's TIRE_VERSION_*), the numeric
 * type, and version_extra (a model's provenance), exits 0. */
typedef struct {
    const char *prog;
    const char *help;
    const cli_option_t *options;
    size_t count; /* at most CLI_OPTIONS_MAX */
    const char *version_extra; /* more lines for --version, or NULL */
    bool options_first; /* options end at the first operand: the rest are operands even when they start with '-' */
} cli_program_t;

#define CLI_OPTIONS_MAX 62U
#define CLI_END (-1)

/* The next option of argv[1..argc) (getopt_long: "--opt value", "--opt=value",
 * operands may come between options unless options_first): returns
 * its index in program->options and sets *value (NULL for a flag), or CLI_END
 * when no option is left, with the operands then in argv[*operands .. argc).
 * Names are matched whole (no abbreviations: a new option never changes what
 * an old command line means). Exits with status 2 and one line on stderr for
 * an unknown option ("PROG: unknown option '--x'"), a missing value ("PROG:
 * option '--x' needs a value") or a value given to a flag ("PROG: option '--x'
 * takes no value"); handles --help and --version itself.
 * Call it in a loop over one argv until CLI_END; a new argv starts a new parse. */
int cli_next_option(const cli_program_t *program, int argc, char **argv, const char **value, int *operands);

/* Prints "PROG: message (try 'PROG --help')" on stderr and exits with status 2. */
void cli_usage_error(const cli_program_t *program, const char *fmt, ...) __attribute__((format(printf, 2, 3), noreturn));

/* Exits through cli_usage_error ("unexpected argument 'X'") when
 * argv[first .. argc) holds an operand: for programs that take none. */
void cli_no_operands(const cli_program_t *program, int argc, char **argv, int first);

#endif /* CLI_H */
