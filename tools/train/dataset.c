/* SPDX-License-Identifier: MIT */
#include "dataset.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvnum.h"

const char dataset_header[] = "dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm";

const char *const dataset_column_names[DATASET_COLUMNS] = {
    "dx_m", "dz_m", "dtheta_rad", "dvx_mps", "dvz_mps", "domega_radps", "p_kpa", "Fx_N", "Fz_N", "M_Nm"};

/* What a column may hold, in its unit: beyond it a value is garbage, not data. */
static const double column_limit[DATASET_COLUMNS][2] = {
    {-1.0, 1.0}, {-1.0, 1.0}, {-10.0, 10.0}, {-100.0, 100.0}, {-100.0, 100.0}, {-1000.0, 1000.0},
    {0.0, 1000.0}, {-1e6, 1e6}, {-1e6, 1e6}, {-1e6, 1e6}};

static uint64_t fnv1a(uint64_t h, const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)s[i];
        h *= 0x100000001B3ULL;
    }
    return h;
}

typedef struct {
    double x[7];
    size_t line;
} row_ref_t;

/* Orders rows by their seven inputs, then by line. */
static int cmp_inputs(const void *a, const void *b)
{
    const row_ref_t *ra = a;
    const row_ref_t *rb = b;
    const double *xa = ra->x;
    const double *xb = rb->x;
    for (int i = 0; i < 7; i++) {
        if (xa[i] < xb[i]) {
            return -1;
        }
        if (xa[i] > xb[i]) {
            return 1;
        }
    }
    return (ra->line < rb->line) ? -1 : (ra->line > rb->line);
}

/* The header's first column that is not the expected one, as "column K is
 * 'NAME', expected 'NAME'" (or a count mismatch). */
static void header_mismatch(const char *line, char *what, size_t size)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", line);
    char *field = buf;
    for (size_t c = 0; c < DATASET_COLUMNS; c++) {
        char *comma = (field != NULL) ? strchr(field, ',') : NULL;
        if (comma != NULL) {
            *comma = '\0';
        }
        if (field == NULL) {
            snprintf(what, size, "%zu columns, expected %u (%s)", c, DATASET_COLUMNS, dataset_header);
            return;
        }
        if (strcmp(field, dataset_column_names[c]) != 0) {
            snprintf(what, size, "column %zu is '%.80s', expected '%s'", c + 1, field, dataset_column_names[c]);
            return;
        }
        field = (comma != NULL) ? comma + 1 : NULL;
    }
    snprintf(what, size, "more than %u columns, expected exactly '%s'", DATASET_COLUMNS, dataset_header);
}

static bool load(const char *path, bool training, dataset_t *ds, char *err, size_t err_size);

bool dataset_load(const char *path, dataset_t *ds, char *err, size_t err_size)
{
    return load(path, true, ds, err, err_size);
}

bool dataset_load_rows(const char *path, dataset_t *ds, char *err, size_t err_size)
{
    return load(path, false, ds, err, err_size);
}

static bool load(const char *path, bool training, dataset_t *ds, char *err, size_t err_size)
{
    ds->n = 0;
    ds->rows = NULL;
    ds->hash = 0xCBF29CE484222325ULL;
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(err, err_size, "%s: cannot open: %s", path, strerror(errno));
        return false;
    }
    char buf[1024];
    size_t cap = 0;
    size_t line = 0;
    size_t *lines = NULL;
    bool ok = true;
    size_t len = 0;
    size_t nul = 0;
    while (ok && csv_read_line(f, buf, sizeof buf, &len, &nul)) {
        line++;
        if (nul != 0) {
            char what[80];
            csv_nul_what(nul, what, sizeof what);
            snprintf(err, err_size, "%s:%zu: %s", path, line, what);
            ok = false;
            break;
        }
        ds->hash = fnv1a(ds->hash, buf, len);
        if (len + 1 == sizeof buf && buf[len - 1] != '\n') {
            snprintf(err, err_size, "%s:%zu: line longer than %zu characters", path, line, sizeof buf - 2);
            ok = false;
            break;
        }
        while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r')) {
            buf[--len] = '\0';
        }
        if (line == 1) {
            if (csv_has_bom(buf)) {
                snprintf(err, err_size, "%s:1: %s", path, csv_bom_what);
                ok = false;
            } else if (strcmp(buf, dataset_header) != 0) {
                char what[300];
                header_mismatch(buf, what, sizeof what);
                snprintf(err, err_size, "%s:1: header: %s%s", path, what, csv_separator_hint(buf));
                ok = false;
            }
            continue;
        }
        if (len == 0) {
            continue; /* a trailing blank line */
        }
        if (ds->n == cap) {
            cap = cap ? cap * 2 : 1024;
            double *rows = realloc(ds->rows, cap * DATASET_COLUMNS * sizeof *rows);
            size_t *ln = realloc(lines, cap * sizeof *ln);
            if (rows == NULL || ln == NULL) {
                free(rows ? rows : ds->rows);
                free(ln ? ln : lines);
                ds->rows = NULL;
                lines = NULL;
                snprintf(err, err_size, "%s:%zu: out of memory", path, line);
                ok = false;
                break;
            }
            ds->rows = rows;
            lines = ln;
        }
        double *row = &ds->rows[ds->n * DATASET_COLUMNS];
        const char *p = buf;
        for (size_t c = 0; c < DATASET_COLUMNS && ok; c++) {
            const char *end = NULL;
            double v = 0.0;
            const csv_num_t kind = csv_number(p, &v, &end);
            const char sep = (c + 1 < DATASET_COLUMNS) ? ',' : '\0';
            char what[160];
            if (kind == CSV_NUM_HEX || kind == CSV_NUM_SEPARATOR) {
                csv_number_what(kind, p, end, what, sizeof what);
                snprintf(err, err_size, "%s:%zu:%zu: column %s: %s", path, line, c + 1, dataset_column_names[c], what);
                ok = false;
            } else if (end == p || (*end != sep && !(sep == '\0' && *end == '\0'))) {
                if (*end == '\0' && c + 1 < DATASET_COLUMNS) {
                    snprintf(err, err_size, "%s:%zu: %zu columns, expected %u", path, line, c + 1, DATASET_COLUMNS);
                } else if (end != p && *end == ',' && sep == '\0') {
                    snprintf(err, err_size, "%s:%zu: more than %u columns", path, line, DATASET_COLUMNS);
                } else {
                    snprintf(err, err_size, "%s:%zu: column %s: not a number", path, line, dataset_column_names[c]);
                }
                ok = false;
            } else if (kind == CSV_NUM_NONFINITE || kind == CSV_NUM_OVERFLOW) {
                csv_number_what(CSV_NUM_NONFINITE, p, end, what, sizeof what);
                snprintf(err, err_size, "%s:%zu: column %s: %s", path, line, dataset_column_names[c], what);
                ok = false;
            } else if (kind != CSV_NUM_OK) {
                csv_number_what(kind, p, end, what, sizeof what);
                snprintf(err, err_size, "%s:%zu:%zu: column %s: %s", path, line, c + 1, dataset_column_names[c], what);
                ok = false;
            } else if (v < column_limit[c][0] || v > column_limit[c][1]) {
                csv_range_what(v, column_limit[c][0], column_limit[c][1], what, sizeof what);
                snprintf(err, err_size, "%s:%zu:%zu: column %s: %s", path, line, c + 1, dataset_column_names[c], what);
                ok = false;
            } else {
                row[c] = v;
                p = end + 1;
            }
        }
        if (ok) {
            lines[ds->n] = line;
            ds->n++;
        }
    }
    if (ok && ferror(f)) {
        snprintf(err, err_size, "%s: read error: %s", path, strerror(errno));
        ok = false;
    }
    fclose(f);
    if (ok && line == 0) {
        snprintf(err, err_size, "%s:1: empty file, expected the header", path);
        ok = false;
    }
    if (ok && ds->n < DATASET_MIN_ROWS) {
        snprintf(err, err_size, "%s:%zu: %zu data rows, need at least %u", path, line, ds->n, DATASET_MIN_ROWS);
        ok = false;
    }
    for (size_t c = 0; ok && training && c < DATASET_COLUMNS; c++) {
        double lo = (double)INFINITY;
        double hi = -(double)INFINITY;
        for (size_t i = 0; i < ds->n; i++) {
            lo = fmin(lo, ds->rows[(i * DATASET_COLUMNS) + c]);
            hi = fmax(hi, ds->rows[(i * DATASET_COLUMNS) + c]);
        }
        if (!(hi > lo)) {
            snprintf(err, err_size, "%s: column %zu (%s) is constant (%g): it cannot be scaled", path, c + 1,
                     dataset_column_names[c], lo);
            ok = false;
        }
    }
    if (ok && training) {
        /* Identical inputs make two kernel rows equal (singular K). */
        row_ref_t *refs = malloc(ds->n * sizeof *refs);
        if (refs == NULL) {
            snprintf(err, err_size, "%s: out of memory", path);
            ok = false;
        } else {
            for (size_t i = 0; i < ds->n; i++) {
                memcpy(refs[i].x, &ds->rows[i * DATASET_COLUMNS], sizeof refs[i].x);
                refs[i].line = lines[i];
            }
            qsort(refs, ds->n, sizeof *refs, cmp_inputs);
            for (size_t i = 1; i < ds->n && ok; i++) {
                if (memcmp(refs[i].x, refs[i - 1].x, sizeof refs[i].x) == 0) {
                    snprintf(err, err_size, "%s:%zu: same inputs as line %zu (duplicate rows make the kernel matrix singular)",
                             path, refs[i].line, refs[i - 1].line);
                    ok = false;
                }
            }
            free(refs);
        }
    }
    free(lines);
    if (!ok) {
        dataset_free(ds);
    }
    return ok;
}

void dataset_free(dataset_t *ds)
{
    free(ds->rows);
    ds->rows = NULL;
    ds->n = 0;
}
