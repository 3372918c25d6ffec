/*
 * tire_fixed.h - integer fixed-point arithmetic for the FPU-less path of the
 * core. A value in Qf is the integer times 2^-f.
 */
#ifndef TIRE_FIXED_H
#define TIRE_FIXED_H

#include <stdint.h>

/* 2^-y in Q30 for y in UQ8.24: a 257-entry table of 2^(-i/256) with linear
 * interpolation, then a rounded shift by the integer part (0 from y = 32). */
uint32_t tire_q_exp2_neg(uint32_t y_q24);

#endif /* TIRE_FIXED_H */
