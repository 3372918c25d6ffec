/* SPDX-License-Identifier: MIT */
/*
 * tire_can.c - message tables, identifiers, E2E protection, pack/unpack.
 */
#include "tire_can.h"

#include "internal/tire_math.h"

/* Raw limits as uint32_t, the type of every raw value here (MISRA C:2012 10.x). */
#define NA2 ((uint32_t)0xFF00U)  /* 2-byte "not available" (J1939-71) */
#define ERR2 ((uint32_t)0xFE00U) /* 2-byte "error" */
#define MAX2 ((uint32_t)0xFAFFU) /* largest valid 2-byte raw value */
#define NA1 ((uint32_t)0xFFU)
#define ERR1 ((uint32_t)0xFEU)
#define MAX1 ((uint32_t)0xFAU)
#define PF_PROPRIETARY_B ((uint32_t)0xFFU)
/* Fills the unused signal slots of a message (MISRA C:2012 9.3: no partial initialiser). */
#define NO_SIGNAL {"", "", 0U, 0U, TIRE_R(0.0), TIRE_R(0.0)}
/* A status flag of TireResistance: bit k of byte 7 (TIRE_CAN_STATUS_*). */
#define FLAG(name, k) {(name), "", (uint8_t)(56U + (k)), 1U, TIRE_R(1.0), TIRE_R(0.0)}

/* Resolutions chosen for a tractor wheel (docs/can.md): loads to 64 kN,
 * torques to +-32 kN m, wheel speeds to +-132 rad/s, ground speed +-32 m/s. */
const tire_can_message_t tire_can_messages[TIRE_MSG_COUNT] = {
    {"TireWheelState", 0x10U, 0x00U, true, false, 10U, 3U,
     {{"WheelSpeed", "rad/s", 16U, 16U, TIRE_R(0.004), TIRE_R(-125.0)},
      {"GroundSpeed", "m/s", 32U, 16U, TIRE_R(0.001), TIRE_R(-32.0)},
      {"VerticalLoad", "N", 48U, 16U, TIRE_R(1.0), TIRE_R(0.0)}, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL,
      NO_SIGNAL, NO_SIGNAL}},
    {"TireWheelAux", 0x14U, 0x04U, true, false, 10U, 2U,
     {{"DriveTorque", "N.m", 16U, 16U, TIRE_R(1.0), TIRE_R(-32000.0)},
      {"InflationPressure", "kPa", 32U, 8U, TIRE_R(4.0), TIRE_R(0.0)}, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL,
      NO_SIGNAL, NO_SIGNAL, NO_SIGNAL}},
    {"TireForces", 0x20U, 0x10U, true, true, 10U, 3U,
     {{"DrawbarPull", "N", 16U, 16U, TIRE_R(1.0), TIRE_R(-32000.0)},
      {"VerticalForce", "N", 32U, 16U, TIRE_R(1.0), TIRE_R(0.0)},
      {"WheelTorque", "N.m", 48U, 16U, TIRE_R(1.0), TIRE_R(-32000.0)}, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL,
      NO_SIGNAL, NO_SIGNAL}},
    {"TireResistance", 0x24U, 0x14U, true, true, 10U, 9U,
     {{"RollingResistanceTorque", "N.m", 16U, 16U, TIRE_R(0.5), TIRE_R(0.0)},
      {"Sinkage", "m", 32U, 16U, TIRE_R(0.00001), TIRE_R(0.0)},
      {"Slip", "", 48U, 8U, TIRE_R(0.01), TIRE_R(-1.25)},
      FLAG("InputStale", 0U), FLAG("InputImplausible", 1U), FLAG("LinkEnvelope", 2U), FLAG("ValueSaturated", 3U),
      FLAG("Fallback", 4U), FLAG("SlipLimit", 5U)}},
    {"TireNodeStatus", 0x30U, 0x20U, false, true, 100U, 3U,
     {{"Value0", "", 16U, 16U, TIRE_R(1.0), TIRE_R(0.0)},
      {"Value1", "", 32U, 16U, TIRE_R(1.0), TIRE_R(0.0)},
      {"Value2", "", 48U, 16U, TIRE_R(1.0), TIRE_R(0.0)}, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL,
      NO_SIGNAL}},
    {"TireCommand", 0x40U, 0x21U, false, false, 0U, 2U,
     {{"SoilId", "", 16U, 8U, TIRE_R(1.0), TIRE_R(0.0)},
      {"LinkModel", "", 24U, 8U, TIRE_R(1.0), TIRE_R(0.0)}, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL, NO_SIGNAL,
      NO_SIGNAL, NO_SIGNAL}},
};

const char *const tire_can_status_names[TIRE_NODE_VALUES] = {
    "UptimeS", "DeadlineMisses", "TxDrops",
    "RxAccepted", "RxBadCrc", "RxBadCounter",
    "RxBadLength", "RxUnknownId", "StaleEvents",
    "TicksMod64k", "ActiveSoil", "ActiveLinkModel",
    "RxForeignSa", "SourceAddress", "AddressContentions",
};

void tire_can_ids_default(tire_can_ids_t *ids)
{
    if (ids != NULL) {
        ids->j1939 = true;
        ids->priority = 6U;          /* J1939 default for proprietary messages */
        ids->source_address = 0x8AU; /* a free address in the J1939 self-configurable range */
        ids->base_id = 0x300U;
    }
}

static uint32_t index_of(tire_msg_t msg, uint32_t wheel)
{
    uint32_t index = 0U;
    if (tire_can_messages[msg].per_wheel) {
        index = wheel % TIRE_CAN_WHEELS;
    }
    return index;
}

/* The arguments every function of a message checks: ids given, msg a message. */
static bool message_ok(const tire_can_ids_t *ids, tire_msg_t msg)
{
    return (ids != NULL) && ((uint32_t)msg < (uint32_t)TIRE_MSG_COUNT);
}

/* tire_can_data_id for checked arguments. */
static uint16_t data_id_of(const tire_can_ids_t *ids, tire_msg_t msg, uint32_t wheel)
{
    const tire_can_message_t *m = &tire_can_messages[msg];
    const uint32_t k = index_of(msg, wheel);
    return ids->j1939 ? (uint16_t)((PF_PROPRIETARY_B << 8U) | ((uint32_t)m->pgn_ext + k))
                      : (uint16_t)((ids->base_id + m->id11_offset + k) & 0x7FFU);
}

int32_t tire_can_data_id(const tire_can_ids_t *ids, tire_msg_t msg, uint32_t wheel)
{
    return message_ok(ids, msg) ? (int32_t)data_id_of(ids, msg, wheel) : TIRE_ERR_ARGUMENT;
}

int32_t tire_can_id(const tire_can_ids_t *ids, tire_msg_t msg, uint32_t wheel)
{
    int32_t result = TIRE_ERR_ARGUMENT;
    if (message_ok(ids, msg)) {
        const uint32_t data_id = data_id_of(ids, msg, wheel);
        uint32_t id = data_id;
        if (ids->j1939) {
            /* priority(3) EDP(1)=0 DP(1)=0 PF(8) PS(8) SA(8) */
            id = ((uint32_t)(ids->priority & 7U) << 26U) | (data_id << 8U) | ids->source_address;
        }
        result = (int32_t)id; /* at most 29 bits */
    }
    return result;
}

int8_t tire_can_classify(const tire_can_ids_t *ids, uint32_t id, bool extended, tire_msg_t *msg, uint32_t *wheel)
{
    bool found = false;
    const bool args_ok = (ids != NULL) && (msg != NULL) && (wheel != NULL);
    if (args_ok && (ids->j1939 == extended)) {
        for (uint32_t m = 0U; (m < (uint32_t)TIRE_MSG_COUNT) && !found; m++) {
            const uint32_t count = tire_can_messages[m].per_wheel ? TIRE_CAN_WHEELS : 1U;
            for (uint32_t k = 0U; (k < count) && !found; k++) {
                const uint32_t data_id = data_id_of(ids, (tire_msg_t)m, k);
                /* J1939: the PGN, whatever the priority and source address */
                const bool match = ids->j1939 ? ((((id >> 8U) & 0x3FFFFU)) == data_id) : (id == data_id);
                if (match) {
                    *msg = (tire_msg_t)m;
                    *wheel = k;
                    found = true;
                }
            }
        }
    }
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (args_ok) {
        rc = found ? TIRE_OK : TIRE_ERR_FRAME_ID;
    }
    return rc;
}

/* cppcheck-suppress misra-c2012-8.7 ; deviation D1: public API, called from outside core/ */
uint8_t tire_crc8(const uint8_t *data, size_t length)
{
    uint8_t crc = 0xFFU;
    for (size_t i = 0U; (data != NULL) && (i < length); i++) {
        crc = (uint8_t)(crc ^ data[i]);
        for (uint32_t b = 0U; b < 8U; b++) {
            const uint32_t shifted = ((uint32_t)crc << 1U) & 0xFFU;
            crc = (uint8_t)(((crc & 0x80U) != 0U) ? (shifted ^ 0x1DU) : shifted);
        }
    }
    return (uint8_t)(crc ^ 0xFFU);
}

/* CRC over the data ID (low byte, high byte) and payload bytes 1..7. */
static uint8_t frame_crc(uint16_t data_id, const uint8_t data[TIRE_CAN_DLC])
{
    uint8_t buf[9];
    buf[0] = (uint8_t)(data_id & 0xFFU);
    buf[1] = (uint8_t)(data_id >> 8U);
    for (uint32_t i = 1U; i < TIRE_CAN_DLC; i++) {
        buf[i + 1U] = data[i];
    }
    return tire_crc8(buf, sizeof buf);
}

/* The raw codes of a signal width (J1939-71): largest valid value, "error",
 * "not available". A flag has neither code: both are 0 there. */
typedef struct {
    uint32_t max;
    uint32_t error;
    uint32_t not_available;
} raw_codes_t;

static raw_codes_t raw_codes(uint8_t bits)
{
    raw_codes_t codes = {1U, 0U, 0U};
    if (bits == 16U) {
        codes.max = MAX2;
        codes.error = ERR2;
        codes.not_available = NA2;
    } else if (bits == 8U) {
        codes.max = MAX1;
        codes.error = ERR1;
        codes.not_available = NA1;
    } else {
        /* a flag: 0 or 1 */
    }
    return codes;
}

static uint64_t field_mask(uint8_t bits)
{
    return (((uint64_t)1U) << bits) - 1U;
}

/* The eight payload bytes as one little-endian word: bit k is bit k % 8 of byte k / 8. */
static uint64_t payload_load(const uint8_t *data)
{
    uint64_t payload = 0U;
    for (uint32_t i = 0U; i < TIRE_CAN_DLC; i++) {
        const uint32_t shift = 8U * i;
        payload |= ((uint64_t)data[i]) << shift;
    }
    return payload;
}

/* Raw value of a physical one; *saturated when it lay beyond the signal's range. */
static uint32_t raw_of(const tire_can_signal_t *sig, tire_real_t value, bool available, bool *saturated)
{
    const raw_codes_t codes = raw_codes(sig->bits);
    uint32_t raw = codes.not_available;
    if (available) {
        if (!tire_isfinite(value)) {
            raw = codes.error;
        } else {
            const tire_real_t scaled = ((value - sig->offset) / sig->factor) + TIRE_R(0.5);
            if (scaled < TIRE_R(0.0)) {
                raw = 0U;
                *saturated = *saturated || ((sig->bits > 1U) && (scaled < TIRE_R(-0.5)));
            } else if (scaled >= ((tire_real_t)codes.max + TIRE_R(1.0))) {
                raw = codes.max;
                *saturated = *saturated || (sig->bits > 1U);
            } else {
                raw = (uint32_t)scaled;
            }
        }
    }
    return raw;
}

int8_t tire_can_pack(const tire_can_ids_t *ids, tire_msg_t msg, uint32_t wheel, uint8_t counter, uint8_t page,
                     const tire_real_t *values, const bool *available, uint8_t data[TIRE_CAN_DLC], bool *saturated)
{
    int8_t result = TIRE_ERR_ARGUMENT;
    if (message_ok(ids, msg) && (values != NULL) && (data != NULL)) {
        const tire_can_message_t *m = &tire_can_messages[msg];
        bool sat = false;
        /* bits no signal covers: 1 (J1939-71 "not available") */
        uint64_t payload = ~((uint64_t)0xFFU << 8U);
        const uint32_t header = (((uint32_t)page & 0x0FU) << 4U) | ((uint32_t)counter & 0x0FU);
        payload |= ((uint64_t)header) << 8U;
        for (uint32_t s = 0U; s < m->signal_count; s++) {
            const tire_can_signal_t *sig = &m->signals[s];
            const bool avail = (available == NULL) || available[s];
            const uint32_t raw = raw_of(sig, values[s], avail, &sat);
            const uint64_t mask = field_mask(sig->bits) << sig->start_bit;
            payload = (payload & ~mask) | ((((uint64_t)raw) << sig->start_bit) & mask);
        }
        for (uint32_t i = 1U; i < TIRE_CAN_DLC; i++) {
            const uint32_t shift = 8U * i;
            data[i] = (uint8_t)((payload >> shift) & 0xFFU);
        }
        data[0] = frame_crc(data_id_of(ids, msg, wheel), data);
        if (saturated != NULL) {
            *saturated = sat;
        }
        result = TIRE_OK;
    }
    return result;
}

int8_t tire_can_unpack(const tire_can_ids_t *ids, tire_msg_t msg, uint32_t wheel, const uint8_t *data, uint8_t dlc,
                       tire_e2e_rx_t *e2e, tire_real_t *values, tire_sig_state_t *states)
{
    int8_t result = TIRE_OK;
    if (!message_ok(ids, msg) || (data == NULL) || (e2e == NULL) || (values == NULL) || (states == NULL)) {
        result = TIRE_ERR_ARGUMENT;
    } else if (dlc != TIRE_CAN_DLC) {
        result = TIRE_ERR_FRAME_LENGTH;
    } else if (frame_crc(data_id_of(ids, msg, wheel), data) != data[0]) {
        result = TIRE_ERR_FRAME_CRC;
    } else {
        const uint8_t counter = data[1] & 0x0FU;
        if (e2e->synced) {
            const uint8_t delta = (uint8_t)((counter - e2e->counter) & 0x0FU);
            if (delta == 0U) {
                result = TIRE_ERR_FRAME_REPEATED;
            } else if (delta > TIRE_CAN_MAX_DELTA) {
                result = TIRE_ERR_FRAME_COUNTER;
                e2e->counter = counter; /* resync on the next frame in sequence */
            } else {
                e2e->counter = counter;
            }
        } else {
            e2e->synced = true;
            e2e->counter = counter;
        }
    }
    if (result == TIRE_OK) {
        const tire_can_message_t *m = &tire_can_messages[msg];
        const uint64_t payload = payload_load(data);
        for (uint32_t s = 0U; s < m->signal_count; s++) {
            const tire_can_signal_t *sig = &m->signals[s];
            const raw_codes_t codes = raw_codes(sig->bits);
            const uint32_t raw = (uint32_t)((payload >> sig->start_bit) & field_mask(sig->bits));
            tire_sig_state_t st = TIRE_SIG_VALID;
            if (sig->bits > 1U) {
                if (raw >= codes.not_available) {
                    st = TIRE_SIG_NOT_AVAILABLE;
                } else if (raw > codes.max) {
                    st = TIRE_SIG_ERROR;
                } else {
                    st = TIRE_SIG_VALID;
                }
            }
            states[s] = st;
            values[s] = (st == TIRE_SIG_VALID) ? (((tire_real_t)raw * sig->factor) + sig->offset) : TIRE_R(0.0);
        }
    }
    return result;
}
