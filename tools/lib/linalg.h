/* SPDX-License-Identifier: MIT */
/*
 * linalg.h - the trainer's dense linear algebra (no BLAS/LAPACK): blocked
 * Cholesky and triangular solves on row-major double matrices.
 *
 * Inner loops are unit-stride axpy updates, which the compiler vectorises
 * without reassociating sums (-O3, no -ffast-math), so results are the same
 * bytes on every run and every thread count.
 */
#ifndef LINALG_H
#define LINALG_H

#include <stddef.h>

/* In-place lower Cholesky A = L L^T of the n x n SPD matrix a (leading
 * dimension lda); only the lower triangle is read and written. Returns 0, or
 * the 1-based column whose pivot was not positive (n + 1: out of memory). */
size_t la_cholesky(double *a, size_t n, size_t lda);

/* Solves L X = B in place, B n x nrhs row-major (leading dimension ldb). */
void la_solve_lower(const double *l, size_t n, size_t lda, double *b, size_t nrhs, size_t ldb);

/* Solves L^T X = B in place. */
void la_solve_lower_t(const double *l, size_t n, size_t lda, double *b, size_t nrhs, size_t ldb);

/* Replaces the lower triangle of L by that of L^-1. */
void la_invert_lower(double *l, size_t n, size_t lda);

/* Floating-point operations of la_cholesky for n (for GFLOP/s figures). */
double la_cholesky_flops(size_t n);

#endif
