/*
 * tire-candecode - decodes a `candump -L` log of the tire-force node's bus
 * into CSV, one row per known frame, with the receiver's E2E verdict:
 *   t_s,message,wheel,e2e,counter,page,signal values (na / err where raw says so)
 * Used by the hardware-in-the-loop tests to read the node's outputs.
 *
 * A line that is not a classic candump -L frame, "(TIME) IFACE ID#DATA"
 * (ID 3 or 8 hex digits, DATA up to 8 bytes in hex or R, optionally " R" /
 * " T" after it), is named on stderr as "stdin:LINE: what" (the first 10),
 * skipped, and makes the exit status 1 once the whole log is decoded.
 *
 * Rows are data frames only: a remote frame ("ID#R", a request that carries
 * no signals and no E2E header) and an error frame (bit 29 of an 8-digit
 * ID) are skipped silently, like another node's frames; they are not bad
 * lines. (A remote frame used to be unpacked as a 0-byte data frame and
 * printed as bad_length.)
 */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "candump.h"
#include "tire_can.h"

#define BAD_LINES_SHOWN 10UL

static const char *const verdicts[TIRE_RX_REASONS] = {"ok", "bad_length", "bad_crc", "repeated", "counter_jump", "unknown"};

static const char usage[] = "usage: tire-candecode [--11bit] [--base-id N] < candump.log\n"
                            "       tire-candecode --encode MESSAGE WHEEL COUNTER VALUE... (na: not available)\n";

/* A whole-string unsigned number (decimal or 0x hex) in 0 .. max. */
static bool parse_uint(const char *text, unsigned long max, unsigned long *value)
{
    char *end = NULL;
    errno = 0;
    if (!isdigit((unsigned char)text[0])) {
        return false;
    }
    const unsigned long v = strtoul(text, &end, 0);
    if (*end != '\0' || errno != 0 || v > max) {
        return false;
    }
    *value = v;
    return true;
}

/* --encode MESSAGE WHEEL COUNTER V...: one frame in cansend syntax (tests
 * craft good frames with it and corrupt them on purpose). */
static int encode(const tire_can_ids_t *ids, int argc, char **argv)
{
    for (unsigned m = 0; m < (unsigned)TIRE_MSG_COUNT; m++) {
        const tire_can_message_t *msg = &tire_can_messages[m];
        if (strcmp(argv[2], msg->name) != 0) {
            continue;
        }
        const unsigned long max_wheel = msg->per_wheel ? (TIRE_CAN_WHEELS - 1U) : 0UL;
        unsigned long wheel = 0;
        unsigned long counter = 0;
        if (!parse_uint(argv[3], max_wheel, &wheel)) {
            fprintf(stderr, "tire-candecode: --encode %s: wheel '%s' is not a number in 0 .. %lu\n", msg->name, argv[3],
                    max_wheel);
            return 2;
        }
        if (!parse_uint(argv[4], 15UL, &counter)) {
            fprintf(stderr, "tire-candecode: --encode %s: counter '%s' is not a number in 0 .. 15\n", msg->name, argv[4]);
            return 2;
        }
        if (argc - 5 > (int)msg->signal_count) {
            fprintf(stderr, "tire-candecode: --encode %s: %d values, the message has %u signals\n", msg->name, argc - 5,
                    (unsigned)msg->signal_count);
            return 2;
        }
        tire_real_t v[TIRE_CAN_SIGNALS_MAX] = {0};
        bool avail[TIRE_CAN_SIGNALS_MAX] = {false};
        for (int s = 0; s + 5 < argc; s++) {
            const char *text = argv[5 + s];
            if (strcmp(text, "na") == 0) {
                continue;
            }
            char *end = NULL;
            const double x = strtod(text, &end); /* nan and inf pack as "error" */
            if (end == text || *end != '\0') {
                fprintf(stderr, "tire-candecode: --encode %s: value '%s' is not a number (or na)\n", msg->name, text);
                return 2;
            }
            v[s] = (tire_real_t)x;
            avail[s] = true;
        }
        uint8_t data[8];
        tire_can_pack(ids, (tire_msg_t)m, (uint32_t)wheel, (uint8_t)counter, 0xFU, v, avail, data, NULL);
        printf("%08X#", (unsigned)tire_can_id(ids, (tire_msg_t)m, (uint32_t)wheel) & 0x1FFFFFFFU);
        for (unsigned k = 0; k < 8; k++) {
            printf("%02X", data[k]);
        }
        printf("\n");
        return 0;
    }
    fprintf(stderr, "tire-candecode: unknown message '%s'\n", argv[2]);
    return 2;
}

int main(int argc, char **argv)
{
    tire_can_ids_t ids;
    tire_can_ids_default(&ids);
    if (argc >= 5 && strcmp(argv[1], "--encode") == 0) {
        return encode(&ids, argc, argv);
    }
    for (int i = 1; i < argc; i++) {
        unsigned long base = 0;
        if (strcmp(argv[i], "--11bit") == 0) {
            ids.j1939 = false;
        } else if (strcmp(argv[i], "--base-id") == 0 && i + 1 < argc) {
            if (!parse_uint(argv[++i], 0x7C0UL, &base)) {
                fprintf(stderr, "tire-candecode: --base-id: '%s' is not a number in 0 .. 0x7C0\n", argv[i]);
                return 2;
            }
            ids.base_id = (uint16_t)base;
        } else if (strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            return 0;
        } else if (strcmp(argv[i], "--base-id") == 0 || strcmp(argv[i], "--encode") == 0) {
            fprintf(stderr, "tire-candecode: %s needs %s\n%s", argv[i],
                    (argv[i][2] == 'b') ? "a value" : "MESSAGE WHEEL COUNTER", usage);
            return 2;
        } else {
            fprintf(stderr, "tire-candecode: unknown option '%s'\n%s", argv[i], usage);
            return 2;
        }
    }
    static tire_e2e_rx_t e2e[TIRE_MSG_COUNT][TIRE_CAN_WHEELS];
    char line[256];
    unsigned long line_no = 0;
    unsigned long bad = 0;
    bool continued = false; /* the rest of an overlong line */
    printf("t_s,message,wheel,e2e,counter,page,v0,v1,v2,v3\n");
    while (fgets(line, sizeof line, stdin) != NULL) {
        const bool whole = (strchr(line, '\n') != NULL) || feof(stdin);
        if (continued) {
            continued = !whole;
            continue;
        }
        line_no++;
        const char *what = NULL;
        candump_frame_t f = {0};
        if (!whole) {
            what = "line longer than 254 characters";
            continued = true;
        } else if (line[strspn(line, " \t\r\n")] == '\0') {
            continue; /* blank */
        } else {
            what = candump_parse_line(line, &f);
        }
        if (what != NULL) {
            bad++;
            if (bad <= BAD_LINES_SHOWN) {
                fprintf(stderr, "tire-candecode: stdin:%lu: %s\n", line_no, what);
            }
            continue;
        }
        if (f.remote || ((f.id & CANDUMP_ERR_FLAG) != 0U)) {
            continue; /* a remote request or an error frame: no signals to decode */
        }
        tire_msg_t msg;
        uint32_t wheel;
        if (!tire_can_classify(&ids, f.id, f.extended, &msg, &wheel)) {
            continue; /* another node's frame */
        }
        tire_real_t v[TIRE_CAN_SIGNALS_MAX];
        tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
        const tire_rx_result_t r = tire_can_unpack(&ids, msg, wheel, f.data, f.dlc, &e2e[msg][wheel], v, st);
        printf("%.6f,%s,%u,%s,%u,%u", f.t_s, tire_can_messages[msg].name, (unsigned)wheel, verdicts[r],
               f.dlc > 1 ? f.data[1] & 0x0FU : 0U, f.dlc > 1 ? (unsigned)(f.data[1] >> 4) : 0U);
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
    if (ferror(stdin)) {
        fprintf(stderr, "tire-candecode: stdin:%lu: %s\n", line_no + 1UL, strerror(errno));
        return 1;
    }
    if (bad > BAD_LINES_SHOWN) {
        fprintf(stderr, "tire-candecode: %lu bad lines in all (the first %lu shown)\n", bad, BAD_LINES_SHOWN);
    }
    return (bad > 0U) ? 1 : 0;
}
