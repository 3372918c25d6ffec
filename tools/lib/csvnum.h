/* SPDX-License-Identifier: MIT */
/*
 * csvnum.h - what the host tools' CSV readers (tire-train's data,
 * tools/train/dataset.c; the scenarios of tire-sim run and tireplay,
 * tools/lib/scenario.c) share: a line read with its NUL bytes found, the
 * byte-order mark and separator diagnostics ("comma-separated, no BOM"), and
 * one decimal number per field (no hex floats, denormals named). Each reader
 * keeps its own columns, ranges and message prefix ("F:L:C: column NAME: ");
 * the texts here are the part after it.
 */
#ifndef CSVNUM_H
#define CSVNUM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* fgets into buf (room for a character and its terminator); false at the end of the file or on a
 * read error. *len is how many characters it read (NUL bytes included) and
 * *nul the 1-based character of the first NUL byte among them, 0 for none. */
bool csv_read_line(FILE *f, char *buf, size_t size, size_t *len, size_t *nul);
/* "a NUL byte at character K: not a text CSV" */
void csv_nul_what(size_t nul, char *what, size_t size);

/* The first line starts with a UTF-8 byte-order mark. */
bool csv_has_bom(const char *line);
/* "the file starts with a UTF-8 byte-order mark: the CSV must be comma-separated, no BOM" */
extern const char csv_bom_what[];
/* For a line of the wrong shape: " (a ';', space or tab in it: the CSV must
 * be comma-separated, no BOM)" when it has one of them, "" otherwise. */
const char *csv_separator_hint(const char *line);

/* What csv_number found at text, in the order it checks. */
typedef enum {
    CSV_NUM_OK,        /* a finite decimal number, normal or zero */
    CSV_NUM_NONE,      /* no number: text, or an empty field */
    CSV_NUM_HEX,       /* a hexadecimal number (strtod takes them) */
    CSV_NUM_SEPARATOR, /* a ';', space or tab right after the number */
    CSV_NUM_OVERFLOW,  /* a decimal number beyond the largest double */
    CSV_NUM_NONFINITE, /* nan or inf spelled out */
    CSV_NUM_DENORMAL   /* a nonzero number below the smallest normal double */
} csv_num_t;

/* The number at text (leading blanks skipped, as strtod does): its kind, the
 * value strtod gives in *value and in *end where it stopped (text for
 * CSV_NUM_NONE). What follows the number is the caller's to check, but a
 * ';', space or tab there is CSV_NUM_SEPARATOR. */
csv_num_t csv_number(const char *text, double *value, const char **end);
/* What is wrong with a number of kind HEX, SEPARATOR, OVERFLOW, NONFINITE or
 * DENORMAL found at text .. end: "a hexadecimal number: decimal numbers only",
 * "';' after the number: the CSV must be comma-separated, no BOM", "'TEXT' is
 * beyond the largest double", "not a finite number", "'TEXT' is below the
 * smallest normal double (DBL_MIN): write 0", DBL_MIN printed. */
void csv_number_what(csv_num_t kind, const char *text, const char *end, char *what, size_t size);
/* "V is outside LO .. HI" */
void csv_range_what(double value, double lo, double hi, char *what, size_t size);

#endif /* CSVNUM_H */
