/* SPDX-License-Identifier: MIT */
#include "csvnum.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

bool csv_read_line(FILE *f, char *buf, size_t size, size_t *len, size_t *nul)
{
    /* fgets gives no length: the last NUL of a buffer filled with another
     * byte before the read is its terminator, any earlier one was read. */
    memset(buf, 0xFF, size);
    if (fgets(buf, (int)size, f) == NULL) {
        *len = 0;
        *nul = 0;
        return false;
    }
    size_t n = size - 1;
    while (n > 0 && buf[n] != '\0') {
        n--;
    }
    const size_t first = strlen(buf);
    *len = n;
    *nul = (first < n) ? first + 1 : 0;
    return true;
}

void csv_nul_what(size_t nul, char *what, size_t size)
{
    snprintf(what, size, "a NUL byte at character %zu: not a text CSV", nul);
}

bool csv_has_bom(const char *line)
{
    return strncmp(line, "\xEF\xBB\xBF", 3) == 0;
}

const char csv_bom_what[] = "the file starts with a UTF-8 byte-order mark: the CSV must be comma-separated, no BOM";

const char *csv_separator_hint(const char *line)
{
    return (strpbrk(line, "; \t") != NULL) ? " (a ';', space or tab in it: the CSV must be comma-separated, no BOM)"
                                           : "";
}

/* A field strtod would take that is no decimal number: a hex float. */
static bool hex_field(const char *p)
{
    p += strspn(p, " \t");
    p += (*p == '-' || *p == '+') ? 1 : 0;
    return p[0] == '0' && (p[1] == 'x' || p[1] == 'X');
}

csv_num_t csv_number(const char *text, double *value, const char **end)
{
    char *stop = NULL;
    errno = 0;
    const double v = strtod(text, &stop);
    const bool range = errno == ERANGE;
    *value = v;
    *end = stop;
    if (stop == text) {
        return CSV_NUM_NONE;
    }
    if (hex_field(text)) {
        return CSV_NUM_HEX;
    }
    if (*stop == ';' || *stop == ' ' || *stop == '\t') {
        return CSV_NUM_SEPARATOR;
    }
    if (range && fabs(v) > 1.0) {
        return CSV_NUM_OVERFLOW;
    }
    if (!isfinite(v)) {
        return CSV_NUM_NONFINITE;
    }
    return range ? CSV_NUM_DENORMAL : CSV_NUM_OK;
}

void csv_number_what(csv_num_t kind, const char *text, const char *end, char *what, size_t size)
{
    const int n = (int)(end - text);
    switch (kind) {
    case CSV_NUM_HEX:
        snprintf(what, size, "a hexadecimal number: decimal numbers only");
        break;
    case CSV_NUM_SEPARATOR:
        snprintf(what, size, "'%c' after the number: the CSV must be comma-separated, no BOM",
                 (*end == '\t') ? ' ' : *end);
        break;
    case CSV_NUM_OVERFLOW:
        snprintf(what, size, "'%.*s' is beyond the largest double", n, text);
        break;
    case CSV_NUM_NONFINITE:
        snprintf(what, size, "not a finite number");
        break;
    case CSV_NUM_DENORMAL:
        snprintf(what, size, "'%.*s' is below the smallest normal double (%.2g): write 0", n, text, DBL_MIN);
        break;
    case CSV_NUM_OK:
    case CSV_NUM_NONE:
    default:
        snprintf(what, size, "not a number");
        break;
    }
}

void csv_range_what(double value, double lo, double hi, char *what, size_t size)
{
    snprintf(what, size, "%g is outside %g .. %g", value, lo, hi);
}
