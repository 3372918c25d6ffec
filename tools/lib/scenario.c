/* SPDX-License-Identifier: MIT */
#include "scenario.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csvnum.h"

const char scenario_header[] =
    "t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm";

#define SCENARIO_COLUMNS 7U
/* With the optional sinkage column of scenario_open_measured. */
#define SCENARIO_COLUMNS_MEASURED 8U

static const char *const scenario_columns[SCENARIO_COLUMNS_MEASURED] = {
    "t_s", "wheel", "ground_speed_mps", "wheel_speed_radps", "load_N", "pressure_kPa", "drive_torque_Nm",
    "sinkage_m"};

/* What an input column may hold: the core clamps and flags anything beyond
 * its own ranges, so only values no sensor or bus could give are refused. */
static const double scenario_limit[SCENARIO_COLUMNS_MEASURED][2] = {
    {0.0, SCENARIO_T_MAX_S},
    {0.0, SCENARIO_WHEELS - 1U},
    {-SCENARIO_INPUT_MAX, SCENARIO_INPUT_MAX},
    {-SCENARIO_INPUT_MAX, SCENARIO_INPUT_MAX},
    {-SCENARIO_INPUT_MAX, SCENARIO_INPUT_MAX},
    {0.0, SCENARIO_INPUT_MAX},
    {-SCENARIO_INPUT_MAX, SCENARIO_INPUT_MAX},
    {0.0, SCENARIO_INPUT_MAX}};

static void scenario_fail(const scenario_reader_t *r, const char *what)
{
    fprintf(stderr, "%s: %s:%u: %s\n", r->prog, r->name, r->line, what);
    exit(1);
}

/* "PROG: FILE:LINE:COLUMN: column NAME: what", exit 1. */
static void scenario_fail_at(const scenario_reader_t *r, size_t c, const char *what)
{
    fprintf(stderr, "%s: %s:%u:%zu: column %s: %s\n", r->prog, r->name, r->line, c + 1U, scenario_columns[c], what);
    exit(1);
}

/* Column c's number. The inputs may be nan/inf on purpose (the core must
 * flag them), and finite values within scenario_limit; t_s and wheel are
 * checked by the caller. */
static double scenario_field(const scenario_reader_t *r, const char *text, size_t c)
{
    const char *end = NULL;
    double v = 0.0;
    const csv_num_t kind = csv_number(text, &v, &end);
    char what[160];
    if (kind == CSV_NUM_NONE || (kind != CSV_NUM_SEPARATOR && *end != '\0')) {
        snprintf(what, sizeof what, "'%.80s' is not a number%s", text, csv_separator_hint(text));
        scenario_fail_at(r, c, what);
    }
    if (kind == CSV_NUM_NONFINITE) {
        return v;
    }
    if (kind != CSV_NUM_OK) {
        csv_number_what(kind, text, end, what, sizeof what);
        scenario_fail_at(r, c, what);
    }
    if (c >= 2U && (v < scenario_limit[c][0] || v > scenario_limit[c][1])) {
        csv_range_what(v, scenario_limit[c][0], scenario_limit[c][1], what, sizeof what);
        scenario_fail_at(r, c, what);
    }
    return v;
}

/* The next line into r->buf, its end of line removed, and r->line counts
 * it; false at the end of the file. A NUL byte or a line longer than the
 * buffer is fatal. */
static bool scenario_line(scenario_reader_t *r)
{
    size_t len = 0;
    size_t nul = 0;
    if (!csv_read_line(r->file, r->buf, sizeof r->buf, &len, &nul)) {
        return false;
    }
    r->line++;
    if (nul != 0) {
        char what[80];
        csv_nul_what(nul, what, sizeof what);
        scenario_fail(r, what);
    }
    if (len + 1 == sizeof r->buf && r->buf[len - 1] != '\n') {
        scenario_fail(r, "line too long");
    }
    while (len > 0 && (r->buf[len - 1] == '\n' || r->buf[len - 1] == '\r')) {
        r->buf[--len] = '\0';
    }
    return true;
}

/* Next data row; false at end of file. Skips blank lines and # comments. */
bool scenario_next(scenario_reader_t *r, scenario_row_t *row)
{
    while (scenario_line(r)) {
        if (r->buf[0] == '\0' || r->buf[0] == '#') {
            continue;
        }
        const char *hint = csv_separator_hint(r->buf);
        const size_t columns = r->columns;
        char *fields[SCENARIO_COLUMNS_MEASURED + 1U];
        size_t n = 0;
        char *p = r->buf;
        fields[n++] = p;
        while ((p = strchr(p, ',')) != NULL) {
            *p++ = '\0';
            if (n == columns + 1U) {
                break;
            }
            fields[n++] = p;
        }
        if (n != columns) {
            char msg[160];
            snprintf(msg, sizeof msg, "expected %zu columns, found %s%zu%s", columns,
                     (n == columns + 1U) ? "more than " : "", (n == columns + 1U) ? columns : n, hint);
            scenario_fail(r, msg);
        }
        row->t_s = scenario_field(r, fields[0], 0U);
        const double wheel = scenario_field(r, fields[1], 1U);
        if (!(wheel >= scenario_limit[1][0] && wheel <= scenario_limit[1][1]) || (wheel - floor(wheel)) > 0.0) {
            scenario_fail_at(r, 1U, "must be 0, 1, 2 or 3");
        }
        if (!(row->t_s >= scenario_limit[0][0] && row->t_s <= scenario_limit[0][1])) {
            char msg[64];
            snprintf(msg, sizeof msg, "must be a time in 0 .. %g s", SCENARIO_T_MAX_S);
            scenario_fail_at(r, 0U, msg);
        }
        if (row->t_s < r->last_t) {
            scenario_fail_at(r, 0U, "times must not decrease");
        }
        r->last_t = row->t_s;
        r->rows++;
        row->wheel = (unsigned)wheel;
        row->input.ground_speed_mps = (tire_real_t)scenario_field(r, fields[2], 2U);
        row->input.wheel_speed_radps = (tire_real_t)scenario_field(r, fields[3], 3U);
        row->input.load_n = (tire_real_t)scenario_field(r, fields[4], 4U);
        row->input.pressure_kpa = (tire_real_t)scenario_field(r, fields[5], 5U);
        row->input.drive_torque_valid = fields[6][0] != '\0';
        row->input.drive_torque_nm =
            row->input.drive_torque_valid ? (tire_real_t)scenario_field(r, fields[6], 6U) : TIRE_R(0.0);
        row->sinkage_m = (columns == SCENARIO_COLUMNS_MEASURED && fields[7][0] != '\0')
                             ? scenario_field(r, fields[7], 7U) : (double)NAN;
        return true;
    }
    if (ferror(r->file)) {
        scenario_fail(r, strerror(errno));
    }
    if (r->rows == 0U) {
        scenario_fail(r, "no data rows after the header");
    }
    return false;
}


/* scenario_open, and with measured true scenario_open_measured: the
 * sinkage column may follow the others. */
static bool scenario_open_with(scenario_reader_t *r, const char *path, const char *prog, bool measured)
{
    memset(r, 0, sizeof *r);
    r->name = path;
    r->prog = prog;
    r->last_t = 0.0;
    r->columns = SCENARIO_COLUMNS;
    r->file = (strcmp(path, "-") == 0) ? stdin : fopen(path, "r");
    if (r->file == NULL) {
        fprintf(stderr, "%s: cannot open scenario '%s': %s\n", prog, path, strerror(errno));
        return false;
    }
    /* The header must match exactly: a misordered column would be silent. */
    if (!scenario_line(r)) {
        r->line = 1;
        scenario_fail(r, ferror(r->file) ? strerror(errno) : "empty file, expected the header line");
    }
    if (csv_has_bom(r->buf)) {
        scenario_fail(r, csv_bom_what);
    }
    const size_t base = strlen(scenario_header);
    if (measured && strncmp(r->buf, scenario_header, base) == 0 && r->buf[base] == ',' &&
        strcmp(r->buf + base + 1U, scenario_columns[SCENARIO_COLUMNS]) == 0) {
        r->columns = SCENARIO_COLUMNS_MEASURED;
    } else if (strcmp(r->buf, scenario_header) != 0) {
        fprintf(stderr, "%s: %s:1: header must be exactly%s\n  %s\n", prog, path, csv_separator_hint(r->buf),
                scenario_header);
        if (measured) {
            fprintf(stderr, "  or that and ,%s\n", scenario_columns[SCENARIO_COLUMNS]);
        }
        scenario_close(r);
        return false;
    }
    return true;
}

bool scenario_open(scenario_reader_t *r, const char *path, const char *prog)
{
    return scenario_open_with(r, path, prog, false);
}

bool scenario_open_measured(scenario_reader_t *r, const char *path, const char *prog)
{
    return scenario_open_with(r, path, prog, true);
}

void scenario_close(scenario_reader_t *r)
{
    if (r->file != NULL && r->file != stdin) {
        fclose(r->file);
    }
    r->file = NULL;
}
