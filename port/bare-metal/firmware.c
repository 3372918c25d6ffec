/*
 * firmware.c - the reference integration's main loop (one model per wheel).
 */
#include "firmware.h"

#include <stddef.h>

#include "tire_lssvm.h"
#include "tire_port.h"

int8_t fw_init(fw_state_t *fw, fw_link_t link)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.tick_s = TIRE_R(0.001) * (tire_real_t)FW_TICK_MS;
    cfg.link = (link == FW_LINK_BASELINE) ? tire_link_linear(&tire_link_table1)
               : (link == FW_LINK_LSSVM)  ? tire_link_lssvm(&tire_lssvm_default)
                                          : tire_link_lssvm_q(&tire_lssvm_default);
    tire_can_ids_default(&fw->ids);
    fw->ticks = 0U;
    fw->rx_accepted = 0U;
    fw->rx_rejected = 0U;
    int8_t rc = TIRE_OK;
    cfg.refresh_s = TIRE_REFRESH_NODE_S;
    cfg.stagger_count = (uint8_t)FW_WHEELS; /* one Jacobian refresh per tick at most */
    for (uint32_t w = 0U; (w < FW_WHEELS) && (rc == TIRE_OK); w++) {
        cfg.stagger_index = (uint8_t)w;
        rc = tire_init(&fw->model[w], &cfg);
        fw->input[w].pressure_kpa = TIRE_R(110.0); /* until the first TireWheelAux */
        fw->input[w].drive_torque_valid = false;
        fw->have_state[w] = false;
        fw->last_state_tick[w] = 0U;
        for (uint32_t k = 0U; k < 2U; k++) {
            fw->rx[w][k].synced = false;
            fw->tx_counter[w][k] = 0U;
        }
    }
    return rc;
}

static void receive(fw_state_t *fw, const tire_port_frame_t *f)
{
    tire_msg_t msg;
    uint32_t w;
    if (!tire_can_classify(&fw->ids, f->id, f->extended, &msg, &w) || (w >= FW_WHEELS) ||
        ((msg != TIRE_MSG_WHEEL_STATE) && (msg != TIRE_MSG_WHEEL_AUX))) {
        fw->rx_rejected++;
        return;
    }
    tire_real_t v[TIRE_CAN_SIGNALS_MAX];
    tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
    const uint32_t k = (msg == TIRE_MSG_WHEEL_AUX) ? 1U : 0U;
    if (tire_can_unpack(&fw->ids, msg, w, f->data, f->dlc, &fw->rx[w][k], v, st) != TIRE_RX_OK) {
        fw->rx_rejected++;
        return;
    }
    fw->rx_accepted++;
    tire_input_t *in = &fw->input[w];
    const tire_real_t nan = tire_nan(); /* error / n-a: the core holds the last value */
    if (k == 0U) {
        in->wheel_speed_radps = (st[0] == TIRE_SIG_VALID) ? v[0] : nan;
        in->ground_speed_mps = (st[1] == TIRE_SIG_VALID) ? v[1] : nan;
        in->load_n = (st[2] == TIRE_SIG_VALID) ? v[2] : nan;
        fw->last_state_tick[w] = fw->ticks;
        fw->have_state[w] = true;
    } else {
        in->drive_torque_valid = (st[0] == TIRE_SIG_VALID);
        in->drive_torque_nm = v[0];
        if (st[1] == TIRE_SIG_VALID) {
            in->pressure_kpa = v[1];
        }
    }
}

static void send(fw_state_t *fw, uint32_t w, bool stale)
{
    const tire_output_t *o = &fw->output[w];
    const bool avail[4] = {!stale, !stale, !stale, true};
    const tire_real_t forces[3] = {o->drawbar_pull_n, o->vertical_force_n, o->wheel_torque_nm};
    const tire_real_t res[4] = {o->rolling_resistance_torque_nm, o->sinkage_m, o->slip,
                                stale ? (tire_real_t)TIRE_CAN_STATUS_STALE : TIRE_R(0.0)};
    tire_port_frame_t f;
    f.extended = fw->ids.j1939;
    f.dlc = TIRE_CAN_DLC;
    f.id = tire_can_id(&fw->ids, TIRE_MSG_FORCES, w);
    tire_can_pack(&fw->ids, TIRE_MSG_FORCES, w, fw->tx_counter[w][0]++, 0xFU, forces, avail, f.data, NULL);
    (void)tire_port_can_send(&f); /* a full mailbox loses this cycle's value, the next one is fresh */
    f.id = tire_can_id(&fw->ids, TIRE_MSG_RESISTANCE, w);
    tire_can_pack(&fw->ids, TIRE_MSG_RESISTANCE, w, fw->tx_counter[w][1]++, 0xFU, res, avail, f.data, NULL);
    (void)tire_port_can_send(&f);
}

void fw_tick(fw_state_t *fw)
{
    tire_port_frame_t f;
    fw->ticks++;
    while (tire_port_can_receive(&f)) {
        receive(fw, &f);
    }
    const bool out = (fw->ticks % FW_OUT_TICKS) == 0U;
    for (uint32_t w = 0U; w < FW_WHEELS; w++) {
        const bool stale = !fw->have_state[w] || ((fw->ticks - fw->last_state_tick[w]) > FW_STALE_TICKS);
        if (!stale) {
            (void)tire_step(&fw->model[w], &fw->input[w], &fw->output[w]);
        }
        if (out) {
            send(fw, w, stale);
        }
    }
    tire_port_watchdog_kick();
}
