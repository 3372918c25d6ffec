/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the model tick. Arbitrary input structs (NaN, Inf,
 * denormals, extremes come from raw bits), tick, soil, link and step option
 * choices; every output must stay finite and every call must return a
 * defined code. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_config.h"
#include "tire.h"
#include "tire_lssvm.h"
#include "math/tire_math.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static tire_real_t take_real(const uint8_t **d, size_t *n)
{
    tire_real_t v = TIRE_R(0.0);
    if (*n >= sizeof v) {
        memcpy(&v, *d, sizeof v);
        *d += sizeof v;
        *n -= sizeof v;
    }
    return v;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 3U) {
        return 0;
    }
    tire_config_t cfg;
    fuzz_config(data, &cfg);
    const unsigned link = data[2] % 3U;
    cfg.link = (link == 0U) ? tire_link_linear(&tire_link_table1)
               : (link == 1U) ? tire_link_lssvm(&tire_lssvm_default)
                              : tire_link_lssvm_fixed(&tire_lssvm_default);
    /* the flexible contact from byte 2's bit 0x40 */
    cfg.contact = (uint8_t)(((data[2] & 0x40U) != 0U) ? TIRE_CONTACT_FLEXIBLE : TIRE_CONTACT_RIGID);
    cfg.carcass_pressure_kpa = TIRE_R(2.0) * (tire_real_t)(data[1] >> 3); /* 0 .. 62 kPa */
    data += 3;
    size -= 3;
    tire_model_t m;
    if (tire_init(&m, &cfg) != TIRE_OK) {
        abort();
    }
    unsigned steps = 0;
    while (size >= 5U * sizeof(tire_real_t) + 1U && steps < 64U) {
        tire_input_t in;
        in.ground_speed_mps = take_real(&data, &size);
        in.wheel_speed_radps = take_real(&data, &size);
        in.load_n = take_real(&data, &size);
        in.pressure_kpa = take_real(&data, &size);
        in.drive_torque_nm = take_real(&data, &size);
        const uint8_t flags = data[0];
        data++;
        size--;
        in.drive_torque_valid = (flags & 1U) != 0U;
        /* hold the input for up to 16 ticks */
        for (unsigned k = 0; k <= (flags >> 4U); k++, steps++) {
            tire_output_t out;
            const int8_t rc = tire_step(&m, &in, &out);
            if (rc != TIRE_OK && rc != TIRE_ERR_LINK) {
                abort();
            }
            if (!tire_isfinite(out.drawbar_pull_n) || !tire_isfinite(out.vertical_force_n) ||
                !tire_isfinite(out.wheel_torque_nm) || !tire_isfinite(out.motion_resistance_n) ||
                !tire_isfinite(out.rolling_resistance_torque_nm) || !tire_isfinite(out.sinkage_m) ||
                !tire_isfinite(out.slip)) {
                abort();
            }
        }
    }
    return 0;
}
