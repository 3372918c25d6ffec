/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the CAN frame decoder. Arbitrary identifiers, lengths
 * and payloads through classify and unpack, with E2E state kept across
 * frames; accepted frames must decode to finite values. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "tire_can.h"
#include "math/tire_math.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static tire_e2e_rx_t e2e[TIRE_MSG_COUNT][TIRE_CAN_WHEELS];
    tire_can_ids_t ids;
    tire_can_ids_default(&ids);
    while (size >= 6U) {
        uint32_t id;
        memcpy(&id, data, 4);
        const bool ext = (data[4] & 1U) != 0U;
        ids.j1939 = (data[4] & 2U) == 0U;
        const uint8_t dlc = data[5] & 0x0FU;
        data += 6;
        size -= 6;
        uint8_t payload[8] = {0};
        const size_t take = (size < 8U) ? size : 8U;
        memcpy(payload, data, take);
        data += take;
        size -= take;
        tire_msg_t msg;
        uint32_t wheel;
        id &= ext ? 0x1FFFFFFFU : 0x7FFU;
        if (tire_can_classify(&ids, id, ext, &msg, &wheel) == TIRE_OK) {
            if (msg >= TIRE_MSG_COUNT || wheel >= TIRE_CAN_WHEELS) {
                abort();
            }
            tire_real_t v[TIRE_CAN_SIGNALS_MAX];
            tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
            if (tire_can_unpack(&ids, msg, wheel, payload, dlc, &e2e[msg][wheel], v, st) == TIRE_OK) {
                for (unsigned s = 0; s < tire_can_messages[msg].signal_count; s++) {
                    if (!tire_isfinite(v[s])) {
                        abort();
                    }
                }
            }
        }
    }
    return 0;
}
