/* SPDX-License-Identifier: MIT */
/*
 * bench_main.c - per-tick cost on the emulated target, counted in
 * instructions: run under `qemu-system-arm -icount shift=0`, where virtual
 * time advances one step per instruction, and read SysTick, calibrated
 * against a loop of known length. Prints instructions per call for the SD
 * map, the soil quadrature and the step's LU, per tire_step of one wheel,
 * per tick of the core alone for 4 wheels (refresh periods, tick lengths),
 * per whole firmware tick (4 wheels, CAN included) and per call of the
 * other public functions (the costs the core's headers quote).
 */
#include <stdio.h>

#include "firmware.h"
#include "tire_j1939.h"
#include "tire_lssvm.h"
#include "tire_node.h"
#include "tire_port.h"
#include "soil/tire_terrain.h"
#include "math/tire_linsolve.h"
#include "math/tire_math.h"
#include "golden_scenario.h"
#include "bench_clock.h"
#include "bench_fw.h"

static fw_state_t fw;


static double per_call(uint64_t c, uint32_t calls, double instr_per_count)
{
    return (double)c * instr_per_count / (double)calls;
}

/* Instructions per call of stmt over 200 calls, the loop included (as every
 * per-call figure here). */
#define PER_CALL(out, stmt)                                                   \
    do {                                                                      \
        const uint64_t start_ = bench_clock_counts();                         \
        for (uint32_t k = 0U; k < 200U; k++) {                                \
            stmt;                                                             \
        }                                                                     \
        (out) = per_call(bench_clock_counts() - start_, 200U, instr_per_count); \
    } while (0)

/* The public functions no other figure covers, each on a typical call:
 * the model's configuration calls and queries, the identifiers, the J1939
 * claim, and the node's receive path and queries. */
static tire_model_t api_model;
static tire_node_t api_node;
/* A controller that is always busy: the node keeps every frame queued. */
static tire_node_tx_t api_busy(void *context, const tire_can_frame_t *frame)
{
    (void)context;
    (void)frame;
    return TIRE_NODE_TX_BUSY;
}
static void api_costs(double instr_per_count)
{
    double c[22];
    tire_config_t cfg;
    tire_input_t in;
    tire_output_t out;
    tire_link_state_t ls;
    PER_CALL(c[0], tire_config_default(&cfg));
    PER_CALL(c[1], (void)tire_init(&api_model, &cfg));
    PER_CALL(c[2], (void)tire_set_soil(&api_model, tire_soil_preset((tire_soil_id_t)(k % 5U))));
    PER_CALL(c[3], (void)tire_set_link(&api_model, cfg.link));
    PER_CALL(c[4], (void)tire_input_from_slip(&api_model, TIRE_R(2.0), TIRE_R(0.15), TIRE_R(4000.0), TIRE_R(140.0), &in));
    PER_CALL(c[5], (void)tire_link_state_now(&api_model, &ls));
    PER_CALL(c[6], (void)tire_soil_check(&cfg.soil));
    PER_CALL(c[7], (void)tire_rigid_equilibrium(&cfg.wheel, &cfg.soil, TIRE_R(4000.0) + (tire_real_t)k, TIRE_R(0.15), &out));
    tire_can_ids_t ids;
    tire_can_ids_default(&ids);
    tire_msg_t msg;
    uint32_t wheel;
    const uint32_t command_id = (uint32_t)tire_can_id(&ids, (tire_msg_t)((uint32_t)TIRE_MSG_COUNT - 1U), 0U); /* the last of the table: the longest search */
    PER_CALL(c[8], (void)tire_can_id(&ids, (tire_msg_t)(k % (uint32_t)TIRE_MSG_COUNT), k % 4U));
    PER_CALL(c[9], (void)tire_can_classify(&ids, command_id, true, &msg, &wheel));
    tire_j1939_name_t name;
    tire_j1939_name_default(&name);
    tire_j1939_t claim;
    tire_can_frame_t frame;
    PER_CALL(c[10], (void)tire_j1939_start(&claim, &name, 0x8AU, 0U));
    tire_j1939_address_claimed_frame(tire_j1939_name_pack(&name) + 1U, 0x8BU, &frame); /* another node's claim */
    PER_CALL(c[11], (void)tire_j1939_receive(&claim, &frame, k));
    PER_CALL(c[12], (void)tire_j1939_due(&claim, k, &frame));
    PER_CALL(c[13], (void)tire_j1939_stands(&claim, k));
    uint64_t claimed = 0U;
    PER_CALL(c[17], tire_j1939_address_claimed_frame(claimed + k, 0x8BU, &frame));
    PER_CALL(c[18], (void)tire_j1939_claimed_name(&frame, &claimed));
    /* the node: an accepted TireWheelState each call (16 frames, counters in sequence) */
    tire_node_config_t ncfg;
    PER_CALL(c[19], tire_node_config_default(&ncfg));
    PER_CALL(c[14], (void)tire_node_init(&api_node, &ncfg));
    tire_can_ids_t vehicle = ids;
    vehicle.source_address = 0x03U;
    tire_can_frame_t frames[16];
    const tire_real_t state[3] = {TIRE_R(3.9), TIRE_R(2.0), TIRE_R(4000.0)};
    for (uint32_t n = 0U; n < 16U; n++) {
        frames[n].id = (uint32_t)tire_can_id(&vehicle, TIRE_MSG_WHEEL_STATE, 0U);
        frames[n].extended = true;
        frames[n].dlc = TIRE_CAN_DLC;
        (void)tire_can_pack(&vehicle, TIRE_MSG_WHEEL_STATE, 0U, (uint8_t)n, 0xFU, state, NULL, frames[n].data, NULL);
    }
    PER_CALL(c[15], (void)tire_node_receive(&api_node, &frames[k % 16U], NULL));
    uint32_t value;
    PER_CALL(c[16], (void)tire_node_value(&api_node, (tire_node_value_t)(k % (uint32_t)TIRE_NODE_VALUES), &value));
    tire_node_wheel_report_t report;
    PER_CALL(c[20], (void)tire_node_wheel_report(&api_node, k % 4U, &report));
    PER_CALL(c[21], tire_node_transmit(&api_node, api_busy, NULL)); /* the claim due, nothing else queued */
    printf("bench: API per call: config_default %.0f, init %.0f, set_soil %.0f, set_link %.0f, input_from_slip %.0f, "
           "link_state_now %.0f, soil_check %.0f, rigid_equilibrium %.0f, can_id %.0f, can_classify %.0f, "
           "j1939_start %.0f, j1939_receive %.0f, j1939_due %.0f, j1939_stands %.0f, node_init %.0f, node_receive %.0f, "
           "node_value %.0f, j1939_address_claimed_frame %.0f, j1939_claimed_name %.0f, node_config_default %.0f, "
           "node_wheel_report %.0f, node_transmit %.0f\n",
           c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10], c[11], c[12], c[13], c[14], c[15], c[16],
           c[17], c[18], c[19], c[20], c[21]);
}

/* The committed links, in the bench's order. */
static const char *const link_names[3] = {"baseline", "lssvm", "lssvm_q"};

static tire_link_t link_of(unsigned l)
{
    return (l == 0U) ? tire_link_linear(&tire_link_table1)
           : (l == 1U) ? tire_link_lssvm(&tire_lssvm_default)
                       : tire_link_lssvm_fixed(&tire_lssvm_default);
}

/* The core alone on the golden scenario (0.6 s of the field pass, 4 wheels,
 * 10 ms frames held), at a tick of tick_ms: 4 x tire_step per tick, the
 * wheels staggered as a 4-wheel node does (docs/design.md "Refresh
 * schedule"); instructions per tick on average and in the worst tick, after
 * the first 50 ms (placement and the first frames). */
static tire_model_t core_models[4];

static void core_ticks(unsigned l, unsigned tick_ms, tire_real_t refresh_s, double instr_per_count, double *mean,
                       double *worst_out)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.link = link_of(l);
    cfg.tick_s = (tire_real_t)tick_ms / TIRE_R(1000.0); /* 10 ms exactly as TIRE_R(0.01), the longest tick */
    cfg.refresh_s = refresh_s;
    cfg.stagger_count = 4U;
    tire_input_t in[4];
    for (unsigned w = 0; w < 4U; w++) {
        cfg.stagger_index = (uint8_t)w;
        if (tire_init(&core_models[w], &cfg) != TIRE_OK) {
            printf("bench: tire_init rejected the configuration\n");
        }
        in[w].drive_torque_valid = false;
        in[w].drive_torque_nm = TIRE_R(0.0);
    }
    unsigned row = 0;
    uint64_t total = 0U;
    uint64_t worst = 0U;
    unsigned counted = 0;
    for (unsigned now_ms = tick_ms; now_ms <= 600U; now_ms += tick_ms) {
        while ((row < GOLDEN_ROWS) && (golden_rows[row].tick <= now_ms)) {
            const golden_row_t *r = &golden_rows[row++]; /* raw values, as the node would unpack them */
            const tire_can_signal_t *state = tire_can_messages[TIRE_MSG_WHEEL_STATE].signals;
            in[r->wheel].wheel_speed_radps = tire_can_physical(&state[0], r->omega);
            in[r->wheel].ground_speed_mps = tire_can_physical(&state[1], r->v);
            in[r->wheel].load_n = tire_can_physical(&state[2], r->load);
            in[r->wheel].pressure_kpa = tire_can_physical(&tire_can_messages[TIRE_MSG_WHEEL_AUX].signals[1], r->pressure);
        }
        const uint64_t t0 = bench_clock_counts();
        for (unsigned w = 0; w < 4U; w++) {
            tire_output_t o;
            (void)tire_step(&core_models[w], &in[w], &o);
        }
        const uint64_t c = bench_clock_counts() - t0;
        if (now_ms > 50U) {
            total += c;
            worst = (c > worst) ? c : worst;
            counted++;
        }
    }
    *mean = per_call(total, counted, instr_per_count);
    *worst_out = per_call(worst, 1U, instr_per_count);
}

int main(void)
{
    const uint64_t cal = bench_clock_start();
    const double instr_per_count = (double)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS / (double)cal;
    printf("bench: calibration: %lu instructions = %lu SysTick counts\n",
           (unsigned long)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS, (unsigned long)cal);
    uint64_t t0;

    /* the SD map alone: LSSVM float and fixed, value + Jacobian and value only */
    tire_real_t x[7] = {TIRE_R(0.001), TIRE_R(0.015), TIRE_R(-0.01), TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0), TIRE_R(140.0)};
    tire_real_t y[3];
    tire_real_t jac[3][7];
    int32_t xq[7] = {16777, 251658, -167772, 0, 0, 0, 35840};
    int32_t yq[3];
    int32_t jq[3][7];
    uint32_t st;
    double eval_f[2];
    double eval_q[2];
    for (unsigned with_jac = 0; with_jac < 2U; with_jac++) {
        t0 = bench_clock_counts();
        for (uint32_t k = 0; k < 200U; k++) {
            x[0] = TIRE_R(0.001) + (TIRE_R(1e-6) * (tire_real_t)k);
            (void)tire_lssvm_eval(&tire_lssvm_default, x, y, (with_jac != 0U) ? jac : NULL, &st);
        }
        eval_f[with_jac] = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
        t0 = bench_clock_counts();
        for (uint32_t k = 0; k < 200U; k++) {
            xq[0] = 16777 + (int32_t)k;
            (void)tire_lssvm_eval_q(&tire_lssvm_default, xq, yq, (with_jac != 0U) ? jq : NULL, &st);
        }
        eval_q[with_jac] = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
    }
    /* the soil quadrature alone, forces only and with the partials a refresh needs */
    tire_config_t cfg;
    tire_config_default(&cfg);
    tire_terrain_forces_t tf;
    tire_soil_consts_t consts;
    tire_soil_consts(&cfg.wheel, &cfg.soil, &consts);
    double soil[2];
    for (unsigned partials = 0; partials < 2U; partials++) {
        t0 = bench_clock_counts();
        for (uint32_t k = 0; k < 200U; k++) {
            tire_terrain_forces(&consts, TIRE_R(0.02) + (TIRE_R(1e-6) * (tire_real_t)k), TIRE_R(0.15), partials != 0U, &tf);
        }
        soil[partials] = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
    }
    /* the refresh's 5 x 5 factorisation (matrix fill included) and a step's solve */
    tire_real_t sm[5][5];
    uint8_t perm[5];
    tire_real_t bv[5] = {TIRE_R(0.0)};
    tire_real_t xv[5];
    t0 = bench_clock_counts();
    for (uint32_t k = 0; k < 200U; k++) {
        for (uint32_t r = 0; r < 5U; r++) {
            for (uint32_t c = 0; c < 5U; c++) {
                sm[r][c] = (r == c) ? TIRE_R(2.0) : TIRE_R(0.1) * (tire_real_t)(r + c + k);
            }
        }
        (void)tire_lu_factor(sm, perm);
    }
    const double lu_factor = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
    t0 = bench_clock_counts();
    for (uint32_t k = 0; k < 200U; k++) {
        bv[k % 5U] = (tire_real_t)k;
        tire_lu_solve(sm, perm, bv, xv);
    }
    const double lu_solve = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
    printf("bench: instructions per call: lssvm_eval %.0f, lssvm_eval_q %.0f, terrain %.0f (%lu support vectors)\n",
           eval_f[1], eval_q[1], soil[1], (unsigned long)tire_lssvm_default.sv_count);
    printf("bench: instructions per call, between refreshes: lssvm value %.0f, lssvm_q value %.0f, terrain forces %.0f, "
           "lu solve %.0f; lu factor %.0f\n",
           eval_f[0], eval_q[0], soil[0], lu_solve, lu_factor);
    /* the CAN work of a frame (core/tire_can.c): TireForces packed, the
     * same frame unpacked with its end-to-end checks, the CRC-8 alone */
    {
        tire_can_ids_t ids;
        tire_can_ids_default(&ids);
        const tire_real_t forces[3] = {TIRE_R(812.0), TIRE_R(4125.0), TIRE_R(-340.0)};
        uint8_t data[TIRE_CAN_DLC];
        t0 = bench_clock_counts();
        for (uint32_t k = 0; k < 200U; k++) {
            (void)tire_can_pack(&ids, TIRE_MSG_FORCES, k % 4U, (uint8_t)(k & 0x0FU), 0xFU, forces, NULL, data, NULL);
        }
        const double pack = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
        tire_real_t values[TIRE_CAN_SIGNALS_MAX];
        tire_sig_state_t states[TIRE_CAN_SIGNALS_MAX];
        t0 = bench_clock_counts();
        for (uint32_t k = 0; k < 200U; k++) {
            tire_e2e_rx_t e2e = {false, 0U};
            (void)tire_can_unpack(&ids, TIRE_MSG_FORCES, 3U, data, TIRE_CAN_DLC, &e2e, values, states);
        }
        const double unpack = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
        uint8_t covered[9] = {0U}; /* what a frame's CRC covers: the data ID and payload bytes 1-7 */
        t0 = bench_clock_counts();
        for (uint32_t k = 0; k < 200U; k++) {
            covered[2] = (uint8_t)k;
            (void)tire_crc8(covered, sizeof covered); /* in another unit: not optimised away */
        }
        const double crc8 = per_call(bench_clock_counts() - t0, 200U, instr_per_count);
        printf("bench: CAN per frame: pack %.0f, unpack %.0f, CRC %.0f of each\n", pack, unpack, crc8);
    }
    api_costs(instr_per_count);
    /* one wheel's tire_step on steady inputs, without a refresh and with one
     * every tick; the rigid contact, then the flexible one (flattened at 4 kN
     * and 140 kPa on LETE: its critical pressure is about 275 kPa) */
    for (unsigned lc = 0; lc < 6U; lc++) {
        const unsigned l = lc % 3U;
        const bool flexible = lc >= 3U;
        double step[2];
        for (unsigned every = 0; every < 2U; every++) {
            tire_config_t c1;
            tire_config_default(&c1);
            c1.link = link_of(l);
            c1.refresh_s = (every != 0U) ? TIRE_R(0.0) : TIRE_R(60.0);
            c1.contact = (uint8_t)(flexible ? TIRE_CONTACT_FLEXIBLE : TIRE_CONTACT_RIGID);
            static tire_model_t m1;
            tire_input_t in1;
            tire_output_t o1;
            (void)tire_init(&m1, &c1);
            (void)tire_input_from_slip(&m1, TIRE_R(2.0), TIRE_R(0.15), TIRE_R(4000.0), TIRE_R(140.0), &in1);
            for (unsigned k = 0; k < 20U; k++) {
                (void)tire_step(&m1, &in1, &o1);
            }
            t0 = bench_clock_counts();
            for (unsigned k = 0; k < 100U; k++) {
                (void)tire_step(&m1, &in1, &o1);
            }
            step[every] = per_call(bench_clock_counts() - t0, 100U, instr_per_count);
        }
        printf("bench: tire_step, 1 wheel, %s link%s: without refresh %.0f, with refresh %.0f\n", link_names[l],
               flexible ? ", flexible contact" : "", step[0], step[1]);
    }
    /* the core alone, 4 wheels: refresh periods at 1 ms, the node's period at
     * the other ticks */
    static const struct {
        unsigned tick_ms;
        double refresh_s;
        const char *what;
    } runs[] = {{1U, 0.0, "every tick"}, {1U, 0.004, "4 ms"}, {1U, 0.008, "8 ms"}, {1U, 0.016, "16 ms"},
                {2U, 0.0, "every tick"}, {2U, 0.008, "8 ms"}, {2U, 0.016, "16 ms"}, {5U, 0.0, "every tick"},
                {5U, 0.008, "8 ms"},      {5U, 0.016, "16 ms"},
                {10U, 0.008, "8 ms"}, {10U, 0.016, "16 ms"}};
    for (unsigned l = 0; l < 3U; l++) {
        for (unsigned p = 0; p < sizeof runs / sizeof runs[0]; p++) {
            double mean = 0.0;
            double worst = 0.0;
            core_ticks(l, runs[p].tick_ms, (tire_real_t)runs[p].refresh_s, instr_per_count, &mean, &worst);
            printf("bench: core, 4 wheels, %s link, tick %u ms, refresh %s: mean %.0f, worst %.0f\n", link_names[l],
                   runs[p].tick_ms, runs[p].what, mean, worst);
            /* the accuracy-cost front's cost axis (make bench) */
            printf("bench: core per wheel-ms tick %u refresh %.0f link %s: %.0f\n", runs[p].tick_ms,
                   runs[p].refresh_s * 1000.0, link_names[l], mean / (4.0 * (double)runs[p].tick_ms));
        }
    }
    /* whole firmware ticks, 4 wheels, on the golden scenario in its steady
     * state (bench_fw.h) */
    static const fw_link_t links[3] = {FW_LINK_BASELINE, FW_LINK_LSSVM, FW_LINK_LSSVM_Q};
    for (unsigned l = 0; l < 3U; l++) {
        bench_fw_counts_t fc;
        bench_fw_ticks(&fw, links[l], &fc);
        const double per_tick = per_call(fc.total, fc.ticks, instr_per_count);
        printf("bench: firmware tick %lu ms, %s link\n", (unsigned long)fc.tick_ms, link_names[l]);
        printf("bench: instructions per tick, %u wheels, %s link: %.0f\n", (unsigned)FW_WHEELS, link_names[l], per_tick);
        printf("bench: instructions per wheel per ms, %s link: %.0f\n", link_names[l],
               per_tick / ((double)FW_WHEELS * (double)fc.tick_ms));
        printf("bench: worst tick, %u wheels, %s link: %.0f\n", (unsigned)FW_WHEELS, link_names[l],
               per_call(fc.worst, 1U, instr_per_count));
        printf("bench: worst 10 ms cycle / mean, %s link: %.3f\n", link_names[l],
               (double)fc.worst_cycle * (double)fc.ticks / ((double)fc.total * (double)fc.phases));
        printf("bench: tick by phase in the 10 ms frame cycle, %u wheels, %s link:", (unsigned)FW_WHEELS, link_names[l]);
        for (unsigned k = 0; k < fc.phases; k++) {
            printf(" %.0f", per_call(fc.by_phase[k], fc.ticks / fc.phases, instr_per_count));
        }
        printf("\n");
    }
    return 0;
}
