/* SPDX-License-Identifier: MIT */
/*
 * main.c - bare-metal Cortex-M4F: four wheels, one model each, stepped a
 * few ticks on the trained link, then main returns. Built as the reference
 * firmware's images are (the Makefile's M4_FLAGS and TARGET_CFLAGS, the
 * mps2-an386 linker script and port/bare-metal/startup.c); make examples
 * only links it. A product calls tire_step from its tick instead of a loop.
 */
#include <stdint.h>

#include "tire.h"
#include "tire_lssvm.h"

#define WHEELS 4U
#define TICKS 50U

/* Static, not on the stack: the models outlive main's loop on a real node. */
static tire_model_t wheels[WHEELS];

int main(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.link = tire_link_lssvm(&tire_lssvm_default);
    cfg.tick_s = TIRE_R(0.002);
    cfg.refresh_s = TIRE_REFRESH_NODE_S;
    cfg.stagger_count = (uint8_t)WHEELS;
    int failed = 0;
    for (uint32_t w = 0U; w < WHEELS; w++) {
        cfg.stagger_index = (uint8_t)w; /* spread the Jacobian refreshes over the wheels */
        if (tire_init(&wheels[w], &cfg) != TIRE_OK) {
            failed = 1;
        }
    }
    tire_input_t in = {.ground_speed_mps = TIRE_R(2.0), .wheel_speed_radps = TIRE_R(7.1), .load_n = TIRE_R(4000.0),
                       .pressure_kpa = TIRE_R(140.0), .drive_torque_nm = TIRE_R(0.0), .drive_torque_valid = false};
    tire_output_t out;
    for (uint32_t tick = 0U; (tick < TICKS) && (failed == 0); tick++) {
        for (uint32_t w = 0U; w < WHEELS; w++) {
            if (tire_step(&wheels[w], &in, &out) != TIRE_OK) {
                failed = 1;
            }
        }
    }
    return failed;
}
