/* SPDX-License-Identifier: MIT */
/*
 * wheel.cpp - the host example from C++: the core's headers are C with
 * extern "C" guards, so a C++ program includes them as they are and links
 * the C library. The same wheel and output lines as examples/host/wheel.c.
 * Build: make examples (links build/libtire-f32.a).
 */
#include <cstdio>

#include "tire.h"

namespace {

// One wheel: its configuration and model, plain C structs the object owns.
class Wheel {
public:
    bool init(tire_soil_id_t soil)
    {
        tire_config_default(&cfg_);
        cfg_.soil = *tire_soil_preset(soil);
        return (tire_config_check(&cfg_) == TIRE_OK) && (tire_init(&model_, &cfg_) == TIRE_OK);
    }
    bool step(const tire_input_t &in, tire_output_t &out) { return tire_step(&model_, &in, &out) == TIRE_OK; }
    tire_real_t tick_s() const { return cfg_.tick_s; }

private:
    tire_config_t cfg_;
    tire_model_t model_;
};

} // namespace

int main()
{
    Wheel wheel;
    if (!wheel.init(TIRE_SOIL_CLAY_LOAM)) {
        std::fprintf(stderr, "wheel: configuration rejected\n");
        return 1;
    }
    tire_input_t in;
    in.ground_speed_mps = TIRE_R(2.0);
    in.wheel_speed_radps = TIRE_R(7.1);
    in.load_n = TIRE_R(4000.0);
    in.pressure_kpa = TIRE_R(140.0);
    in.drive_torque_nm = TIRE_R(0.0);
    in.drive_torque_valid = false;
    tire_output_t out;
    for (unsigned tick = 1U; tick <= 500U; tick++) {
        if (!wheel.step(in, out)) {
            std::fprintf(stderr, "wheel: tick %u failed\n", tick);
            return 1;
        }
        if ((tick % 100U) == 0U) {
            std::printf("wheel: t %.3f s pull %.1f N vertical %.1f N torque %.1f N m sinkage %.2f mm status %lu\n",
                        static_cast<double>(tick) * static_cast<double>(wheel.tick_s()),
                        static_cast<double>(out.drawbar_pull_n), static_cast<double>(out.vertical_force_n),
                        static_cast<double>(out.wheel_torque_nm), 1000.0 * static_cast<double>(out.sinkage_m),
                        static_cast<unsigned long>(out.status));
        }
    }
    return 0;
}
