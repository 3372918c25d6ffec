/* SPDX-License-Identifier: MIT */
/*
 * tire_equilibrium_q.c - the quasi-static rigid wheel in integers, the twin
 * of tire_equilibrium.c: the sinkage at which the soil carries a vertical
 * force at a slip, for the integer tick's placement at equilibrium.
 */
#include "soil/tire_equilibrium_q.h"

/* F_gz(h) - target at the slip, in Q15 (saturated). */
static int32_t vertical_residual(const tire_terrain_q_t *terrain, int32_t h_q27, int32_t slip_q30, int32_t target_q15,
                                 tire_terrain_q_forces_t *f)
{
    bool sat = false;
    tire_terrain_forces_q(terrain, h_q27, slip_q30, false, f);
    return tire_sub_q(f->fz_q15, target_q15, &sat);
}

int32_t tire_rigid_equilibrium_q(const tire_terrain_q_t *terrain, int32_t radius_q27, int32_t slip_q30,
                                 int32_t target_q15, tire_terrain_q_forces_t *f)
{
    const int32_t r = radius_q27;
    int32_t h = 0;
    if (target_q15 <= 0) {
        tire_terrain_forces_q(terrain, 0, slip_q30, false, f);
    } else {
        int32_t lo = 0;
        int32_t f_lo = -target_q15;
        int32_t hi = r;
        int32_t f_hi = vertical_residual(terrain, hi, slip_q30, target_q15, f);
        h = hi;
        /* 1e-6 of the force, as the float solution, and at least 4 LSB */
        int32_t tolerance = 64;
        if (target_q15 > 0x4000000) {
            const uint32_t millionth = (uint32_t)target_q15 >> 20U;
            tolerance = (int32_t)millionth;
        }
        int32_t side = 0;
        for (uint32_t it = 0U; (it < 40U) && (f_hi >= 0); it++) {
            bool sat = false;
            /* h = hi - (hi - lo) f_hi / (f_hi - f_lo), the ratio in [0, 1] */
            const int64_t span = (int64_t)f_hi - f_lo;
            const bool halve = span > 0x7FFFFFFF;
            int32_t num = f_hi;
            int64_t den = span;
            if (halve) {
                const uint32_t half_f = (uint32_t)f_hi >> 1U; /* f_hi >= 0 */
                const uint64_t half_span = (uint64_t)span >> 1U; /* span > 0 */
                num = (int32_t)half_f;
                den = (int64_t)half_span;
            }
            const int32_t ratio_q30 = tire_div_q(num, (int32_t)den, 30U, &sat);
            h = hi - tire_mul_q(hi - lo, ratio_q30, 30U, &sat);
            const int32_t res = vertical_residual(terrain, h, slip_q30, target_q15, f);
            if ((res <= tolerance) && (res >= -tolerance)) {
                break;
            }
            if (res > 0) {
                hi = h;
                f_hi = res;
                if (side == 1) {
                    const uint32_t half_lo = tire_abs_q(f_lo) >> 1U; /* f_lo < 0 */
                    f_lo = -(int32_t)half_lo; /* Illinois: stop the stale end from sticking */
                }
                side = 1;
            } else {
                lo = h;
                f_lo = res;
                if (side == -1) {
                    const uint32_t half_hi = (uint32_t)f_hi >> 1U;
                    f_hi = (int32_t)half_hi;
                }
                side = -1;
            }
        }
    }
    return h;
}
