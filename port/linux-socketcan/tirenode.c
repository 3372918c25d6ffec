/*
 * tirenode - the tire-force node on SocketCAN: the portable node
 * (core/tire_node.h) between a CAN_RAW socket and a fixed tick.
 *
 * One thread, one epoll loop over the socket, a CLOCK_MONOTONIC timerfd for
 * the tick and a signalfd for SIGINT/SIGTERM. The node module does the
 * decoding, checks, stale rule, status, address claim and packing; this file
 * only moves frames and time in and out. The tick path does no allocation
 * and no stdio: frames go out with write(), the --log CSV is formatted by
 * hand into a preallocated buffer.
 *
 * CAN_RAW, not CAN_J1939: the same portable address claim then runs here and
 * on the bare-metal port, so both behave alike, and the kernel's J1939 stack
 * (with can-utils' j1939acd) stays free to act as an independent peer in
 * the hardware-in-the-loop tests (docs/can.md).
 *
 * --replay FILE runs the same node on a recorded candump log instead of a
 * socket, in the log's time, and prints what it would send as candump -L
 * lines: deterministic, no CAN needed.
 */
#define _GNU_SOURCE

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <math.h>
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

#include "can_options.h"
#include "candump.h"
#include "cli.h"
#include "tire.h"
#include "tire_lssvm.h"
#include "tire_node.h"

#define EXIT_USAGE 2
#define LOG_BUFFER 65536U
#define LOG_ROW_MAX 512U /* longest row log_row writes */
#define CATCH_UP 20U     /* ticks stepped at most per wake-up */

static const char *const can_opts[] = {"--ids", "--sa", "--priority", "--base-id", "--vehicle-sa", "--name", NULL};

typedef struct {
    const char *iface;
    unsigned tick_ms;
    unsigned out_ms;
    unsigned input_ms;
    unsigned wheels;
    tire_soil_id_t soil;
    unsigned model;
    can_options_t can;
    bool rt;
    const char *log;
    const char *replay;
    double duration_s;
} node_options_t;

typedef struct {
    node_options_t o;
    tire_node_t node;
    int sock;
    uint64_t error_frames;
    double replay_origin_s; /* --replay: the log time of tick 0 */
    char log_buf[LOG_BUFFER];
    size_t log_len;
    int log_fd;
} port_t;

static void die(const char *fmt, const char *arg, int code)
{
    fprintf(stderr, "tirenode: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n");
    exit(code);
}

static void usage(void)
{
    fputs("usage: tirenode [options]\n"
          "  --iface NAME        CAN interface (default vcan0)\n"
          "  --tick-ms T         model tick, 1 .. 10 ms (default 1)\n"
          "  --out-ms T          output cycle, a multiple of the tick (default 10)\n"
          "  --wheels N          wheels 1..4 (default 4)\n"
          "  --soil ID           lete | dry_sand | sandy_loam | clayey_soil | clay_loam (default lete)\n"
          "  --model NAME        baseline | lssvm | lssvm-q (default lssvm)\n",
          stdout);
    for (size_t k = 0; can_opts[k] != NULL; k++) {
        fputs(can_option_help(can_opts[k]), stdout);
    }
    fputs("  --input-ms T        expected input cycle; stale after 3 cycles (default 10)\n"
          "  --rt                SCHED_FIFO priority 50 and mlockall (needs CAP_SYS_NICE, CAP_IPC_LOCK)\n"
          "  --log FILE          CSV: a row per accepted wheel input and per wheel and output cycle\n"
          "  --duration-s S      exit after S seconds (default: run until SIGINT/SIGTERM)\n"
          "  --replay FILE       run on a recorded candump log (-L, or plain with -t) instead of the bus,\n"
          "                      in the log's time; print what the node sends as candump -L lines\n"
          "                      (until the last frame, or for --duration-s)\n"
          "Messages, signals, address claim and log columns: docs/can.md and gen/tire.dbc.\n",
          stdout);
}

static unsigned whole(const char *opt, const char *text, double lo, double hi)
{
    return (unsigned)cli_option_whole("tirenode", opt, text, lo, hi);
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
    can_options_default(&o->can);
    for (int i = 1; i < argc; i++) {
        const char *opt = argv[i];
        if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
            usage();
            exit(0);
        }
        if (strcmp(opt, "--rt") == 0) {
            o->rt = true;
            continue;
        }
        static const char *const valued[] = {"--iface", "--tick-ms", "--out-ms", "--input-ms", "--wheels", "--soil",
                                             "--model", "--log", "--duration-s", "--replay"};
        bool known = false;
        for (size_t k = 0; k < sizeof valued / sizeof valued[0]; k++) {
            known = known || (strcmp(opt, valued[k]) == 0);
        }
        for (size_t k = 0; can_opts[k] != NULL; k++) {
            known = known || (strcmp(opt, can_opts[k]) == 0);
        }
        if (!known) {
            die("unknown option '%s' (try --help)", opt, EXIT_USAGE);
        }
        if (i + 1 >= argc) {
            die("option '%s' needs a value (try --help)", opt, EXIT_USAGE);
        }
        const char *val = argv[++i];
        if (can_option("tirenode", can_opts, opt, val, &o->can)) {
            continue;
        }
        if (strcmp(opt, "--iface") == 0) {
            o->iface = val;
        } else if (strcmp(opt, "--tick-ms") == 0) {
            o->tick_ms = whole(opt, val, 1, 10);
        } else if (strcmp(opt, "--out-ms") == 0) {
            o->out_ms = whole(opt, val, 1, 1000);
        } else if (strcmp(opt, "--input-ms") == 0) {
            o->input_ms = whole(opt, val, 1, 1000);
        } else if (strcmp(opt, "--wheels") == 0) {
            o->wheels = whole(opt, val, 1, TIRE_CAN_WHEELS);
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
            static const char *const models[3] = {"baseline", "lssvm", "lssvm-q"}; /* TireCommand LinkModel 0, 1, 2 */
            o->model = 3;
            for (unsigned m = 0; m < 3; m++) {
                o->model = (strcmp(val, models[m]) == 0) ? m : o->model;
            }
            if (o->model == 3) {
                die("unknown model '%s' (baseline, lssvm, lssvm-q)", val, EXIT_USAGE);
            }
        } else if (strcmp(opt, "--log") == 0) {
            o->log = val;
        } else if (strcmp(opt, "--replay") == 0) {
            o->replay = val;
        } else {
            o->duration_s = cli_option_number("tirenode", opt, val, 1e-3, 1e7);
        }
    }
    if (o->out_ms % o->tick_ms != 0U) {
        die("--out-ms must be a multiple of --tick-ms%s", "", EXIT_USAGE);
    }
}

/* The node's configuration for the options; links 0-2 are TireCommand's LinkModel ids. */
static void node_config(const node_options_t *o, tire_node_config_t *c)
{
    tire_node_config_default(c);
    c->wheels = (uint8_t)o->wheels;
    c->tick_ms = (uint8_t)o->tick_ms;
    c->output_ms = (uint16_t)o->out_ms;
    c->input_ms = (uint16_t)o->input_ms;
    c->soil = o->soil;
    c->links[1] = tire_link_lssvm(&tire_lssvm_default);
    c->links[2] = tire_link_lssvm_q(&tire_lssvm_default);
    c->link_count = 3U;
    c->link = (uint8_t)o->model;
    c->ids = o->can.ids;
    c->name = o->can.name;
    c->vehicle_sa_count = (uint8_t)o->can.vehicle_sa_count;
    memcpy(c->vehicle_sa, o->can.vehicle_sa, sizeof c->vehicle_sa);
}

/* ------------------------------------------------------------ log --- */

static void log_text(port_t *p, const char *s)
{
    while (*s != '\0') {
        p->log_buf[p->log_len++] = *s++;
    }
}

/* Fixed-point decimal without stdio: value with `decimals` digits; nan, inf as such. */
static void log_number(port_t *p, double v, unsigned decimals)
{
    if (isnan(v)) {
        log_text(p, "nan");
        return;
    }
    if (v < 0.0) {
        log_text(p, "-");
        v = -v;
    }
    if (!(v <= 1e15)) {
        log_text(p, "inf");
        return;
    }
    double scale = 1.0;
    for (unsigned d = 0; d < decimals; d++) {
        scale *= 10.0;
    }
    char tmp[40];
    size_t len = 0;
    unsigned long long q = (unsigned long long)((v * scale) + 0.5);
    do {
        tmp[len++] = (char)('0' + (q % 10ULL));
        q /= 10ULL;
        if (len == decimals) {
            tmp[len++] = '.';
        }
    } while ((q > 0ULL || len <= decimals + 1U) && len < sizeof tmp);
    while (len > 0) {
        p->log_buf[p->log_len++] = tmp[--len];
    }
}

static void log_flush(port_t *p)
{
    if (p->log_fd >= 0 && p->log_len > 0) {
        const ssize_t w = write(p->log_fd, p->log_buf, p->log_len);
        (void)w; /* a full disk loses log lines, never ticks */
    }
    p->log_len = 0;
}

static const char log_header[] =
    "row,tick,t_s,wheel,stale,input_age_ticks,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,"
    "drive_torque_Nm,drawbar_pull_N,vertical_force_N,torque_Nm,motion_resistance_N,rolling_resistance_torque_Nm,"
    "sinkage_mm,slip,status,can_status\n";

/* "in": the wheel's inputs after an accepted frame, from tick `tick` on;
 * "out": the wheel at an output tick. */
static void log_row(port_t *p, bool out, uint32_t tick, unsigned w)
{
    tire_node_wheel_report_t r;
    if (p->log_fd < 0 || !tire_node_wheel_report(&p->node, w, &r)) {
        return;
    }
    if (p->log_len + LOG_ROW_MAX > LOG_BUFFER) {
        log_flush(p);
    }
    log_text(p, out ? "out," : "in,");
    log_number(p, tick, 0);
    log_text(p, ",");
    log_number(p, (double)tick * p->o.tick_ms * 1e-3, 3);
    log_text(p, ",");
    log_number(p, w, 0);
    log_text(p, ",");
    if (out) {
        log_number(p, r.stale ? 1 : 0, 0);
        log_text(p, ",");
        if (r.input_age_ticks != UINT32_MAX) {
            log_number(p, r.input_age_ticks, 0);
        }
    } else {
        log_text(p, ",");
    }
    const tire_input_t *in = &r.input;
    const double inputs[4] = {(double)in->ground_speed_mps, (double)in->wheel_speed_radps, (double)in->load_n,
                              (double)in->pressure_kpa};
    static const unsigned in_decimals[4] = {6, 6, 3, 3};
    for (unsigned k = 0; k < 4; k++) {
        log_text(p, ",");
        log_number(p, inputs[k], in_decimals[k]);
    }
    log_text(p, ",");
    if (in->drive_torque_valid) {
        log_number(p, (double)in->drive_torque_nm, 3);
    }
    const tire_output_t *o = &r.output;
    const double v[7] = {(double)o->drawbar_pull_n, (double)o->vertical_force_n, (double)o->wheel_torque_nm,
                         (double)o->motion_resistance_n, (double)o->rolling_resistance_torque_nm,
                         (double)o->sinkage_m * 1000.0, (double)o->slip};
    static const unsigned decimals[7] = {3, 3, 3, 3, 3, 4, 5};
    for (unsigned k = 0; k < 7; k++) {
        log_text(p, ",");
        if (out) {
            log_number(p, v[k], decimals[k]);
        }
    }
    log_text(p, ",");
    if (out) {
        log_number(p, o->status, 0);
        log_text(p, ",");
        log_number(p, r.can_status, 0);
    } else {
        log_text(p, ",");
    }
    log_text(p, "\n");
}

/* ---------------------------------------------------------- frames --- */

static void receive(port_t *p, const tire_can_frame_t *f)
{
    uint32_t w = 0;
    if (tire_node_receive(&p->node, f, &w) == TIRE_NODE_IN_WHEEL) {
        log_row(p, false, tire_node_ticks(&p->node) + 1U, w); /* the next tick steps with it */
    }
}

/* One tick of the node and its log. */
static void tick(port_t *p)
{
    if (tire_node_tick(&p->node)) {
        for (unsigned w = 0; w < p->o.wheels; w++) {
            log_row(p, true, tire_node_ticks(&p->node), w);
        }
    }
}

static tire_node_tx_t socket_send(void *context, const tire_can_frame_t *frame)
{
    port_t *p = context;
    struct can_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = frame->extended ? (frame->id | CAN_EFF_FLAG) : frame->id;
    f.can_dlc = frame->dlc;
    memcpy(f.data, frame->data, frame->dlc);
    const ssize_t w = write(p->sock, &f, sizeof f);
    if (w == (ssize_t)sizeof f) {
        return TIRE_NODE_TX_SENT;
    }
    /* a full queue: the frame waits in its slot; ENETDOWN and the like lose it, the node goes on */
    return (w < 0 && (errno == EAGAIN || errno == ENOBUFS)) ? TIRE_NODE_TX_BUSY : TIRE_NODE_TX_LOST;
}

static void drain_socket(port_t *p)
{
    struct can_frame f;
    for (;;) {
        const ssize_t r = read(p->sock, &f, sizeof f);
        if (r == (ssize_t)sizeof f) {
            if ((f.can_id & CAN_ERR_FLAG) != 0U) {
                p->error_frames++;
                continue;
            }
            tire_can_frame_t frame;
            frame.extended = (f.can_id & CAN_EFF_FLAG) != 0U;
            frame.id = f.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
            frame.dlc = f.can_dlc;
            memcpy(frame.data, f.data, sizeof frame.data);
            receive(p, &frame);
        } else if (r < 0 && errno == EINTR) {
            continue;
        } else {
            break; /* EAGAIN: drained; ENETDOWN while the interface is down: nothing to read, keep going */
        }
    }
}

/* ---------------------------------------------------------- replay --- */

typedef struct {
    double t_s;
    tire_can_frame_t frame;
} logged_frame_t;

static tire_node_tx_t replay_send(void *context, const tire_can_frame_t *frame)
{
    const port_t *p = context;
    const double t = p->replay_origin_s + (double)tire_node_ticks(&p->node) * p->o.tick_ms * 1e-3;
    printf("(%.6f) replay %0*X#", t, frame->extended ? 8 : 3, (unsigned)frame->id);
    for (unsigned k = 0; k < frame->dlc; k++) {
        printf("%02X", frame->data[k]);
    }
    printf("\n");
    return TIRE_NODE_TX_SENT;
}

/* The whole log, checked before the first tick (a bad line stops the replay with its line). */
static logged_frame_t *read_log(const char *path, size_t *count)
{
    FILE *in = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
    if (in == NULL) {
        fprintf(stderr, "tirenode: --replay: cannot open '%s': %s\n", path, strerror(errno));
        exit(1);
    }
    logged_frame_t *frames = NULL;
    size_t n = 0;
    size_t cap = 0;
    char line[256];
    unsigned long line_no = 0;
    while (fgets(line, sizeof line, in) != NULL) {
        line_no++;
        if (strchr(line, '\n') == NULL && !feof(in)) {
            fprintf(stderr, "tirenode: %s:%lu: line longer than 254 characters\n", path, line_no);
            exit(1);
        }
        if (line[strspn(line, " \t\r\n")] == '\0') {
            continue;
        }
        candump_frame_t f;
        const char *what = candump_parse_line(line, &f);
        if (what == NULL && !f.has_time) {
            what = "no timestamp: a replay needs candump -L or candump -t a|d|z";
        }
        if (what != NULL) {
            fprintf(stderr, "tirenode: %s:%lu: %s\n", path, line_no, what);
            exit(1);
        }
        if (f.remote || (f.id & CANDUMP_ERR_FLAG) != 0U) {
            continue; /* no data for the node */
        }
        if (n > 0 && f.t_s < frames[n - 1].t_s) {
            fprintf(stderr, "tirenode: %s:%lu: time goes back (%.6f after %.6f)\n", path, line_no, f.t_s,
                    frames[n - 1].t_s);
            exit(1);
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 4096;
            frames = realloc(frames, cap * sizeof *frames);
            if (frames == NULL) {
                fprintf(stderr, "tirenode: %s:%lu: out of memory\n", path, line_no);
                exit(1);
            }
        }
        frames[n].t_s = f.t_s;
        frames[n].frame.id = f.id;
        frames[n].frame.extended = f.extended;
        frames[n].frame.dlc = f.dlc;
        memcpy(frames[n].frame.data, f.data, sizeof f.data);
        n++;
    }
    if (ferror(in)) {
        fprintf(stderr, "tirenode: %s:%lu: %s\n", path, line_no + 1, strerror(errno));
        exit(1);
    }
    if (in != stdin) {
        fclose(in);
    }
    if (n == 0) {
        fprintf(stderr, "tirenode: %s: no frames to replay\n", path);
        exit(1);
    }
    *count = n;
    return frames;
}

/* Tick k happens at origin + k * tick, after every frame logged up to that
 * time; origin is one tick before the first frame. As on the bare-metal
 * port: frames, tick, transmit. */
static uint64_t replay(port_t *p)
{
    size_t n = 0;
    logged_frame_t *frames = read_log(p->o.replay, &n);
    const double tick_s = p->o.tick_ms * 1e-3;
    p->replay_origin_s = frames[0].t_s - tick_s;
    const double span_s = (p->o.duration_s > 0.0) ? p->o.duration_s : frames[n - 1].t_s - p->replay_origin_s;
    const uint64_t ticks = (uint64_t)llround(span_s / tick_s);
    size_t next = 0;
    for (uint64_t k = 1; k <= ticks; k++) {
        const long long now_us = (long long)(k * p->o.tick_ms * 1000ULL);
        while (next < n && llround((frames[next].t_s - p->replay_origin_s) * 1e6) <= now_us) {
            receive(p, &frames[next++].frame);
        }
        tick(p);
        tire_node_transmit(&p->node, replay_send, p);
    }
    free(frames);
    return ticks;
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
    /* Kernel filter: the proprietary-B range and J1939 network management
     * (Address Claimed, Request), or the node's 64 identifiers (11-bit);
     * foreign messages inside it are counted as unknown. */
    struct can_filter filter[3];
    size_t filters = 0;
    if (o->can.ids.j1939) {
        static const uint32_t pdu_formats[3] = {0xFFU, 0xEEU, 0xEAU};
        for (size_t k = 0; k < 3; k++) {
            filter[k].can_id = CAN_EFF_FLAG | (pdu_formats[k] << 16U);
            filter[k].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | 0x03FF0000U; /* EDP, DP and PF */
        }
        filters = 3;
    } else {
        filter[0].can_id = o->can.ids.base_id & 0x7C0U;
        filter[0].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | 0x7C0U;
        filters = 1;
    }
    const can_err_mask_t err_mask = CAN_ERR_MASK;
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filter, (socklen_t)(filters * sizeof filter[0])) != 0 ||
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

/* The socket loop until SIGINT/SIGTERM or --duration-s; the signal's number, or 0. */
static int run_bus(port_t *p)
{
    p->sock = open_socket(&p->o);
    if (p->o.rt) {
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
    its.it_interval.tv_nsec = (long)p->o.tick_ms * 1000000L;
    its.it_value = its.it_interval;
    timerfd_settime(tfd, 0, &its, NULL);
    struct epoll_event ev;
    memset(&ev, 0, sizeof ev);
    ev.events = EPOLLIN;
    ev.data.fd = p->sock;
    epoll_ctl(ep, EPOLL_CTL_ADD, p->sock, &ev);
    ev.data.fd = tfd;
    epoll_ctl(ep, EPOLL_CTL_ADD, tfd, &ev);
    ev.data.fd = sfd;
    epoll_ctl(ep, EPOLL_CTL_ADD, sfd, &ev);
    const uint64_t max_ticks = (p->o.duration_s > 0.0) ? (uint64_t)(p->o.duration_s * 1000.0 / p->o.tick_ms) : 0U;
    uint64_t ticks = 0;
    bool running = true;
    int exit_signal = 0;
    while (running) {
        struct epoll_event events[4];
        const int ne = epoll_wait(ep, events, 4, 100);
        for (int e = 0; e < ne; e++) {
            const int fd = events[e].data.fd;
            if (fd == p->sock) {
                drain_socket(p);
                tire_node_transmit(&p->node, socket_send, p); /* answers to requests and claims go out at once */
            } else if (fd == tfd) {
                uint64_t expirations = 0;
                if (read(tfd, &expirations, sizeof expirations) == (ssize_t)sizeof expirations && expirations > 0U) {
                    /* A late wake-up is a deadline miss; the missed ticks are caught
                     * up (at most CATCH_UP) so the model's time keeps to the bus's. */
                    tire_node_add_deadline_misses(&p->node, (uint32_t)(expirations - 1U));
                    drain_socket(p); /* frames that came while the tick was late belong to it */
                    const uint64_t steps = (expirations < CATCH_UP) ? expirations : CATCH_UP;
                    for (uint64_t k = 0; k < steps && running; k++) {
                        tick(p);
                        ticks++;
                        running = !(max_ticks > 0U && ticks >= max_ticks);
                    }
                    tire_node_transmit(&p->node, socket_send, p);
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
    close(p->sock);
    return exit_signal;
}

static unsigned long long value(const port_t *p, tire_node_value_t v)
{
    uint32_t x = 0;
    (void)tire_node_value(&p->node, v, &x);
    return x;
}

static port_t port; /* large (log buffer): static, allocated once before the loop */

int main(int argc, char **argv)
{
    port_t *p = &port;
    parse(argc, argv, &p->o);
    p->log_fd = -1;
    if (p->o.log != NULL) {
        p->log_fd = open(p->o.log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (p->log_fd < 0 || write(p->log_fd, log_header, sizeof log_header - 1U) < 0) {
            die("--log: cannot write '%s'", p->o.log, 1);
        }
    }
    tire_node_config_t cfg;
    node_config(&p->o, &cfg);
    if (tire_node_init(&p->node, &cfg) != TIRE_OK) {
        die("the node rejected the configuration (a NAME field out of range?)%s", "", 1);
    }
    static const char *const link_names[3] = {"baseline link", "LSSVM link", "fixed-point LSSVM link"};
    if (p->o.replay == NULL) {
        char ids[96];
        if (cfg.ids.j1939) {
            snprintf(ids, sizeof ids, "J1939, NAME 0x%016llX, preferred address 0x%02X",
                     (unsigned long long)tire_j1939_name_pack(&cfg.name), cfg.ids.source_address);
        } else {
            snprintf(ids, sizeof ids, "11-bit identifiers from 0x%03X", cfg.ids.base_id);
        }
        fprintf(stderr, "tirenode: %s, %u wheel(s), tick %u ms, outputs every %u ms, %s, soil %s, %s\n", p->o.iface,
                p->o.wheels, p->o.tick_ms, p->o.out_ms, link_names[p->o.model], tire_soil_name(p->o.soil), ids);
    }
    const int exit_signal = (p->o.replay != NULL) ? (replay(p), 0) : run_bus(p);
    log_flush(p);
    if (p->log_fd >= 0) {
        close(p->log_fd);
    }
    static const char *const claim_states[3] = {"claiming", "claimed", "cannot claim"};
    char address[64] = "11-bit";
    if (cfg.ids.j1939) {
        snprintf(address, sizeof address, "address 0x%02llX %s, %llu contentions", value(p, TIRE_NODE_SOURCE_ADDRESS),
                 claim_states[tire_node_claim_state(&p->node)], value(p, TIRE_NODE_ADDRESS_CONTENTIONS));
    }
    fprintf(stderr,
            "tirenode: exit%s%s after %lu ticks: %llu deadline misses, rx %llu accepted, %llu bad CRC, "
            "%llu bad counter, %llu bad length, %llu unknown id, %llu foreign SA, %llu error frames, "
            "%llu stale events, tx %llu dropped, %s\n",
            exit_signal ? " on " : "", exit_signal ? strsignal(exit_signal) : "",
            (unsigned long)tire_node_ticks(&p->node), value(p, TIRE_NODE_DEADLINE_MISSES),
            value(p, TIRE_NODE_RX_ACCEPTED), value(p, TIRE_NODE_RX_BAD_CRC), value(p, TIRE_NODE_RX_BAD_COUNTER),
            value(p, TIRE_NODE_RX_BAD_LENGTH), value(p, TIRE_NODE_RX_UNKNOWN_ID), value(p, TIRE_NODE_RX_FOREIGN_SA),
            (unsigned long long)p->error_frames, value(p, TIRE_NODE_STALE_EVENTS), value(p, TIRE_NODE_TX_DROPS),
            address);
    return 0;
}
