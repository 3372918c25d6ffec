/* SPDX-License-Identifier: MIT */
/*
 * dataset.h - the spring-damper training CSV:
 *   dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm
 * Every defect is reported as FILE:LINE: what, and the load fails.
 */
#ifndef DATASET_H
#define DATASET_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define DATASET_COLUMNS 10U
#define DATASET_MIN_ROWS 20U

typedef struct {
    size_t n;
    double *rows;     /* n x 10, physical units, file order */
    uint64_t hash;    /* FNV-1a 64 of the file's bytes */
} dataset_t;

/* Loads and validates path as training data; on failure writes the message
 * to err and returns false. Besides the format: no constant column (it
 * cannot be scaled), no two rows with the same inputs (a singular kernel). */
bool dataset_load(const char *path, dataset_t *ds, char *err, size_t err_size);
/* The same for held-out rows: the format only (a constant or a repeated
 * input is fine in a test set). */
bool dataset_load_rows(const char *path, dataset_t *ds, char *err, size_t err_size);
void dataset_free(dataset_t *ds);

extern const char dataset_header[];
/* The header's column names, in order. */
extern const char *const dataset_column_names[DATASET_COLUMNS];

#endif
