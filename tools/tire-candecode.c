/*
 * tire-candecode - decodes a `candump -L` log of the tire-force node's bus
 * into CSV, one row per known frame, with the receiver's E2E verdict:
 *   t_s,message,wheel,e2e,counter,page,signal values (na / err where raw says so)
 * Used by the hardware-in-the-loop tests to read the node's outputs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tire_can.h"

static const char *const verdicts[TIRE_RX_REASONS] = {"ok", "bad_length", "bad_crc", "repeated", "counter_jump", "unknown"};

int main(int argc, char **argv)
{
    tire_can_ids_t ids;
    tire_can_ids_default(&ids);
    /* --encode MESSAGE WHEEL COUNTER V...: one frame in cansend syntax (tests
     * craft good frames with it and corrupt them on purpose). */
    if (argc >= 5 && strcmp(argv[1], "--encode") == 0) {
        for (unsigned m = 0; m < (unsigned)TIRE_MSG_COUNT; m++) {
            if (strcmp(argv[2], tire_can_messages[m].name) == 0) {
                tire_real_t v[TIRE_CAN_SIGNALS_MAX] = {0};
                bool avail[TIRE_CAN_SIGNALS_MAX];
                for (unsigned s = 0; s < TIRE_CAN_SIGNALS_MAX; s++) {
                    avail[s] = (5 + (int)s < argc) && strcmp(argv[5 + s], "na") != 0;
                    v[s] = avail[s] ? (tire_real_t)strtod(argv[5 + s], NULL) : TIRE_R(0.0);
                }
                const uint32_t wheel = (uint32_t)strtoul(argv[3], NULL, 0);
                uint8_t data[8];
                tire_can_pack(&ids, (tire_msg_t)m, wheel, (uint8_t)strtoul(argv[4], NULL, 0), 0xFU, v, avail, data, NULL);
                printf("%08X#", (unsigned)tire_can_id(&ids, (tire_msg_t)m, wheel) & 0x1FFFFFFFU);
                for (unsigned k = 0; k < 8; k++) {
                    printf("%02X", data[k]);
                }
                printf("\n");
                return 0;
            }
        }
        fprintf(stderr, "tire-candecode: unknown message '%s'\n", argv[2]);
        return 2;
    }
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--11bit") == 0) {
            ids.j1939 = false;
        } else if (strcmp(argv[i], "--base-id") == 0 && i + 1 < argc) {
            ids.base_id = (uint16_t)strtoul(argv[++i], NULL, 0);
        } else {
            fprintf(stderr, "usage: tire-candecode [--11bit] [--base-id N] < candump.log\n"
                            "       tire-candecode --encode MESSAGE WHEEL COUNTER VALUE... (na: not available)\n");
            return 2;
        }
    }
    static tire_e2e_rx_t e2e[TIRE_MSG_COUNT][TIRE_CAN_WHEELS];
    char line[256];
    printf("t_s,message,wheel,e2e,counter,page,v0,v1,v2,v3\n");
    while (fgets(line, sizeof line, stdin) != NULL) {
        double t = 0.0;
        char iface[32];
        char frame[64];
        if (sscanf(line, " (%lf) %31s %63s", &t, iface, frame) != 3) {
            continue;
        }
        char *hash = strchr(frame, '#');
        if (hash == NULL) {
            continue;
        }
        *hash = '\0';
        const bool ext = strlen(frame) > 3U;
        const uint32_t id = (uint32_t)strtoul(frame, NULL, 16);
        uint8_t data[8];
        uint8_t dlc = 0;
        for (const char *p = hash + 1; p[0] != '\0' && p[1] != '\0' && p[0] != '\n' && dlc < 8U; p += 2) {
            char hex[3] = {p[0], p[1], '\0'};
            data[dlc++] = (uint8_t)strtoul(hex, NULL, 16);
        }
        tire_msg_t msg;
        uint32_t wheel;
        if (!tire_can_classify(&ids, id, ext, &msg, &wheel)) {
            continue;
        }
        tire_real_t v[TIRE_CAN_SIGNALS_MAX];
        tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
        const tire_rx_result_t r = tire_can_unpack(&ids, msg, wheel, data, dlc, &e2e[msg][wheel], v, st);
        printf("%.6f,%s,%u,%s,%u,%u", t, tire_can_messages[msg].name, (unsigned)wheel, verdicts[r],
               dlc > 1 ? data[1] & 0x0FU : 0U, dlc > 1 ? (unsigned)(data[1] >> 4) : 0U);
        for (unsigned s = 0; s < 4; s++) {
            if (r != TIRE_RX_OK || s >= tire_can_messages[msg].signal_count) {
                printf(",");
            } else if (st[s] == TIRE_SIG_VALID) {
                printf(",%.6g", (double)v[s]);
            } else {
                printf(",%s", st[s] == TIRE_SIG_ERROR ? "err" : "na");
            }
        }
        printf("\n");
    }
    return 0;
}
