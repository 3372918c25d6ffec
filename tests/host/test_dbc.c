/* SPDX-License-Identifier: MIT */
/*
 * test-dbc - proves that a DBC file and the codec agree: parses every BO_,
 * SG_ and GenMsgCycleTime of the file, then for every message packs random
 * values with the codec and reads them back through the DBC's bit layout,
 * and builds frames through the DBC and unpacks them with the codec; the
 * Address Claimed message against the NAME packing of tire_j1939.h.
 * The node configuration the DBC was written for comes as tire-dbc's
 * options (--ids, --sa, --base-id, --vehicle-sa). Host only (reads a
 * file). Last line "N passed, N failed".
 *
 * test-dbc [options] --frames: prints frames built by the codec, one per
 * line, with the values the codec's unpack gives for them, for the
 * independent check with canmatrix (tests/host/dbc_canmatrix.py):
 *   ID EXTENDED DATA MESSAGE SIGNAL=VALUE ...   (VALUE a number, err or na)
 * random values, error and not-available codes among them.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can_options.h"
#include "harness.h"
#include "tire_can.h"
#include "tire_j1939.h"

#define MAX_MSGS 64
#define MAX_SIGS 32

typedef struct {
    char name[48];
    int mux; /* -1: plain, -2: multiplexer, else page */
    unsigned start;
    unsigned length;
    bool little_endian;
    bool is_signed;
    double factor;
    double offset;
} dbc_signal_t;

typedef struct {
    unsigned long id;
    char name[48];
    unsigned dlc;
    unsigned cycle_ms;
    bool has_cycle;
    unsigned nsig;
    dbc_signal_t sig[MAX_SIGS];
} dbc_message_t;

static dbc_message_t msgs[MAX_MSGS];
static unsigned nmsgs;
static const char *dbc_path;
static tire_can_ids_t node_ids;    /* the configuration the DBC was written for */
static uint8_t vehicle_sa;

/* The DBC's identifier: bit 31 for 29 bits. */
static unsigned long dbc_id_of(uint32_t id, bool extended)
{
    return (unsigned long)id | (extended ? 0x80000000UL : 0UL);
}

static bool parse(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        printf("cannot open %s\n", path);
        return false;
    }
    char line[512];
    dbc_message_t *cur = NULL;
    while (fgets(line, sizeof line, f) != NULL) {
        unsigned long id;
        char name[48];
        unsigned dlc;
        char sender[48];
        if (sscanf(line, "BO_ %lu %47[^:]: %u %47s", &id, name, &dlc, sender) == 4 && nmsgs < MAX_MSGS) {
            cur = &msgs[nmsgs++];
            memset(cur, 0, sizeof *cur);
            cur->id = id;
            snprintf(cur->name, sizeof cur->name, "%s", name);
            cur->dlc = dlc;
            continue;
        }
        if (strncmp(line, " SG_ ", 5) == 0 && cur != NULL && cur->nsig < MAX_SIGS) {
            dbc_signal_t *s = &cur->sig[cur->nsig];
            char mux[8] = "";
            char layout[64];
            /* " SG_ Name [M|mN] : start|len@1+ (f,o) ..." */
            char *colon = strchr(line, ':');
            if (colon == NULL) {
                continue;
            }
            *colon = '\0';
            if (sscanf(line + 5, "%47s %7s", s->name, mux) < 1) {
                continue;
            }
            s->mux = (mux[0] == 'M') ? -2 : ((mux[0] == 'm') ? atoi(mux + 1) : -1);
            char order;
            char sign;
            if (sscanf(colon + 1, " %u|%u@%c%c (%lf,%lf) %63s", &s->start, &s->length, &order, &sign, &s->factor,
                       &s->offset, layout) < 6) {
                continue;
            }
            s->little_endian = (order == '1');
            s->is_signed = (sign == '-');
            cur->nsig++;
            continue;
        }
        unsigned cycle;
        if (sscanf(line, "BA_ \"GenMsgCycleTime\" BO_ %lu %u;", &id, &cycle) == 2) {
            for (unsigned m = 0; m < nmsgs; m++) {
                if (msgs[m].id == id) {
                    msgs[m].cycle_ms = cycle;
                    msgs[m].has_cycle = true;
                }
            }
        }
    }
    fclose(f);
    return nmsgs > 0;
}

static uint64_t raw_get(const uint8_t data[8], const dbc_signal_t *s)
{
    uint64_t v = 0;
    for (unsigned b = 0; b < s->length; b++) {
        const unsigned bit = s->start + b; /* Intel: bit k of the little-endian 64-bit payload */
        v |= (uint64_t)((data[bit / 8] >> (bit % 8)) & 1U) << b;
    }
    return v;
}

static void raw_set(uint8_t data[8], const dbc_signal_t *s, uint64_t v)
{
    for (unsigned b = 0; b < s->length; b++) {
        const unsigned bit = s->start + b;
        data[bit / 8] = (uint8_t)((data[bit / 8] & ~(1U << (bit % 8))) | (((v >> b) & 1U) << (bit % 8)));
    }
}

static const dbc_signal_t *find(const dbc_message_t *m, const char *name)
{
    for (unsigned k = 0; k < m->nsig; k++) {
        if (strcmp(m->sig[k].name, name) == 0) {
            return &m->sig[k];
        }
    }
    return NULL;
}

/* The message a DBC identifier carries in this configuration (inputs from
 * the vehicle's address, outputs from the node's). */
static bool classify(const dbc_message_t *d, tire_msg_t *msg, uint32_t *wheel)
{
    const bool extended = (d->id & 0x80000000UL) != 0U;
    const uint32_t id = (uint32_t)(d->id & 0x1FFFFFFFUL);
    if (extended != node_ids.j1939 || (tire_can_classify(&node_ids, id, extended, msg, wheel) != TIRE_OK)) {
        return false;
    }
    const uint8_t sa = tire_can_messages[*msg].node_to_vehicle ? node_ids.source_address : vehicle_sa;
    return !node_ids.j1939 || (id & 0xFFU) == sa;
}

static bool is_address_claimed(const dbc_message_t *d)
{
    tire_can_frame_t f;
    tire_j1939_address_claimed_frame(0U, node_ids.source_address, &f);
    return node_ids.j1939 && d->id == dbc_id_of(f.id, true);
}

/* The codec's name of signal s of message msg (node status: by page). */
static const char *codec_name(tire_msg_t msg, unsigned page, unsigned s)
{
    return (msg == TIRE_MSG_NODE_STATUS) ? tire_can_status_names[(page * 3U) + s] : tire_can_messages[msg].signals[s].name;
}

static uint32_t rng_state = 0x9E3779B9U;
static double uniform(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return (double)rng_state / 4294967296.0;
}

static void test_structure(void)
{
    unsigned expected = node_ids.j1939 ? 1U : 0U; /* Address Claimed */
    for (unsigned m = 0; m < (unsigned)TIRE_MSG_COUNT; m++) {
        expected += tire_can_messages[m].per_wheel ? TIRE_CAN_WHEELS : 1U;
    }
    TH_CHECK(nmsgs == expected);
    unsigned claims = 0;
    for (unsigned k = 0; k < nmsgs; k++) {
        const dbc_message_t *d = &msgs[k];
        tire_msg_t msg;
        uint32_t wheel;
        TH_CHECK(((d->id & 0x80000000UL) != 0U) == node_ids.j1939); /* 29-bit IDs carry bit 31 */
        TH_CHECK(d->dlc == TIRE_CAN_DLC);
        if (is_address_claimed(d)) {
            claims++;
            continue; /* test_address_claimed */
        }
        if (!TH_CHECK(classify(d, &msg, &wheel))) {
            printf("  %s: id %lx is not the codec's\n", d->name, d->id);
            continue;
        }
        TH_CHECK(d->has_cycle && d->cycle_ms == tire_can_messages[msg].cycle_ms);
        const dbc_signal_t *crc = find(d, "Crc");
        const dbc_signal_t *ctr = find(d, "Counter");
        TH_CHECK(crc != NULL && crc->start == 0 && crc->length == 8);
        TH_CHECK(ctr != NULL && ctr->start == 8 && ctr->length == 4);
        const unsigned pages = (msg == TIRE_MSG_NODE_STATUS) ? TIRE_CAN_STATUS_PAGES : 1U;
        for (unsigned page = 0; page < pages; page++) {
            for (unsigned s = 0; s < tire_can_messages[msg].signal_count; s++) {
                const dbc_signal_t *ds = find(d, codec_name(msg, page, s));
                if (!TH_CHECK(ds != NULL)) {
                    printf("  %s: signal %s missing\n", d->name, codec_name(msg, page, s));
                    continue;
                }
                const tire_can_signal_t *cs = &tire_can_messages[msg].signals[s];
                TH_CHECK(ds->little_endian && !ds->is_signed);
                TH_CHECK(ds->start == cs->start_bit && ds->length == cs->bits);
                TH_REL(ds->factor, (double)cs->factor, 1e-6);
                TH_NEAR(ds->offset, (double)cs->offset, 1e-6 * fabs((double)cs->offset));
                TH_CHECK(ds->mux == ((msg == TIRE_MSG_NODE_STATUS) ? (int)page : -1));
            }
        }
    }
    TH_CHECK(claims == (node_ids.j1939 ? 1U : 0U));
}

/* Address Claimed read through the DBC gives the NAME fields tire_j1939 packed. */
static void test_address_claimed(void)
{
    if (!node_ids.j1939) {
        TH_CHECK(nmsgs > 0); /* 11-bit: no network management */
        return;
    }
    const dbc_message_t *d = NULL;
    for (unsigned k = 0; k < nmsgs; k++) {
        d = is_address_claimed(&msgs[k]) ? &msgs[k] : d;
    }
    if (!TH_CHECK(d != NULL)) {
        return;
    }
    for (unsigned rep = 0; rep < 200; rep++) {
        tire_j1939_name_t n;
        n.identity_number = (uint32_t)(uniform() * 2097152.0);
        n.manufacturer_code = (uint16_t)(uniform() * 2048.0);
        n.ecu_instance = (uint8_t)(uniform() * 8.0);
        n.function_instance = (uint8_t)(uniform() * 32.0);
        n.function = (uint8_t)(uniform() * 256.0);
        n.vehicle_system = (uint8_t)(uniform() * 128.0);
        n.vehicle_system_instance = (uint8_t)(uniform() * 16.0);
        n.industry_group = (uint8_t)(uniform() * 8.0);
        n.arbitrary_address_capable = uniform() < 0.5;
        tire_can_frame_t f;
        tire_j1939_address_claimed_frame(tire_j1939_name_pack(&n), node_ids.source_address, &f);
        const unsigned long want[9] = {n.identity_number, n.manufacturer_code, n.ecu_instance, n.function_instance,
                                       n.function, n.vehicle_system, n.vehicle_system_instance, n.industry_group,
                                       n.arbitrary_address_capable ? 1UL : 0UL};
        static const char *const names[9] = {"IdentityNumber", "ManufacturerCode", "EcuInstance", "FunctionInstance",
                                             "Function", "VehicleSystem", "VehicleSystemInstance", "IndustryGroup",
                                             "ArbitraryAddressCapable"};
        for (unsigned k = 0; k < 9; k++) {
            const dbc_signal_t *s = find(d, names[k]);
            if (TH_CHECK(s != NULL)) {
                TH_CHECK(raw_get(f.data, s) == want[k]);
            }
        }
    }
}

/* Codec packs, the DBC reads; the DBC builds, the codec unpacks. */
static void test_values(void)
{
    const tire_can_ids_t ids = node_ids;
    unsigned checked = 0;
    for (unsigned k = 0; k < nmsgs; k++) {
        const dbc_message_t *d = &msgs[k];
        tire_msg_t msg;
        uint32_t wheel;
        if (!classify(d, &msg, &wheel)) {
            continue;
        }
        const tire_can_message_t *cm = &tire_can_messages[msg];
        const unsigned pages = (msg == TIRE_MSG_NODE_STATUS) ? TIRE_CAN_STATUS_PAGES : 1U;
        for (unsigned rep = 0; rep < 100; rep++) {
            const unsigned page = rep % pages;
            tire_real_t v[TIRE_CAN_SIGNALS_MAX];
            for (unsigned s = 0; s < cm->signal_count; s++) {
                const double max_raw = (cm->signals[s].bits == 16U) ? 64255.0 : ((cm->signals[s].bits == 8U) ? 250.0 : 1.0);
                v[s] = (tire_real_t)((double)cm->signals[s].offset + (double)cm->signals[s].factor * floor(max_raw * uniform()));
            }
            uint8_t data[8];
            const uint8_t counter = (uint8_t)(rep & 15U);
            tire_can_pack(&ids, msg, wheel, counter, (msg == TIRE_MSG_NODE_STATUS) ? (uint8_t)page : 0xFU, v, NULL, data, NULL);
            TH_CHECK(raw_get(data, find(d, "Counter")) == counter);
            if (msg == TIRE_MSG_NODE_STATUS) {
                TH_CHECK(raw_get(data, find(d, "Page")) == page);
            }
            /* DBC reading of the codec's frame */
            for (unsigned s = 0; s < cm->signal_count; s++) {
                const dbc_signal_t *ds = find(d, codec_name(msg, page, s));
                const double phys = ((double)raw_get(data, ds) * ds->factor) + ds->offset;
                TH_NEAR(phys, (double)v[s], 0.5 * ds->factor + 1e-6 * fabs((double)v[s]));
            }
            /* DBC building, codec unpacking: same layout, CRC as the DBC comment says (bits no signal covers: 1) */
            uint8_t built[8];
            memset(built, 0xFF, sizeof built);
            raw_set(built, find(d, "Counter"), counter);
            if (msg == TIRE_MSG_NODE_STATUS) {
                raw_set(built, find(d, "Page"), page);
            }
            for (unsigned s = 0; s < cm->signal_count; s++) {
                const dbc_signal_t *ds = find(d, codec_name(msg, page, s));
                raw_set(built, ds, (uint64_t)llround(((double)v[s] - ds->offset) / ds->factor));
            }
            /* the PGN (J1939) or the 11-bit identifier */
            const uint16_t data_id = ids.j1939 ? (uint16_t)((d->id >> 8) & 0xFFFFU) : (uint16_t)(d->id & 0x7FFU);
            uint8_t crc_in[9] = {(uint8_t)(data_id & 0xFFU), (uint8_t)(data_id >> 8)};
            memcpy(&crc_in[2], &built[1], 7);
            raw_set(built, find(d, "Crc"), tire_crc8(crc_in, sizeof crc_in));
            tire_e2e_rx_t e2e = {false, 0};
            tire_real_t out[TIRE_CAN_SIGNALS_MAX];
            tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
            TH_CHECK(memcmp(built, data, sizeof built) == 0); /* the DBC's frame is the codec's, bit for bit */
            TH_CHECK(tire_can_unpack(&ids, msg, wheel, built, 8, &e2e, out, st) == TIRE_OK);
            for (unsigned s = 0; s < cm->signal_count; s++) {
                TH_CHECK(st[s] == TIRE_SIG_VALID);
                TH_NEAR(out[s], (double)v[s], 0.5 * (double)cm->signals[s].factor + 1e-6 * fabs((double)v[s]));
            }
            checked++;
        }
    }
    printf("     %u frames through both the DBC and the codec\n", checked);
}

/* --frames: codec-built frames and the codec's unpack of them, for canmatrix. */
static void print_frames(void)
{
    tire_can_ids_t vehicle = node_ids;
    vehicle.source_address = vehicle_sa;
    for (unsigned m = 0; m < (unsigned)TIRE_MSG_COUNT; m++) {
        const tire_can_message_t *cm = &tire_can_messages[m];
        const tire_can_ids_t *ids = cm->node_to_vehicle ? &node_ids : &vehicle;
        const unsigned wheels = cm->per_wheel ? TIRE_CAN_WHEELS : 1U;
        for (unsigned rep = 0; rep < 60U * wheels; rep++) {
            const uint32_t wheel = rep % wheels;
            const unsigned page = (m == (unsigned)TIRE_MSG_NODE_STATUS) ? rep % TIRE_CAN_STATUS_PAGES : 0xFU;
            tire_real_t v[TIRE_CAN_SIGNALS_MAX];
            bool avail[TIRE_CAN_SIGNALS_MAX];
            for (unsigned s = 0; s < cm->signal_count; s++) {
                const tire_can_signal_t *sig = &cm->signals[s];
                const double max_raw = (sig->bits == 16U) ? 64255.0 : ((sig->bits == 8U) ? 250.0 : 1.0);
                const double u = uniform();
                avail[s] = !(sig->bits > 1U && u < 0.1);                            /* not available */
                v[s] = (sig->bits > 1U && u > 0.9) ? (tire_real_t)(double)NAN             /* error */
                                                   : (tire_real_t)((double)sig->offset + (double)sig->factor * floor((max_raw + 1.0) * uniform()));
            }
            uint8_t data[8];
            tire_can_pack(ids, (tire_msg_t)m, wheel, (uint8_t)(rep & 15U), (uint8_t)page, v, avail, data, NULL);
            tire_e2e_rx_t e2e = {false, 0};
            tire_real_t out[TIRE_CAN_SIGNALS_MAX];
            tire_sig_state_t st[TIRE_CAN_SIGNALS_MAX];
            if (tire_can_unpack(ids, (tire_msg_t)m, wheel, data, 8, &e2e, out, st) != TIRE_OK) {
                printf("codec rejects its own frame\n");
                continue;
            }
            printf("%X %d ", (unsigned)tire_can_id(ids, (tire_msg_t)m, wheel), ids->j1939 ? 1 : 0);
            for (unsigned b = 0; b < 8; b++) {
                printf("%02X", data[b]);
            }
            printf(" %s Crc=%u Counter=%u", cm->name, data[0], data[1] & 15U);
            if (m == (unsigned)TIRE_MSG_NODE_STATUS) {
                printf(" Page=%u", page);
            }
            for (unsigned s = 0; s < cm->signal_count; s++) {
                printf(" %s=", codec_name((tire_msg_t)m, page, s));
                if (st[s] == TIRE_SIG_VALID) {
                    printf("%.9g", (double)out[s]);
                } else {
                    printf(st[s] == TIRE_SIG_ERROR ? "err" : "na");
                }
            }
            printf("\n");
        }
    }
    if (node_ids.j1939) {
        for (unsigned rep = 0; rep < 50; rep++) {
            tire_j1939_name_t n;
            tire_j1939_name_unpack(((uint64_t)(uniform() * 4294967296.0) << 32) | (uint64_t)(uniform() * 4294967296.0), &n);
            tire_can_frame_t f;
            tire_j1939_address_claimed_frame(tire_j1939_name_pack(&n), node_ids.source_address, &f);
            printf("%X 1 ", (unsigned)f.id);
            for (unsigned b = 0; b < 8; b++) {
                printf("%02X", f.data[b]);
            }
            printf(" AddressClaimed IdentityNumber=%lu ManufacturerCode=%u EcuInstance=%u FunctionInstance=%u Function=%u "
                   "VehicleSystem=%u VehicleSystemInstance=%u IndustryGroup=%u ArbitraryAddressCapable=%u\n",
                   (unsigned long)n.identity_number, n.manufacturer_code, n.ecu_instance, n.function_instance, n.function,
                   n.vehicle_system, n.vehicle_system_instance, n.industry_group, n.arbitrary_address_capable ? 1U : 0U);
        }
    }
}

int main(int argc, char **argv)
{
    can_options_t o;
    can_options_default(&o);
    bool frames = false;
    dbc_path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--frames") == 0) {
            frames = true;
        } else if (i + 1 < argc && strncmp(argv[i], "--", 2) == 0 && can_option("test-dbc", argv[i] + 2, argv[i + 1], &o)) {
            i++;
        } else if (argv[i][0] != '-' && dbc_path == NULL) {
            dbc_path = argv[i];
        } else {
            printf("usage: test-dbc [--ids j1939|11bit] [--sa N] [--base-id N] [--vehicle-sa N] (--frames | FILE.dbc)\n"
                   "0 passed, 1 failed\n");
            return 2;
        }
    }
    node_ids = o.ids;
    vehicle_sa = (o.vehicle_sa_count > 0) ? o.vehicle_sa[0] : CAN_OPTIONS_VEHICLE_SA;
    if (frames) {
        print_frames();
        return 0;
    }
    if (dbc_path == NULL) {
        dbc_path = "gen/tire.dbc";
    }
    if (!parse(dbc_path)) {
        printf("FAIL dbc: cannot parse %s\n0 passed, 1 failed\n", dbc_path);
        return 1;
    }
    printf("dbc: %u messages in %s\n", nmsgs, dbc_path);
    th_run("dbc: every message and signal of the codec, same IDs, layout, scaling, cycle", test_structure);
    th_run("dbc: codec-packed frames read through the DBC and DBC-built frames unpacked by the codec", test_values);
    th_run("dbc: Address Claimed through the DBC gives the NAME fields (J1939)", test_address_claimed);
    return th_finish();
}
