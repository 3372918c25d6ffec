/* SPDX-License-Identifier: MIT */
/* libFuzzer target, differential: the integer tick (tire_q.h) against the
 * double one (this target is built with TIRE_REAL_DOUBLE=1), on the same
 * configuration and the same inputs. UBSan aborts on any signed overflow or
 * bad shift in the integer path; every call must return a defined code; and
 * where neither tick reports an unusual state (saturation, a reset, a clamp
 * of slip or sinkage, the map's envelope, lift-off), their forces agree
 * within 2 % of the larger of the force and 2 kN, plus 20 N, once an input
 * has been held for 0.3 s (six time constants of the link's slow mode,
 * docs/design.md "Integrator"): mid-transient, after a hard step, the two
 * ticks' rounding moves a steep response by a fraction of a tick. */
#include <math.h>
#ifdef FUZZ_VERBOSE
#include <stdio.h>
#endif
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_config.h"
#include "tire.h"
#include "tire_lssvm.h"
#include "tire_q.h"
#include "wheel.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static uint32_t take_u32(const uint8_t **d, size_t *n)
{
    uint32_t v = 0U;
    if (*n >= sizeof v) {
        memcpy(&v, *d, sizeof v);
        *d += sizeof v;
        *n -= sizeof v;
    }
    return v;
}

/* A raw word as a value in [lo, hi] (a little beyond each input's range),
 * or, for the top 1/16 of words, an extreme of the Q format. */
static int32_t input_q(uint32_t raw, double lo, double hi, int frac)
{
    int32_t q;
    if ((raw >> 28U) == 15U) {
        q = ((raw & 1U) != 0U) ? INT32_MAX : (-INT32_MAX - 1);
    } else {
        const double x = lo + ((hi - lo) * (double)(raw & 0x0FFFFFFFU) / (double)0x0FFFFFFF);
        q = (int32_t)lround(ldexp(x, frac));
    }
    return q;
}

static bool unusual(uint32_t status)
{
    return (status & (TIRE_STATUS_SATURATED | TIRE_STATUS_STATE_RESET | TIRE_STATUS_SLIP_SATURATED |
                      TIRE_STATUS_SINKAGE_LIMIT | TIRE_STATUS_LINK_ENVELOPE | TIRE_STATUS_LIFTOFF |
                      TIRE_STATUS_STANDSTILL | TIRE_STATUS_LOCKED_WHEEL | TIRE_STATUS_FALLBACK)) != 0U;
}

static bool agree(double q, double d)
{
    return fabs(q - d) <= (0.02 * fmax(fabs(d), 2000.0)) + 20.0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 3U) {
        return 0;
    }
    tire_config_t cfg;
    fuzz_config(data, &cfg);
    const bool map = (data[2] & 1U) != 0U;
    cfg.link = map ? tire_link_lssvm_fixed(&tire_lssvm_default) : tire_link_linear(&tire_link_table1);
    data += 3;
    size -= 3;
    const wheel_config_t wc =
        wheel_config_integer(&cfg, map ? tire_link_lssvm_q(&tire_lssvm_default) : tire_link_linear_q(&tire_link_table1_q));
    tire_config_q_t qc;
    tire_model_t f;
    tire_model_q_t q;
    if ((wheel_config_q(&wc.config, wc.link_q, &qc) != TIRE_OK) || (tire_init_q(&q, &qc) != TIRE_OK) ||
        (tire_init(&f, &cfg) != TIRE_OK)) {
        abort();
    }
    unsigned steps = 0;
    while ((size >= (5U * sizeof(uint32_t)) + 1U) && (steps < 1200U)) {
        tire_input_q_t in;
        in.ground_speed_q23 = input_q(take_u32(&data, &size), -5.0, 40.0, 23);
        in.wheel_speed_q23 = input_q(take_u32(&data, &size), -10.0, 150.0, 23);
        in.load_q15 = input_q(take_u32(&data, &size), -1000.0, 65000.0, 15);
        in.pressure_q8 = input_q(take_u32(&data, &size), 0.0, 700.0, 8);
        in.drive_torque_q15 = input_q(take_u32(&data, &size), -25000.0, 25000.0, 15);
        const uint8_t flags = data[0];
        data++;
        size--;
        in.drive_torque_valid = (flags & 1U) != 0U;
        in.wheel_speed_valid = (flags & 2U) == 0U;
        tire_input_t fin;
        fin.ground_speed_mps = ldexp((double)in.ground_speed_q23, -23);
        fin.wheel_speed_radps = in.wheel_speed_valid ? ldexp((double)in.wheel_speed_q23, -23) : NAN;
        fin.load_n = ldexp((double)in.load_q15, -15);
        fin.pressure_kpa = ldexp((double)in.pressure_q8, -8);
        fin.drive_torque_nm = ldexp((double)in.drive_torque_q15, -15);
        fin.drive_torque_valid = in.drive_torque_valid;
        /* hold the input for 1 to 32 ticks, or for 0.3 s, then compare */
        const unsigned settle = (unsigned)lround(0.3 / (double)cfg.tick_s);
        const bool long_hold = ((flags & 0x80U) != 0U) && (cfg.tick_s >= TIRE_R(0.001)); /* at most 300 ticks */
        const unsigned hold = long_hold ? settle : (1U + ((flags >> 2U) & 0x1FU));
        tire_output_q_t qo;
        tire_output_t fo;
        uint32_t seen = 0U;
        for (unsigned k = 0; k < hold; k++, steps++) {
            const int8_t rq = tire_step_q(&q, &in, &qo);
            const int8_t rf = tire_step(&f, &fin, &fo);
            if (((rq != TIRE_OK) && (rq != TIRE_ERR_LINK)) || ((rf != TIRE_OK) && (rf != TIRE_ERR_LINK))) {
                abort();
            }
            seen |= qo.status | fo.status;
        }
        if (long_hold && !unusual(seen) && (qo.status == fo.status) &&
            (!agree(ldexp((double)qo.drawbar_pull_q15, -15), fo.drawbar_pull_n) ||
             !agree(ldexp((double)qo.vertical_force_q15, -15), fo.vertical_force_n) ||
             !agree(ldexp((double)qo.wheel_torque_q15, -15), fo.wheel_torque_nm))) {
#ifdef FUZZ_VERBOSE
            fprintf(stderr, "step %u: pull %g / %g, F_z %g / %g, torque %g / %g, status %x; in v %g w %g W %g p %g\n", steps,
                    ldexp((double)qo.drawbar_pull_q15, -15), fo.drawbar_pull_n, ldexp((double)qo.vertical_force_q15, -15),
                    fo.vertical_force_n, ldexp((double)qo.wheel_torque_q15, -15), fo.wheel_torque_nm, (unsigned)qo.status,
                    fin.ground_speed_mps, fin.wheel_speed_radps, fin.load_n, fin.pressure_kpa);
#endif
            abort();
        }
    }
    return 0;
}
