/* SPDX-License-Identifier: MIT */
/*
 * wheel.c - one wheel on the host: the default configuration on clay loam,
 * a few hundred ticks at a constant drive, the forces printed every 100 ms.
 * Build: make examples (links build/libtire-f32.a).
 */
#include <stdio.h>

#include "tire.h"

int main(void)
{
    tire_config_t cfg;
    tire_model_t wheel;
    tire_config_default(&cfg);
    cfg.soil = *tire_soil_preset(TIRE_SOIL_CLAY_LOAM);
    const int8_t field = tire_config_check(&cfg);
    if ((field != TIRE_OK) || (tire_init(&wheel, &cfg) != TIRE_OK)) {
        fprintf(stderr, "wheel: configuration rejected (field %d)\n", field);
        return 1;
    }
    tire_input_t in = {.ground_speed_mps = TIRE_R(2.0), .wheel_speed_radps = TIRE_R(7.1), .load_n = TIRE_R(4000.0),
                       .pressure_kpa = TIRE_R(140.0), .drive_torque_nm = TIRE_R(0.0), .drive_torque_valid = false};
    tire_output_t out;
    for (unsigned tick = 1U; tick <= 500U; tick++) {
        if (tire_step(&wheel, &in, &out) != TIRE_OK) {
            fprintf(stderr, "wheel: tick %u failed\n", tick);
            return 1;
        }
        if ((tick % 100U) == 0U) {
            printf("wheel: t %.3f s pull %.1f N vertical %.1f N torque %.1f N m sinkage %.2f mm status %lu\n",
                   (double)tick * (double)cfg.tick_s, (double)out.drawbar_pull_n, (double)out.vertical_force_n,
                   (double)out.wheel_torque_nm, 1000.0 * (double)out.sinkage_m, (unsigned long)out.status);
        }
    }
    return 0;
}
