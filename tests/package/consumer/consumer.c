/* SPDX-License-Identifier: MIT */
/*
 * consumer.c - a program outside the project that uses the installed core:
 * one wheel on clay loam for 2 s at 2 m/s and 10 % slip. Prints the steady
 * forces; tests/package/run.sh builds it through find_package(tire) and
 * through pkg-config and checks what it prints.
 */
#include <stdio.h>

#include "tire.h"
#include "tire_lssvm.h"

int main(void)
{
    tire_config_t cfg;
    tire_model_t wheel;
    tire_config_default(&cfg);
    cfg.soil = *tire_soil_preset(TIRE_SOIL_CLAY_LOAM);
    cfg.link = tire_link_lssvm(&tire_lssvm_default);
    if (tire_init(&wheel, &cfg) != TIRE_OK) {
        fprintf(stderr, "consumer: tire_init rejected the configuration\n");
        return 1;
    }
    tire_input_t in;
    tire_output_t out = {0};
    if (tire_input_from_slip(&wheel, TIRE_R(2.0), TIRE_R(0.1), TIRE_R(4000.0), TIRE_R(140.0), &in) != TIRE_OK) {
        return 1;
    }
    for (int k = 0; k < 2000; k++) {
        if (tire_step(&wheel, &in, &out) != TIRE_OK) {
            fprintf(stderr, "consumer: tire_step failed at tick %d\n", k);
            return 1;
        }
    }
    printf("consumer: %s build, drawbar_pull_N %.1f vertical_force_N %.1f sinkage_mm %.2f status %lu\n",
           TIRE_REAL_DOUBLE ? "double" : "float", (double)out.drawbar_pull_n, (double)out.vertical_force_n,
           1000.0 * (double)out.sinkage_m, (unsigned long)out.status);
    return 0;
}
