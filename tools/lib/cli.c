/* SPDX-License-Identifier: MIT */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tire.h"

bool cli_number(const char *text, double *value, char *msg, size_t msg_size)
{
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    if ((end == text) || (*end != '\0') || (errno == ERANGE) || !isfinite(v)) {
        snprintf(msg, msg_size, "'%s' is not a finite number", text);
        return false;
    }
    *value = v;
    return true;
}

bool cli_range(const char *text, cli_range_t *range, char *msg, size_t msg_size)
{
    char buf[128];
    if (strlen(text) >= sizeof buf) {
        snprintf(msg, msg_size, "range '%.20s...' is too long", text);
        return false;
    }
    strcpy(buf, text);
    char *first = strchr(buf, ':');
    if (first == NULL) {
        range->step = 0.0;
        range->count = 1U;
        return cli_number(buf, &range->start, msg, msg_size);
    }
    char *second = strchr(first + 1, ':');
    if (second == NULL) {
        snprintf(msg, msg_size, "range '%s' must be start:stop:step", text);
        return false;
    }
    *first = '\0';
    *second = '\0';
    double start = 0.0;
    double stop = 0.0;
    double step = 0.0;
    if (!cli_number(buf, &start, msg, msg_size) || !cli_number(first + 1, &stop, msg, msg_size) ||
        !cli_number(second + 1, &step, msg, msg_size)) {
        return false;
    }
    if (!(step > 0.0) || (stop < start)) {
        snprintf(msg, msg_size, "range '%s' needs step > 0 and stop >= start", text);
        return false;
    }
    /* Both ends included: tolerate rounding of (stop - start) / step. */
    const double n = floor(((stop - start) / step) + 1e-9) + 1.0;
    if (n > (double)CLI_RANGE_MAX) {
        snprintf(msg, msg_size, "range '%s' has more than %u points", text, CLI_RANGE_MAX);
        return false;
    }
    range->start = start;
    range->step = step;
    range->count = (size_t)n;
    return true;
}

double cli_range_value(const cli_range_t *range, size_t i)
{
    return range->start + ((double)i * range->step);
}

uint8_t cli_option_contact(const char *prog, const char *text)
{
    uint8_t contact = (uint8_t)TIRE_CONTACT_RIGID;
    if (strcmp(text, "flexible") == 0) {
        contact = (uint8_t)TIRE_CONTACT_FLEXIBLE;
    } else if (strcmp(text, "rigid") != 0) {
        fprintf(stderr, "%s: unknown contact '%s' (rigid, flexible)\n", prog, text);
        exit(2);
    }
    return contact;
}

double cli_option_number(const char *prog, const char *opt, const char *text, double lo, double hi)
{
    char msg[160];
    double v = 0.0;
    if (!cli_number(text, &v, msg, sizeof msg)) {
        fprintf(stderr, "%s: %s: %s\n", prog, opt, msg);
        exit(2);
    }
    if (v < lo || v > hi) {
        fprintf(stderr, "%s: %s: %g is outside %g .. %g\n", prog, opt, v, lo, hi);
        exit(2);
    }
    return v;
}

double cli_option_whole(const char *prog, const char *opt, const char *text, double lo, double hi)
{
    const double v = cli_option_number(prog, opt, text, lo, hi);
    if ((v - floor(v)) > 0.0) {
        fprintf(stderr, "%s: %s: '%s' is not a whole number\n", prog, opt, text);
        exit(2);
    }
    return v;
}

int cli_close_stdout(const char *prog, int status)
{
    const int earlier = errno; /* the cause of a failure while printing, when nothing changed it since */
    errno = 0;
    const bool flushed = (fflush(stdout) == 0);
    bool ok = flushed && !ferror(stdout);
    int err = flushed ? earlier : errno;
    if (fclose(stdout) != 0 && ok) {
        ok = false;
        err = errno;
    }
    if (ok) {
        return status;
    }
    fprintf(stderr, "%s: cannot write stdout: %s\n", prog, (err != 0) ? strerror(err) : "a write failed");
    return (status == 0) ? 1 : status;
}

/* ------------------------------------------------------------ options --- */

void cli_usage_error(const cli_program_t *program, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "%s: ", program->prog);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, " (try '%s --help')\n", program->prog);
    exit(2);
}

void cli_no_operands(const cli_program_t *program, int argc, char **argv, int first)
{
    if (first < argc) {
        cli_usage_error(program, "unexpected argument '%s'", argv[first]);
    }
}

static void print_version(const cli_program_t *program)
{
    printf("%s %d.%d.%d (tire-force model, core in %s)\n", program->prog, TIRE_VERSION_MAJOR, TIRE_VERSION_MINOR,
           TIRE_VERSION_PATCH, TIRE_REAL_DOUBLE ? "double" : "float");
    if (program->version_extra != NULL) {
        fputs(program->version_extra, stdout);
    }
}

/* getopt_long's values: option i returns OPT_BASE + i; help and version after them. */
enum { OPT_BASE = 256, OPT_HELP = OPT_BASE + (int)CLI_OPTIONS_MAX, OPT_VERSION };

/* The long name behind getopt value val, or NULL for -h or an unknown option. */
static const char *long_name(const cli_program_t *program, int val)
{
    if (val == OPT_HELP) {
        return "help";
    }
    if (val == OPT_VERSION) {
        return "version";
    }
    if (val >= OPT_BASE && val < OPT_BASE + (int)program->count) {
        return program->options[val - OPT_BASE].name;
    }
    return NULL;
}

/* One parse error line ("PROG: what 'NAME' tail") and exit status 2. */
static void parse_error(const cli_program_t *program, const char *what, const char *name, const char *tail)
{
    fprintf(stderr, "%s: %s '%s'%s\n", program->prog, what, name, tail);
    exit(2);
}

int cli_next_option(const cli_program_t *program, int argc, char **argv, const char **value, int *operands)
{
    static char **parsing = NULL; /* the argv being parsed: a new one restarts getopt */
    static struct option table[CLI_OPTIONS_MAX + 3U];
    /* "+": glibc stops at the first operand; ":": a missing value returns ':' instead of printing */
    const char *shorts = program->options_first ? "+:h" : ":h";
    if (parsing != argv) {
        size_t k = 0;
        for (size_t i = 0; i < program->count && i < CLI_OPTIONS_MAX; i++) {
            const cli_option_t *o = &program->options[i];
            table[k++] = (struct option){o->name, o->has_value ? required_argument : no_argument, NULL, OPT_BASE + (int)i};
        }
        table[k++] = (struct option){"help", no_argument, NULL, OPT_HELP};
        table[k++] = (struct option){"version", no_argument, NULL, OPT_VERSION};
        table[k] = (struct option){NULL, 0, NULL, 0};
        parsing = argv;
        optind = 0; /* glibc: 0 re-initialises getopt's state */
        opterr = 0;
    }
    const int c = getopt_long(argc, argv, shorts, table, NULL);
    if (c == -1) {
        *operands = optind;
        *value = NULL;
        parsing = NULL;
        return CLI_END;
    }
    /* The element the option was typed in: before its value when that came separately. */
    const char *typed = argv[(optarg != NULL && optarg == argv[optind - 1]) ? (optind - 2) : (optind - 1)];
    const int val = (c == '?' || c == ':') ? optopt : c;
    const char *name = long_name(program, val);
    char as_typed[80];
    if (val == 0 || name != NULL) { /* a long option (0: one getopt does not know) */
        snprintf(as_typed, sizeof as_typed, "%.*s", (int)strcspn(typed, "="), typed);
        if (name != NULL && strcmp(as_typed + 2, name) != 0) {
            parse_error(program, "unknown option", as_typed, ""); /* an abbreviation */
        }
    } else {
        snprintf(as_typed, sizeof as_typed, "-%c", val);
    }
    if (c == '?') {
        parse_error(program, (name != NULL) ? "option" : "unknown option", as_typed, (name != NULL) ? " takes no value" : "");
    }
    if (c == ':') {
        parse_error(program, "option", as_typed, " needs a value");
    }
    if (c == OPT_HELP || c == 'h') {
        fputs(program->help, stdout);
        exit(0);
    }
    if (c == OPT_VERSION) {
        print_version(program);
        exit(0);
    }
    const size_t index = (size_t)(c - OPT_BASE);
    *value = program->options[index].has_value ? optarg : NULL;
    return (int)index;
}
