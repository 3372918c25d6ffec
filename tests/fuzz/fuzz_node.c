/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the portable node (core/tire_node.h). The input is a
 * program: frames (arbitrary identifiers, lengths and payloads, Address
 * Claimed and Requests among them), soil-set halves with arbitrary raw
 * values but a good CRC (so that the set checks, not the E2E check, judge
 * them), runs of ticks, and transmits whose frames the controller takes,
 * refuses or loses. Invariants (J1939-81 and the node's contract): no frame
 * but the claim while the claim does not stand; every other frame from the
 * address the node holds; the address is 254 exactly when the node cannot
 * claim; every output value that is sent decodes to a finite number; the
 * soil-set counters never go back, SoilSetResult is one of its codes and
 * ActiveSoil a preset or the soil set's 256. tests/fuzz/run.sh builds it
 * twice: the float node, and the integer node (node_q, TIRE_NODE_Q=1). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "tire_can.h"
#include "tire_j1939.h"
#include "math/tire_math.h"
#include "tire_node.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static tire_node_t node;
static tire_node_tx_t answer;

static uint32_t value(tire_node_value_t v)
{
    uint32_t x = 0U;
    (void)tire_node_value(&node, v, &x);
    return x;
}

static tire_node_tx_t check(void *context, const tire_can_frame_t *f)
{
    (void)context;
    const tire_j1939_state_t state = tire_node_claim_state(&node);
    uint32_t sa = 0;
    const bool j1939 = (tire_node_value(&node, TIRE_NODE_SOURCE_ADDRESS, &sa) == TIRE_OK);
    uint64_t name = 0;
    if (f->dlc != 8U) {
        abort();
    }
    if (j1939 && (tire_j1939_claimed_name(f, &name) == TIRE_OK)) {
        if ((f->id & 0xFFU) != sa) {
            abort(); /* a claim from an address the node does not hold */
        }
        return answer;
    }
    if (j1939 && (state != TIRE_J1939_CLAIMED || (f->id & 0xFFU) != sa || sa >= TIRE_J1939_ADDRESS_NULL)) {
        abort(); /* traffic before the claim stands, or from another address */
    }
    tire_can_ids_t ids;
    tire_can_ids_default(&ids);
    ids.j1939 = f->extended;
    ids.base_id = node.config.ids.base_id;
    tire_msg_t msg;
    uint32_t wheel;
    if ((tire_can_classify(&ids, f->id, f->extended, &msg, &wheel) != TIRE_OK) || !tire_can_messages[msg].node_to_vehicle) {
        abort(); /* the node sends only its own messages */
    }
    tire_e2e_rx_t e2e = {false, 0};
    tire_real_t v[TIRE_CAN_SIGNALS_MAX];
    tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
    if (tire_can_unpack(&ids, msg, wheel, f->data, f->dlc, &e2e, v, st) != TIRE_OK) {
        abort();
    }
    for (unsigned s = 0; s < tire_can_messages[msg].signal_count; s++) {
        if (!tire_isfinite(v[s])) {
            abort();
        }
    }
    return answer;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2U) {
        return 0;
    }
    tire_node_config_t c;
    tire_node_config_default(&c);
    c.wheels = (uint8_t)(1U + (data[0] & 3U));
    c.ids.j1939 = (data[0] & 4U) == 0U;
    c.name.arbitrary_address_capable = (data[0] & 8U) == 0U;
    c.vehicle_sa_count = (data[0] & 16U) ? 1U : 0U;
    c.vehicle_sa[0] = 0x27U;
    c.ids.source_address = (uint8_t)(data[1] % TIRE_J1939_ADDRESS_NULL);
    if (tire_node_init(&node, &c) != TIRE_OK) {
        abort();
    }
    data += 2;
    size -= 2;
    uint32_t sets_seen = 0U;
    while (size > 0U) {
        const uint8_t op = data[0];
        data++;
        size--;
        if ((op & 0x83U) == 0x81U && size >= 7U) { /* a soil-set half: raw values and counter from the input */
            const tire_msg_t msg = ((op & 4U) != 0U) ? TIRE_MSG_SOIL_SHEAR : TIRE_MSG_SOIL_SINKAGE;
            uint32_t raw[3];
            for (unsigned k = 0; k < 3U; k++) {
                raw[k] = (uint32_t)data[1U + 2U * k] | ((uint32_t)data[2U + 2U * k] << 8U);
            }
            tire_can_ids_t ids = node.config.ids;
            ids.source_address = 0x27U;
            tire_can_frame_t f;
            f.id = (uint32_t)tire_can_id(&ids, msg, 0U);
            f.extended = ids.j1939;
            f.dlc = 8U;
            (void)tire_can_pack_raw(&ids, msg, 0U, data[0], 0xFU, raw, f.data);
            (void)tire_node_receive(&node, &f, NULL);
            data += 7;
            size -= 7;
        } else if ((op & 3U) <= 1U && size >= 14U) { /* a frame */
            tire_can_frame_t f;
            memcpy(&f.id, data, 4);
            f.extended = (data[4] & 1U) != 0U;
            f.id &= f.extended ? 0x1FFFFFFFU : 0x7FFU;
            if ((data[4] & 2U) != 0U) { /* often network management, so the claim is exercised */
                f.id = (f.id & 0xFF00FFFFU) | (((data[4] & 4U) != 0U ? 0xEEU : 0xEAU) << 16U);
                f.extended = true;
            }
            f.dlc = data[5] % 9U;
            memcpy(f.data, data + 6, 8);
            (void)tire_node_receive(&node, &f, NULL);
            data += 14;
            size -= 14;
        } else if ((op & 3U) == 2U) { /* a run of ticks */
            for (unsigned k = 0; k < (op >> 2); k++) {
                (void)tire_node_tick(&node);
                answer = TIRE_NODE_TX_SENT;
                tire_node_transmit(&node, check, NULL);
            }
        } else { /* a transmit the controller takes, refuses or loses */
            answer = (tire_node_tx_t)((op >> 2) % 3U);
            tire_node_transmit(&node, check, NULL);
        }
        uint32_t sa = 0;
        if ((tire_node_value(&node, TIRE_NODE_SOURCE_ADDRESS, &sa) == TIRE_OK) &&
            ((sa == TIRE_J1939_ADDRESS_NULL) != (tire_node_claim_state(&node) == TIRE_J1939_CANNOT_CLAIM))) {
            abort();
        }
        const uint32_t sets = value(TIRE_NODE_SOIL_SETS_ACCEPTED) + value(TIRE_NODE_SOIL_SETS_REJECTED);
        const uint32_t soil = value(TIRE_NODE_SOIL_ID);
        if ((sets < sets_seen) || (value(TIRE_NODE_SOIL_SET_RESULT) > TIRE_NODE_SOIL_SET_INCOMPLETE) ||
            ((soil >= (uint32_t)TIRE_SOIL_COUNT) && (soil != TIRE_NODE_SOIL_CUSTOM))) {
            abort(); /* a soil-set counter went back, or an outcome or active soil the node does not have */
        }
        sets_seen = sets;
    }
    return 0;
}
