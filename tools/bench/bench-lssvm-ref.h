/* SPDX-License-Identifier: MIT */
/*
 * bench-lssvm-ref.h - the LSSVM map of core/tire_lssvm.c written the plain
 * way, in double with libm's exp, for the benchmark to time the core against
 * and to measure the core's error by. Host only.
 *
 * It is the kernel sum alone: no clamp to the training envelope, no blend
 * into the Table 1 link away from the data, no Table 1 continuation beyond
 * the box. tire_lssvm_eval adds those; they do not act on inputs inside the
 * envelope and near the data (status 0), where both compute the same map.
 */
#ifndef BENCH_LSSVM_REF_H
#define BENCH_LSSVM_REF_H

#include "tire_lssvm.h"

/* y_o = b_o + sum_j alpha_jo exp(-|u - u_j|^2), u_i = (x_i - offset_i) gain_i,
 * and jac[o][i] = d y_o / d x_i, from the model's tables read as double. */
void lssvm_ref_eval(const tire_lssvm_t *model, const double x[TIRE_LSSVM_IN], double y[TIRE_LSSVM_OUT],
                    double jac[TIRE_LSSVM_OUT][TIRE_LSSVM_IN]);

#endif /* BENCH_LSSVM_REF_H */
