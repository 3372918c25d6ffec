/* SPDX-License-Identifier: MIT */
#include "scenario.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char scenario_header[] =
    "t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm";

static void scenario_fail(const scenario_reader_t *r, const char *what)
{
    fprintf(stderr, "%s: %s:%u: %s\n", r->prog, r->name, r->line, what);
    exit(1);
}

/* Numbers in a scenario may be nan/inf on purpose: the core must flag them. */
static double scenario_field(const scenario_reader_t *r, char *text, const char *column)
{
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    if (end == text || *end != '\0') {
        char msg[160];
        snprintf(msg, sizeof msg, "column %s: '%s' is not a number", column, text);
        scenario_fail(r, msg);
    }
    return v;
}

/* Next data row; false at end of file. Skips blank lines and # comments. */
bool scenario_next(scenario_reader_t *r, scenario_row_t *row)
{
    static const char *const columns[] = {"t_s", "wheel", "ground_speed_mps", "wheel_speed_radps",
                                          "load_N", "pressure_kPa", "drive_torque_Nm"};
    while (fgets(r->buf, sizeof r->buf, r->file) != NULL) {
        r->line++;
        size_t len = strlen(r->buf);
        if (len + 1 == sizeof r->buf && r->buf[len - 1] != '\n') {
            scenario_fail(r, "line too long");
        }
        while (len > 0 && (r->buf[len - 1] == '\n' || r->buf[len - 1] == '\r')) {
            r->buf[--len] = '\0';
        }
        if (len == 0 || r->buf[0] == '#') {
            continue;
        }
        char *fields[8];
        size_t n = 0;
        char *p = r->buf;
        fields[n++] = p;
        while ((p = strchr(p, ',')) != NULL) {
            *p++ = '\0';
            if (n == 8) {
                break;
            }
            fields[n++] = p;
        }
        if (n != 7) {
            char msg[96];
            snprintf(msg, sizeof msg, "expected 7 columns, found %s%zu", (n == 8) ? "more than " : "", n == 8 ? 7 : n);
            scenario_fail(r, msg);
        }
        row->t_s = scenario_field(r, fields[0], columns[0]);
        const double wheel = scenario_field(r, fields[1], columns[1]);
        if (!(wheel >= 0.0 && wheel < SCENARIO_WHEELS) || (wheel - floor(wheel)) > 0.0) {
            scenario_fail(r, "column wheel: must be 0, 1, 2 or 3");
        }
        if (!(row->t_s >= 0.0 && row->t_s <= SCENARIO_T_MAX_S)) {
            char msg[64];
            snprintf(msg, sizeof msg, "column t_s: must be a time in 0 .. %g s", SCENARIO_T_MAX_S);
            scenario_fail(r, msg);
        }
        if (row->t_s < r->last_t) {
            scenario_fail(r, "column t_s: times must not decrease");
        }
        r->last_t = row->t_s;
        r->rows++;
        row->wheel = (unsigned)wheel;
        row->input.ground_speed_mps = (tire_real_t)scenario_field(r, fields[2], columns[2]);
        row->input.wheel_speed_radps = (tire_real_t)scenario_field(r, fields[3], columns[3]);
        row->input.load_n = (tire_real_t)scenario_field(r, fields[4], columns[4]);
        row->input.pressure_kpa = (tire_real_t)scenario_field(r, fields[5], columns[5]);
        row->input.drive_torque_valid = fields[6][0] != '\0';
        row->input.drive_torque_nm =
            row->input.drive_torque_valid ? (tire_real_t)scenario_field(r, fields[6], columns[6]) : TIRE_R(0.0);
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


bool scenario_open(scenario_reader_t *r, const char *path, const char *prog)
{
    memset(r, 0, sizeof *r);
    r->name = path;
    r->prog = prog;
    r->last_t = 0.0;
    r->file = (strcmp(path, "-") == 0) ? stdin : fopen(path, "r");
    if (r->file == NULL) {
        fprintf(stderr, "%s: cannot open scenario '%s': %s\n", prog, path, strerror(errno));
        return false;
    }
    /* The header must match exactly: a misordered column would be silent. */
    r->line = 1;
    if (fgets(r->buf, sizeof r->buf, r->file) == NULL) {
        scenario_fail(r, ferror(r->file) ? strerror(errno) : "empty file, expected the header line");
    }
    r->buf[strcspn(r->buf, "\r\n")] = '\0';
    if (strcmp(r->buf, scenario_header) != 0) {
        fprintf(stderr, "%s: %s:1: header must be exactly\n  %s\n", prog, path, scenario_header);
        scenario_close(r);
        return false;
    }
    return true;
}

void scenario_close(scenario_reader_t *r)
{
    if (r->file != NULL && r->file != stdin) {
        fclose(r->file);
    }
    r->file = NULL;
}
