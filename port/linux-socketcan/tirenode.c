/*
 * tirenode - tire-force node on SocketCAN: receives wheel states, steps the
 * core for each wheel at a fixed tick, sends the predicted forces.
 *
 * One thread, one epoll loop over the CAN_RAW socket, a CLOCK_MONOTONIC
 * timerfd for the tick and a signalfd for SIGINT/SIGTERM. The tick path does
 * no allocation and no stdio: frames go out with write(), the --log CSV is
 * formatted by hand into a preallocated buffer.
 */
#define _GNU_SOURCE

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/mman.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "tire.h"
#include "tire_can.h"
#include "tire_lssvm.h"

#define EXIT_USAGE 2
#define STALE_CYCLES 3U      /* issue: no valid frame for 3 input cycles */
#define STATUS_PERIOD_MS 100U
#define NOMINAL_PRESSURE_KPA TIRE_R(110.0) /* until the first TireWheelAux (README "CAN") */
#define LOG_BUFFER 65536U
#define CATCH_UP 20U /* ticks stepped at most per wake-up */

static const char usage[] =
    "usage: tirenode [options]\n"
    "  --iface NAME        CAN interface (default vcan0)\n"
    "  --tick-ms T         model tick, 1 .. 10 ms (default 1)\n"
    "  --out-ms T          output cycle, a multiple of the tick (default 10)\n"
    "  --wheels N          wheels 1..4 (default 4)\n"
    "  --soil ID           lete | dry_sand | sandy_loam | clayey_soil | clay_loam (default lete)\n"
    "  --model NAME        baseline | lssvm | lssvm-q (default lssvm)\n"
    "  --ids j1939|11bit   identifier scheme (default j1939)\n"
    "  --sa N              J1939 source address of the node (default 0x8A)\n"
    "  --priority N        J1939 priority 0..7 (default 6)\n"
    "  --base-id N         11-bit scheme: first identifier (default 0x300)\n"
    "  --input-ms T        expected input cycle; stale after 3 cycles (default 10)\n"
    "  --rt                SCHED_FIFO priority 50 and mlockall (needs CAP_SYS_NICE, CAP_IPC_LOCK)\n"
    "  --log FILE          outputs as CSV, one row per wheel and output cycle\n"
    "  --duration-s S      exit after S seconds (default: run until SIGINT/SIGTERM)\n"
    "Messages and signals: gen/tire.dbc and README \"CAN\".\n";

typedef struct {
    const char *iface;
    unsigned tick_ms;
    unsigned out_ms;
    unsigned input_ms;
    unsigned wheels;
    tire_soil_id_t soil;
    unsigned model;
    tire_can_ids_t ids;
    bool rt;
    const char *log;
    double duration_s;
} node_options_t;

typedef struct {
    tire_model_t model;
    tire_input_t input;
    uint64_t state_tick;    /* tick of the last valid TireWheelState */
    bool have_state;
    bool state_bad;         /* last state frame had error / n-a signals */
    bool was_stale;
    tire_output_t out;
    tire_e2e_rx_t rx[2];    /* TireWheelState, TireWheelAux */
    uint8_t tx_counter[2];  /* TireForces, TireResistance */
} wheel_t;

typedef struct {
    bool full;
    struct can_frame frame;
} tx_slot_t;

/* Every frame the node sends has a slot: on ENOBUFS/EAGAIN the newest one waits. */
#define TX_SLOTS ((2U * TIRE_CAN_WHEELS) + TIRE_CAN_STATUS_PAGES)

typedef struct {
    node_options_t o;
    int sock;
    wheel_t wheel[TIRE_CAN_WHEELS];
    tire_e2e_rx_t rx_command;
    uint8_t status_counter;
    uint64_t ticks;
    uint64_t counts[TIRE_NODE_VALUES];
    uint64_t error_frames;
    uint64_t tx_errors;
    tx_slot_t tx[TX_SLOTS];
    char log_buf[LOG_BUFFER];
    size_t log_len;
    int log_fd;
} node_t;

static void die(const char *fmt, const char *arg, int code)
{
    fprintf(stderr, "tirenode: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n");
    exit(code);
}

static unsigned number(const char *opt, const char *text, double lo, double hi)
{
    char msg[160];
    double v = 0.0;
    char *end = NULL;
    if (strncmp(text, "0x", 2) == 0) {
        v = (double)strtoul(text, &end, 16);
        if (end == text + 2 || *end != '\0') {
            die("%s: not a hexadecimal number", opt, EXIT_USAGE);
        }
    } else if (!cli_number(text, &v, msg, sizeof msg)) {
        fprintf(stderr, "tirenode: %s: %s\n", opt, msg);
        exit(EXIT_USAGE);
    }
    if (v < lo || v > hi || (v - (double)(unsigned long)v) > 0.0) {
        fprintf(stderr, "tirenode: %s: %s is not a whole number in %g .. %g\n", opt, text, lo, hi);
        exit(EXIT_USAGE);
    }
    return (unsigned)v;
}

static void parse(int argc, char **argv, node_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->iface = "vcan0";
    o->tick_ms = 1;
    o->out_ms = 10;
    o->input_ms = 10;
    o->wheels = 4;
    o->soil = TIRE_SOIL_LETE;
    o->model = 1;
    tire_can_ids_default(&o->ids);
    for (int i = 1; i < argc; i++) {
        const char *opt = argv[i];
        if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
            fputs(usage, stdout);
            exit(0);
        }
        if (strcmp(opt, "--rt") == 0) {
            o->rt = true;
            continue;
        }
        static const char *const valued[] = {"--iface", "--tick-ms", "--out-ms", "--input-ms", "--wheels", "--soil",
                                             "--model", "--ids", "--sa", "--priority", "--base-id", "--log",
                                             "--duration-s"};
        bool known = false;
        for (size_t k = 0; k < sizeof valued / sizeof valued[0]; k++) {
            known = known || (strcmp(opt, valued[k]) == 0);
        }
        if (!known) {
            die("unknown option '%s' (try --help)", opt, EXIT_USAGE);
        }
        if (i + 1 >= argc) {
            die("option '%s' needs a value (try --help)", opt, EXIT_USAGE);
        }
        const char *val = argv[++i];
        if (strcmp(opt, "--iface") == 0) {
            o->iface = val;
        } else if (strcmp(opt, "--tick-ms") == 0) {
            o->tick_ms = number(opt, val, 1, 10);
        } else if (strcmp(opt, "--out-ms") == 0) {
            o->out_ms = number(opt, val, 1, 1000);
        } else if (strcmp(opt, "--input-ms") == 0) {
            o->input_ms = number(opt, val, 1, 1000);
        } else if (strcmp(opt, "--wheels") == 0) {
            o->wheels = number(opt, val, 1, TIRE_CAN_WHEELS);
        } else if (strcmp(opt, "--soil") == 0) {
            bool found = false;
            for (unsigned s = 0; s < (unsigned)TIRE_SOIL_COUNT; s++) {
                if (strcmp(val, tire_soil_name((tire_soil_id_t)s)) == 0) {
                    o->soil = (tire_soil_id_t)s;
                    found = true;
                }
            }
            if (!found) {
                die("unknown soil '%s' (lete, dry_sand, sandy_loam, clayey_soil, clay_loam)", val, EXIT_USAGE);
            }
        } else if (strcmp(opt, "--model") == 0) {
            if (strcmp(val, "baseline") == 0) {
                o->model = 0;
            } else if (strcmp(val, "lssvm") == 0) {
                o->model = 1;
            } else if (strcmp(val, "lssvm-q") == 0) {
                o->model = 2;
            } else {
                die("unknown model '%s' (baseline, lssvm, lssvm-q)", val, EXIT_USAGE);
            }
        } else if (strcmp(opt, "--ids") == 0) {
            if (strcmp(val, "j1939") == 0) {
                o->ids.j1939 = true;
            } else if (strcmp(val, "11bit") == 0) {
                o->ids.j1939 = false;
            } else {
                die("--ids takes j1939 or 11bit, not '%s'", val, EXIT_USAGE);
            }
        } else if (strcmp(opt, "--sa") == 0) {
            o->ids.source_address = (uint8_t)number(opt, val, 0, 253);
        } else if (strcmp(opt, "--priority") == 0) {
            o->ids.priority = (uint8_t)number(opt, val, 0, 7);
        } else if (strcmp(opt, "--base-id") == 0) {
            o->ids.base_id = (uint16_t)number(opt, val, 0, 0x7FF - 0x3F);
        } else if (strcmp(opt, "--log") == 0) {
            o->log = val;
        } else if (strcmp(opt, "--duration-s") == 0) {
            char msg[160];
            if (!cli_number(val, &o->duration_s, msg, sizeof msg) || !(o->duration_s > 0.0)) {
                die("--duration-s: '%s' is not a positive number of seconds", val, EXIT_USAGE);
            }
        } else {
            die("unknown option '%s' (try --help)", opt, EXIT_USAGE);
        }
    }
    if (o->out_ms % o->tick_ms != 0U) {
        die("--out-ms must be a multiple of --tick-ms%s", "", EXIT_USAGE);
    }
}

static tire_link_t link_for(unsigned model)
{
    return (model == 0U) ? tire_link_linear(&tire_link_table1)
                         : ((model == 1U) ? tire_link_lssvm(&tire_lssvm_default) : tire_link_lssvm_q(&tire_lssvm_default));
}

static void count(node_t *n, tire_node_value_t v)
{
    n->counts[v]++;
}

/* ------------------------------------------------------------- tx --- */

static void tx_flush(node_t *n)
{
    for (unsigned s = 0; s < TX_SLOTS; s++) {
        if (n->tx[s].full) {
            const ssize_t w = write(n->sock, &n->tx[s].frame, sizeof n->tx[s].frame);
            if (w == (ssize_t)sizeof n->tx[s].frame) {
                n->tx[s].full = false;
            } else if (w < 0 && errno != EAGAIN && errno != ENOBUFS) {
                n->tx_errors++; /* ENETDOWN and friends: the frame is dropped, the node goes on */
                n->tx[s].full = false;
                count(n, TIRE_NODE_TX_DROPS);
            }
        }
    }
}

/* Queues a frame in its slot; an older frame still waiting there is a drop. */
static void tx_queue(node_t *n, unsigned slot, uint32_t id, const uint8_t data[8])
{
    if (n->tx[slot].full) {
        count(n, TIRE_NODE_TX_DROPS);
    }
    struct can_frame *f = &n->tx[slot].frame;
    memset(f, 0, sizeof *f);
    f->can_id = n->o.ids.j1939 ? (id | CAN_EFF_FLAG) : id;
    f->can_dlc = TIRE_CAN_DLC;
    memcpy(f->data, data, TIRE_CAN_DLC);
    n->tx[slot].full = true;
}

/* ------------------------------------------------------------ log --- */

/* Fixed-point decimal without stdio: value with `decimals` digits. */
static void log_number(node_t *n, double v, unsigned decimals)
{
    char tmp[40];
    size_t len = 0;
    if (!(v >= -1e15 && v <= 1e15)) { /* NaN or absurd: the core never gives either */
        v = 0.0;
    }
    if (v < 0.0) {
        n->log_buf[n->log_len++] = '-';
        v = -v;
    }
    double scale = 1.0;
    for (unsigned d = 0; d < decimals; d++) {
        scale *= 10.0;
    }
    unsigned long long q = (unsigned long long)((v * scale) + 0.5);
    do {
        tmp[len++] = (char)('0' + (q % 10ULL));
        q /= 10ULL;
        if (len == decimals) {
            tmp[len++] = '.';
        }
    } while ((q > 0ULL || len <= decimals + 1U) && len < sizeof tmp);
    while (len > 0) {
        n->log_buf[n->log_len++] = tmp[--len];
    }
}

static void log_char(node_t *n, char c)
{
    n->log_buf[n->log_len++] = c;
}

static void log_flush(node_t *n)
{
    if (n->log_fd >= 0 && n->log_len > 0) {
        const ssize_t w = write(n->log_fd, n->log_buf, n->log_len);
        (void)w; /* a full disk loses log lines, never ticks */
    }
    n->log_len = 0;
}

static void log_row(node_t *n, unsigned w, bool stale)
{
    if (n->log_fd < 0) {
        return;
    }
    if (n->log_len + 256U > LOG_BUFFER) {
        log_flush(n);
    }
    const tire_output_t *o = &n->wheel[w].out;
    log_number(n, (double)n->ticks * n->o.tick_ms * 1e-3, 3);
    log_char(n, ',');
    log_number(n, w, 0);
    log_char(n, ',');
    log_number(n, stale ? 1 : 0, 0);
    const double v[7] = {(double)o->drawbar_pull_n, (double)o->vertical_force_n, (double)o->wheel_torque_nm,
                         (double)o->motion_resistance_n, (double)o->rolling_resistance_torque_nm,
                         (double)o->sinkage_m * 1000.0, (double)o->slip};
    static const unsigned decimals[7] = {1, 1, 1, 1, 1, 3, 4};
    for (unsigned k = 0; k < 7; k++) {
        log_char(n, ',');
        log_number(n, v[k], decimals[k]);
    }
    log_char(n, ',');
    log_number(n, o->status, 0);
    log_char(n, '\n');
}

/* ------------------------------------------------------------- rx --- */

static void handle_frame(node_t *n, const struct can_frame *f)
{
    if ((f->can_id & CAN_ERR_FLAG) != 0U) {
        n->error_frames++;
        return;
    }
    const bool ext = (f->can_id & CAN_EFF_FLAG) != 0U;
    const uint32_t id = f->can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK);
    tire_msg_t msg;
    uint32_t w;
    if (!tire_can_classify(&n->o.ids, id, ext, &msg, &w) ||
        tire_can_messages[msg].node_to_vehicle || (tire_can_messages[msg].per_wheel && w >= n->o.wheels)) {
        count(n, TIRE_NODE_RX_UNKNOWN_ID);
        return;
    }
    tire_e2e_rx_t *e2e = (msg == TIRE_MSG_COMMAND) ? &n->rx_command : &n->wheel[w].rx[msg == TIRE_MSG_WHEEL_AUX];
    tire_real_t v[TIRE_CAN_SIGNALS_MAX];
    tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
    const tire_rx_result_t r = tire_can_unpack(&n->o.ids, msg, w, f->data, f->can_dlc, e2e, v, st);
    switch (r) {
    case TIRE_RX_OK:
        count(n, TIRE_NODE_RX_ACCEPTED);
        break;
    case TIRE_RX_BAD_LENGTH:
        count(n, TIRE_NODE_RX_BAD_LENGTH);
        return;
    case TIRE_RX_BAD_CRC:
        count(n, TIRE_NODE_RX_BAD_CRC);
        return;
    default:
        count(n, TIRE_NODE_RX_BAD_COUNTER);
        return;
    }
    wheel_t *wh = &n->wheel[w];
    if (msg == TIRE_MSG_WHEEL_STATE) {
        /* error / not available: NaN, which the core flags and replaces by the last valid value */
        const tire_real_t nan = tire_nan();
        wh->input.wheel_speed_radps = (st[0] == TIRE_SIG_VALID) ? v[0] : nan;
        wh->input.ground_speed_mps = (st[1] == TIRE_SIG_VALID) ? v[1] : nan;
        wh->input.load_n = (st[2] == TIRE_SIG_VALID) ? v[2] : nan;
        wh->state_bad = (st[0] != TIRE_SIG_VALID) || (st[1] != TIRE_SIG_VALID) || (st[2] != TIRE_SIG_VALID);
        wh->state_tick = n->ticks;
        wh->have_state = true;
    } else if (msg == TIRE_MSG_WHEEL_AUX) {
        wh->input.drive_torque_valid = (st[0] == TIRE_SIG_VALID);
        wh->input.drive_torque_nm = v[0];
        if (st[1] == TIRE_SIG_VALID) {
            wh->input.pressure_kpa = v[1];
        }
    } else {
        if (st[0] == TIRE_SIG_VALID && v[0] < (tire_real_t)TIRE_SOIL_COUNT) {
            n->o.soil = (tire_soil_id_t)(unsigned)v[0];
            for (unsigned k = 0; k < n->o.wheels; k++) {
                (void)tire_set_soil(&n->wheel[k].model, tire_soil_preset(n->o.soil));
            }
        }
        if (st[1] == TIRE_SIG_VALID && v[1] < TIRE_R(3.0)) {
            n->o.model = (unsigned)v[1];
            for (unsigned k = 0; k < n->o.wheels; k++) {
                (void)tire_set_link(&n->wheel[k].model, link_for(n->o.model));
            }
        }
    }
}

static void drain_socket(node_t *n)
{
    struct can_frame f;
    for (;;) {
        const ssize_t r = read(n->sock, &f, sizeof f);
        if (r == (ssize_t)sizeof f) {
            handle_frame(n, &f);
        } else if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            break;
        } else if (r < 0 && errno == EINTR) {
            continue;
        } else {
            break; /* ENETDOWN while the interface is down: nothing to read, keep going */
        }
    }
}

/* ----------------------------------------------------------- tick --- */

static uint8_t can_status(const tire_output_t *o, bool stale, bool bad_inputs, bool saturated)
{
    uint8_t s = 0U;
    s |= stale ? TIRE_CAN_STATUS_STALE : 0U;
    s |= (bad_inputs || (o->status & (TIRE_STATUS_INPUT_NONFINITE | TIRE_STATUS_INPUT_RANGE)) != 0U)
             ? TIRE_CAN_STATUS_IMPLAUSIBLE
             : 0U;
    s |= ((o->status & TIRE_STATUS_LINK_ENVELOPE) != 0U) ? TIRE_CAN_STATUS_ENVELOPE : 0U;
    s |= saturated ? TIRE_CAN_STATUS_SATURATED : 0U;
    s |= ((o->status & (TIRE_STATUS_FALLBACK | TIRE_STATUS_STATE_RESET)) != 0U) ? TIRE_CAN_STATUS_FALLBACK : 0U;
    s |= ((o->status & (TIRE_STATUS_LOCKED_WHEEL | TIRE_STATUS_STANDSTILL | TIRE_STATUS_SLIP_SATURATED |
                        TIRE_STATUS_LIFTOFF | TIRE_STATUS_SINKAGE_LIMIT)) != 0U)
             ? TIRE_CAN_STATUS_SLIP_LIMIT
             : 0U;
    return s;
}

static void send_outputs(node_t *n, unsigned w, bool stale)
{
    wheel_t *wh = &n->wheel[w];
    const tire_output_t *o = &wh->out;
    const bool avail3[3] = {!stale, !stale, !stale};
    const tire_real_t f[3] = {o->drawbar_pull_n, o->vertical_force_n, o->wheel_torque_nm};
    uint8_t data[8];
    bool sat_f = false;
    bool sat_r = false;
    tire_can_pack(&n->o.ids, TIRE_MSG_FORCES, w, wh->tx_counter[0]++, 0xFU, f, avail3, data, &sat_f);
    uint8_t data_r[8];
    const bool avail4[4] = {!stale, !stale, !stale, true};
    tire_real_t r[4] = {o->rolling_resistance_torque_nm, o->sinkage_m, o->slip, TIRE_R(0.0)};
    tire_can_pack(&n->o.ids, TIRE_MSG_RESISTANCE, w, wh->tx_counter[1], 0xFU, r, avail4, data_r, &sat_r);
    r[3] = (tire_real_t)can_status(o, stale, wh->state_bad, sat_f || sat_r);
    tire_can_pack(&n->o.ids, TIRE_MSG_RESISTANCE, w, wh->tx_counter[1]++, 0xFU, r, avail4, data_r, NULL);
    tx_queue(n, 2U * w, tire_can_id(&n->o.ids, TIRE_MSG_FORCES, w), data);
    tx_queue(n, (2U * w) + 1U, tire_can_id(&n->o.ids, TIRE_MSG_RESISTANCE, w), data_r);
    log_row(n, w, stale);
}

static uint16_t sat16(uint64_t v)
{
    return (v > 64255U) ? 64255U : (uint16_t)v;
}

static void send_status(node_t *n)
{
    n->counts[TIRE_NODE_UPTIME_S] = (n->ticks * n->o.tick_ms) / 1000U;
    n->counts[TIRE_NODE_TICKS_MOD_64K] = n->ticks % 64256U;
    n->counts[TIRE_NODE_SOIL_ID] = (uint64_t)n->o.soil;
    n->counts[TIRE_NODE_LINK_MODEL] = n->o.model;
    for (unsigned page = 0; page < TIRE_CAN_STATUS_PAGES; page++) {
        const tire_real_t v[3] = {(tire_real_t)sat16(n->counts[page * 3U]), (tire_real_t)sat16(n->counts[(page * 3U) + 1U]),
                                  (tire_real_t)sat16(n->counts[(page * 3U) + 2U])};
        uint8_t data[8];
        tire_can_pack(&n->o.ids, TIRE_MSG_NODE_STATUS, 0, n->status_counter++, (uint8_t)page, v, NULL, data, NULL);
        tx_queue(n, (2U * TIRE_CAN_WHEELS) + page, tire_can_id(&n->o.ids, TIRE_MSG_NODE_STATUS, 0), data);
    }
}

static void tick(node_t *n)
{
    n->ticks++;
    const uint64_t stale_ticks = (uint64_t)STALE_CYCLES * n->o.input_ms / n->o.tick_ms;
    const bool output_tick = (n->ticks % (n->o.out_ms / n->o.tick_ms)) == 0U;
    for (unsigned w = 0; w < n->o.wheels; w++) {
        wheel_t *wh = &n->wheel[w];
        const bool stale = !wh->have_state || (n->ticks - wh->state_tick) > stale_ticks;
        if (stale && !wh->was_stale) {
            count(n, TIRE_NODE_STALE_EVENTS);
        }
        wh->was_stale = stale;
        if (!stale) {
            (void)tire_step(&wh->model, &wh->input, &wh->out); /* negative codes leave zero outputs + status */
        }
        if (output_tick) {
            send_outputs(n, w, stale);
        }
    }
    if ((n->ticks % (STATUS_PERIOD_MS / n->o.tick_ms)) == 0U) {
        send_status(n);
    }
    tx_flush(n);
}

/* ----------------------------------------------------------- main --- */

static int open_socket(const node_options_t *o)
{
    const int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (s < 0) {
        fprintf(stderr, "tirenode: no CAN in this kernel (socket: %s): load can, can-raw (and vcan) or run in "
                        "tests/hil/uml-run.sh\n", strerror(errno));
        exit(1);
    }
    /* Kernel filter: the proprietary-B range (J1939) or the node's 64 identifiers (11-bit);
     * foreign messages inside it are counted as unknown. */
    struct can_filter filter;
    if (o->ids.j1939) {
        filter.can_id = CAN_EFF_FLAG | 0x00FF0000U;
        filter.can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | 0x00FF0000U;
    } else {
        filter.can_id = o->ids.base_id & 0x7C0U;
        filter.can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | 0x7C0U;
    }
    const can_err_mask_t err_mask = CAN_ERR_MASK;
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter) != 0 ||
        setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
        fprintf(stderr, "tirenode: setsockopt: %s\n", strerror(errno));
        exit(1);
    }
    const unsigned idx = if_nametoindex(o->iface);
    if (idx == 0U) {
        fprintf(stderr, "tirenode: no interface '%s' (ip link add dev %s type vcan; ip link set %s up)\n", o->iface,
                o->iface, o->iface);
        exit(1);
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) != 0) {
        fprintf(stderr, "tirenode: bind %s: %s\n", o->iface, strerror(errno));
        exit(1);
    }
    return s;
}

static void go_realtime(void)
{
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = 50;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        fprintf(stderr, "tirenode: --rt: SCHED_FIFO not permitted (%s): run as root or grant CAP_SYS_NICE\n",
                strerror(errno));
        exit(1);
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        fprintf(stderr, "tirenode: --rt: mlockall not permitted (%s): grant CAP_IPC_LOCK or raise RLIMIT_MEMLOCK\n",
                strerror(errno));
        exit(1);
    }
}

static node_t node; /* large (log buffer): static, allocated once before the loop */

int main(int argc, char **argv)
{
    node_t *n = &node;
    parse(argc, argv, &n->o);
    n->log_fd = -1;
    if (n->o.log != NULL) {
        n->log_fd = open(n->o.log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (n->log_fd < 0) {
            die("--log: cannot write '%s'", n->o.log, 1);
        }
        static const char header[] = "t_s,wheel,stale,drawbar_pull_N,vertical_force_N,torque_Nm,motion_resistance_N,"
                                     "rolling_resistance_torque_Nm,sinkage_mm,slip,status\n";
        if (write(n->log_fd, header, sizeof header - 1U) < 0) {
            die("--log: cannot write '%s'", n->o.log, 1);
        }
    }
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.tick_s = (tire_real_t)n->o.tick_ms * TIRE_R(0.001);
    cfg.soil = *tire_soil_preset(n->o.soil);
    cfg.link = link_for(n->o.model);
    for (unsigned w = 0; w < TIRE_CAN_WHEELS; w++) {
        if (tire_init(&n->wheel[w].model, &cfg) != TIRE_OK) {
            die("the core rejected the configuration%s", "", 1);
        }
        n->wheel[w].input.pressure_kpa = NOMINAL_PRESSURE_KPA;
    }
    n->sock = open_socket(&n->o);
    if (n->o.rt) {
        go_realtime();
    }
    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGTERM);
    sigprocmask(SIG_BLOCK, &mask, NULL);
    const int sfd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
    const int tfd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    const int ep = epoll_create1(EPOLL_CLOEXEC);
    if (sfd < 0 || tfd < 0 || ep < 0) {
        die("cannot set up the event loop: %s", strerror(errno), 1);
    }
    struct itimerspec its;
    memset(&its, 0, sizeof its);
    its.it_interval.tv_nsec = (long)n->o.tick_ms * 1000000L;
    its.it_value = its.it_interval;
    timerfd_settime(tfd, 0, &its, NULL);
    struct epoll_event ev;
    memset(&ev, 0, sizeof ev);
    ev.events = EPOLLIN;
    ev.data.fd = n->sock;
    epoll_ctl(ep, EPOLL_CTL_ADD, n->sock, &ev);
    ev.data.fd = tfd;
    epoll_ctl(ep, EPOLL_CTL_ADD, tfd, &ev);
    ev.data.fd = sfd;
    epoll_ctl(ep, EPOLL_CTL_ADD, sfd, &ev);
    const uint64_t max_ticks = (n->o.duration_s > 0.0) ? (uint64_t)(n->o.duration_s * 1000.0 / n->o.tick_ms) : 0U;
    fprintf(stderr, "tirenode: %s, %u wheel(s), tick %u ms, outputs every %u ms, %s, soil %s, %s identifiers\n",
            n->o.iface, n->o.wheels, n->o.tick_ms, n->o.out_ms,
            n->o.model == 0U ? "baseline link" : (n->o.model == 1U ? "LSSVM link" : "fixed-point LSSVM link"),
            tire_soil_name(n->o.soil), n->o.ids.j1939 ? "J1939" : "11-bit");
    bool running = true;
    int exit_signal = 0;
    while (running) {
        struct epoll_event events[4];
        const int ne = epoll_wait(ep, events, 4, 100);
        for (int e = 0; e < ne; e++) {
            const int fd = events[e].data.fd;
            if (fd == n->sock) {
                drain_socket(n);
            } else if (fd == tfd) {
                uint64_t expirations = 0;
                if (read(tfd, &expirations, sizeof expirations) == (ssize_t)sizeof expirations && expirations > 0U) {
                    /* A late wake-up is a deadline miss; the missed ticks are caught
                     * up (at most CATCH_UP) so the model's time keeps to the bus's. */
                    n->counts[TIRE_NODE_DEADLINE_MISSES] += expirations - 1U;
                    drain_socket(n); /* frames that came while the tick was late belong to it */
                    const uint64_t steps = (expirations < CATCH_UP) ? expirations : CATCH_UP;
                    for (uint64_t k = 0; k < steps && running; k++) {
                        tick(n);
                        running = !(max_ticks > 0U && n->ticks >= max_ticks);
                    }
                }
            } else if (fd == sfd) {
                struct signalfd_siginfo si;
                if (read(sfd, &si, sizeof si) == (ssize_t)sizeof si) {
                    exit_signal = (int)si.ssi_signo;
                    running = false;
                }
            }
        }
    }
    log_flush(n);
    if (n->log_fd >= 0) {
        close(n->log_fd);
    }
    fprintf(stderr,
            "tirenode: exit%s%s after %llu ticks: %llu deadline misses, rx %llu accepted, %llu bad CRC, "
            "%llu bad counter, %llu bad length, %llu unknown id, %llu error frames, %llu stale events, "
            "tx %llu dropped\n",
            exit_signal ? " on " : "", exit_signal ? strsignal(exit_signal) : "", (unsigned long long)n->ticks,
            (unsigned long long)n->counts[TIRE_NODE_DEADLINE_MISSES], (unsigned long long)n->counts[TIRE_NODE_RX_ACCEPTED],
            (unsigned long long)n->counts[TIRE_NODE_RX_BAD_CRC], (unsigned long long)n->counts[TIRE_NODE_RX_BAD_COUNTER],
            (unsigned long long)n->counts[TIRE_NODE_RX_BAD_LENGTH], (unsigned long long)n->counts[TIRE_NODE_RX_UNKNOWN_ID],
            (unsigned long long)n->error_frames, (unsigned long long)n->counts[TIRE_NODE_STALE_EVENTS],
            (unsigned long long)n->counts[TIRE_NODE_TX_DROPS]);
    close(n->sock);
    return 0;
}
