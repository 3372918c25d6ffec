/* SPDX-License-Identifier: MIT */
/*
 * tireplay - plays a vehicle-mode scenario CSV (tools/lib/scenario.h) onto a CAN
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
#include "cli.h"
#include "outfile.h"
#include "scenario.h"
#include "tire_can.h"

static const char help[] =
    "usage: tireplay --scenario FILE [options]\n"
    "  --scenario FILE   t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm\n"
    "                    (tire-sim run's scenario CSV: s, 0..3, m/s, rad/s, N, kPa, N m)\n"
    "  --iface NAME      CAN interface (default vcan0)\n"
    "  --ids j1939|11bit identifier scheme of the node (default j1939)\n"
    "  --sa N            J1939 source address of the player, the vehicle, 0 .. 253 (default 0x27)\n"
    "  --base-id N       11-bit scheme: the node's first identifier, 0 .. 0x7C0 (default 0x300)\n"
    "  --dump FILE       no bus: write the frames as a candump -L log at the scenario's times\n"
    "                    (- for stdout): the input of a tirenode replay\n"
    "  -h, --help        this text; --version: the program's version\n"
    "The whole scenario is read and checked before the first frame. Exit status: 0 played,\n"
    "1 a bad scenario, an unusable interface or --dump file, 2 a usage error.\n";

enum { OPT_SCENARIO, OPT_IFACE, OPT_DUMP, OPT_IDS, OPT_SA, OPT_BASE_ID, OPT_COUNT };
static const cli_option_t options[OPT_COUNT] = {
    [OPT_SCENARIO] = {"scenario", true}, [OPT_IFACE] = {"iface", true}, [OPT_DUMP] = {"dump", true},
    [OPT_IDS] = CAN_OPTION_IDS,                [OPT_SA] = CAN_OPTION_SA,            [OPT_BASE_ID] = CAN_OPTION_BASE_ID,
};
static const cli_program_t program = {"tireplay", help, options, OPT_COUNT, NULL, false};

#define BATCH_ROWS 16U /* rows of one time sent together (4 wheels in a scenario) */

typedef struct {
    const char *scenario;
    const char *iface;
    const char *dump;
    can_options_t can;
} play_options_t;

static void parse(int argc, char **argv, play_options_t *o)
{
    o->scenario = NULL;
    o->iface = "vcan0";
    o->dump = NULL;
    can_options_default(&o->can);
    o->can.ids.source_address = CAN_OPTIONS_VEHICLE_SA;
    const char *val = NULL;
    int first = 0;
    int k;
    while ((k = cli_next_option(&program, argc, argv, &val, &first)) != CLI_END) {
        if (k == OPT_SCENARIO) {
            o->scenario = val;
        } else if (k == OPT_IFACE) {
            o->iface = val;
        } else if (k == OPT_DUMP) {
            o->dump = val;
        } else {
            (void)can_option(program.prog, options[k].name, val, &o->can);
        }
    }
    cli_no_operands(&program, argc, argv, first);
    if (o->scenario == NULL) {
        cli_usage_error(&program, "--scenario FILE is required");
    }
    if (outfile_is_input(program.prog, "--dump", o->dump, "--scenario", o->scenario)) {
        exit(2);
    }
}

/* The whole file, read and checked before the first frame: a bad row stops
 * the player with its line, never half-way through a run. NULL on failure. */
static scenario_row_t *read_rows(const char *scenario, size_t *count)
{
    scenario_reader_t r;
    if (!scenario_open(&r, scenario, "tireplay")) {
        return NULL;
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
                scenario_close(&r);
                return NULL;
            }
            rows = grown;
        }
        rows[n_rows++] = next;
    }
    scenario_close(&r);
    *count = n_rows;
    return rows;
}

/* The CAN_RAW socket bound to iface, or -1 (said on stderr). */
static int open_bus(const char *iface)
{
    const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) {
        fprintf(stderr, "tireplay: no CAN in this kernel (socket: %s)\n", strerror(errno));
        return -1;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)if_nametoindex(iface);
    if (addr.can_ifindex == 0 || bind(s, (struct sockaddr *)&addr, sizeof addr) != 0) {
        fprintf(stderr, "tireplay: cannot use interface '%s': %s\n", iface, strerror(errno));
        close(s);
        return -1;
    }
    return s;
}

/* Plays the rows at their times onto socket s, or, with out, writes them
 * there as candump -L lines; counts the frames sent and those dropped. */
static void play(const play_options_t *o, const scenario_row_t *rows, size_t n_rows, int s, FILE *out,
                 unsigned long *sent_frames, unsigned long *dropped)
{
    const tire_can_ids_t ids = o->can.ids;
    const char *iface = o->iface;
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
                const uint32_t id = (uint32_t)tire_can_id(&ids, msg[k], row->wheel);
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
    *sent_frames = frames;
    *dropped = drops;
}

int main(int argc, char **argv)
{
    play_options_t o;
    parse(argc, argv, &o);
    size_t n_rows = 0;
    scenario_row_t *rows = read_rows(o.scenario, &n_rows);
    if (rows == NULL) {
        return 1;
    }
    outfile_t dump = {NULL, "", "", NULL, NULL, false};
    int s = -1;
    if (o.dump != NULL) {
        if (!outfile_open(&dump, program.prog, o.dump, OUTFILE_REPLACE)) {
            free(rows);
            return 1;
        }
    } else if ((s = open_bus(o.iface)) < 0) {
        free(rows);
        return 1;
    }
    unsigned long frames = 0;
    unsigned long drops = 0;
    play(&o, rows, n_rows, s, dump.file, &frames, &drops);
    free(rows);
    if (s >= 0) {
        close(s);
    }
    if (o.dump != NULL && !outfile_commit(&dump)) {
        return cli_close_stdout(program.prog, 1);
    }
    fprintf(stderr, "tireplay: %lu frames %s, %lu not sent\n", frames, (o.dump != NULL) ? "written" : "sent", drops);
    return cli_close_stdout(program.prog, 0);
}
