/* SPDX-License-Identifier: MIT */
/*
 * tireplay - plays a vehicle-mode scenario CSV (tools/scenario.h) onto a CAN
 * bus as TireWheelState and TireWheelAux frames, with alive counters and
 * CRC, at the scenario's timing (absolute CLOCK_MONOTONIC deadlines); the
 * frames of one time in one sendmmsg.
 */
#define _GNU_SOURCE

#include <errno.h>
#include <linux/can.h>
#include <net/if.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "can_options.h"
#include "scenario.h"
#include "tire_can.h"

static const char usage[] =
    "usage: tireplay --scenario FILE [--iface NAME] [--ids j1939|11bit] [--sa N] [--base-id N]\n"
    "  --scenario FILE   t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm\n"
    "  --iface NAME      CAN interface (default vcan0)\n"
    "  --ids             identifier scheme of the node (default j1939)\n"
    "  --sa N            J1939 source address of the player, the vehicle (default 0x27)\n"
    "  --base-id N       11-bit scheme: the node's first identifier, 0 .. 0x7C0 (default 0x300)\n"
    "  --dump FILE       no bus: write the frames as a candump -L log at the scenario's times\n"
    "                    (- for stdout), for tirenode --replay\n";

static const char *const can_opts[] = {"--ids", "--sa", "--base-id", NULL};

#define BATCH_ROWS 16U /* rows of one time sent together (4 wheels in a scenario) */

int main(int argc, char **argv)
{
    const char *scenario = NULL;
    const char *iface = "vcan0";
    const char *dump = NULL;
    can_options_t can;
    can_options_default(&can);
    can.ids.source_address = CAN_OPTIONS_VEHICLE_SA;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            return 0;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "tireplay: option '%s' needs a value\n%s", argv[i], usage);
            return 2;
        }
        const char *opt = argv[i];
        const char *val = argv[++i];
        if (can_option("tireplay", can_opts, opt, val, &can)) {
            continue;
        }
        if (strcmp(opt, "--scenario") == 0) {
            scenario = val;
        } else if (strcmp(opt, "--iface") == 0) {
            iface = val;
        } else if (strcmp(opt, "--dump") == 0) {
            dump = val;
        } else {
            fprintf(stderr, "tireplay: unknown option '%s'\n%s", opt, usage);
            return 2;
        }
    }
    if (scenario == NULL) {
        fprintf(stderr, "tireplay: --scenario FILE is required\n%s", usage);
        return 2;
    }
    const tire_can_ids_t ids = can.ids;
    /* The whole file is read and checked before the first frame: a bad row
     * stops the player with its line, never half-way through a run. */
    scenario_reader_t r;
    if (!scenario_open(&r, scenario, "tireplay")) {
        return 1;
    }
    scenario_row_t *rows = NULL;
    size_t n_rows = 0;
    size_t cap = 0;
    scenario_row_t next;
    while (scenario_next(&r, &next)) {
        if (n_rows == cap) {
            cap = (cap != 0U) ? (2U * cap) : 1024U;
            scenario_row_t *grown = realloc(rows, cap * sizeof *grown);
            if (grown == NULL) {
                fprintf(stderr, "tireplay: %s: out of memory at line %u\n", scenario, r.line);
                free(rows);
                return 1;
            }
            rows = grown;
        }
        rows[n_rows++] = next;
    }
    scenario_close(&r);
    FILE *out = NULL;
    int s = -1;
    if (dump != NULL) {
        out = (strcmp(dump, "-") == 0) ? stdout : fopen(dump, "w");
        if (out == NULL) {
            fprintf(stderr, "tireplay: --dump: cannot write '%s': %s\n", dump, strerror(errno));
            free(rows);
            return 1;
        }
    } else {
        s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
        if (s < 0) {
            fprintf(stderr, "tireplay: no CAN in this kernel (socket: %s)\n", strerror(errno));
            free(rows);
            return 1;
        }
        struct sockaddr_can addr;
        memset(&addr, 0, sizeof addr);
        addr.can_family = AF_CAN;
        addr.can_ifindex = (int)if_nametoindex(iface);
        if (addr.can_ifindex == 0 || bind(s, (struct sockaddr *)&addr, sizeof addr) != 0) {
            fprintf(stderr, "tireplay: cannot use interface '%s': %s\n", iface, strerror(errno));
            free(rows);
            close(s);
            return 1;
        }
    }
    uint8_t counter[SCENARIO_WHEELS][2] = {{0}};
    struct timespec start;
    clock_gettime(CLOCK_MONOTONIC, &start);
    unsigned long frames = 0;
    unsigned long drops = 0;
    /* the frames of all rows with one time go out in one sendmmsg: a loaded
     * machine (a HIL in User-Mode Linux) pays per system call */
    struct can_frame batch[2 * BATCH_ROWS];
    struct iovec iov[2 * BATCH_ROWS];
    struct mmsghdr msgs[2 * BATCH_ROWS];
    for (size_t i = 0; i < n_rows;) {
        const double t_s = rows[i].t_s;
        /* sleep until start + t_s */
        struct timespec at = start;
        const long long ns = (long long)(t_s * 1e9);
        at.tv_sec += (time_t)(ns / 1000000000LL);
        at.tv_nsec += (long)(ns % 1000000000LL);
        if (at.tv_nsec >= 1000000000L) {
            at.tv_sec++;
            at.tv_nsec -= 1000000000L;
        }
        while (out == NULL && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, NULL) == EINTR) {
        }
        unsigned n = 0;
        memset(batch, 0, sizeof batch);
        memset(msgs, 0, sizeof msgs);
        for (; i < n_rows && !(rows[i].t_s > t_s) && n < 2 * BATCH_ROWS; i++) { /* times never decrease */
            const scenario_row_t *row = &rows[i];
            const tire_input_t *in = &row->input;
            const tire_real_t state[3] = {in->wheel_speed_radps, in->ground_speed_mps, in->load_n};
            const tire_real_t aux[2] = {in->drive_torque_nm, in->pressure_kpa};
            const bool aux_avail[2] = {in->drive_torque_valid, true};
            static const tire_msg_t msg[2] = {TIRE_MSG_WHEEL_STATE, TIRE_MSG_WHEEL_AUX};
            for (unsigned k = 0; k < 2; k++, n++) {
                struct can_frame *f = &batch[n];
                const uint32_t id = tire_can_id(&ids, msg[k], row->wheel);
                f->can_id = ids.j1939 ? (id | CAN_EFF_FLAG) : id;
                f->can_dlc = TIRE_CAN_DLC;
                tire_can_pack(&ids, msg[k], row->wheel, counter[row->wheel][k]++, 0xFU, k == 0 ? state : aux,
                              k == 0 ? NULL : aux_avail, f->data, NULL);
                iov[n].iov_base = f;
                iov[n].iov_len = sizeof *f;
                msgs[n].msg_hdr.msg_iov = &iov[n];
                msgs[n].msg_hdr.msg_iovlen = 1;
            }
        }
        int sent = 0;
        if (out != NULL) {
            for (unsigned k = 0; k < n; k++) {
                fprintf(out, "(%.6f) %s %0*X#", t_s, iface, ids.j1939 ? 8 : 3, (unsigned)(batch[k].can_id & CAN_EFF_MASK));
                for (unsigned b = 0; b < batch[k].can_dlc; b++) {
                    fprintf(out, "%02X", batch[k].data[b]);
                }
                fprintf(out, "\n");
            }
            sent = (int)n;
        } else {
            sent = sendmmsg(s, msgs, n, 0);
        }
        const unsigned ok = (sent > 0) ? (unsigned)sent : 0U;
        frames += ok;
        drops += n - ok; /* ENOBUFS under a flood: the next row brings fresh values */
    }
    free(rows);
    if (s >= 0) {
        close(s);
    }
    if (out != NULL && (ferror(out) || (out != stdout && fclose(out) != 0))) {
        fprintf(stderr, "tireplay: --dump: cannot write '%s'\n", dump);
        return 1;
    }
    fprintf(stderr, "tireplay: %lu frames %s, %lu not sent\n", frames, (out != NULL) ? "written" : "sent", drops);
    return 0;
}
