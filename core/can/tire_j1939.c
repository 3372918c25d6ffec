/* SPDX-License-Identifier: MIT */
/*
 * tire_j1939.c - J1939-81 NAME and address claim (tire_j1939.h).
 */
#include "tire_j1939.h"

#define PF_REQUEST ((uint32_t)0xEAU)
#define PF_ADDRESS_CLAIMED ((uint32_t)0xEEU)
#define PRIORITY_NM ((uint32_t)6U) /* J1939-81: Address Claimed at priority 6 */
#define SELF_CONFIG_COUNT (((uint32_t)TIRE_J1939_SELF_CONFIG_LAST - (uint32_t)TIRE_J1939_SELF_CONFIG_FIRST) + 1U)
#define CANNOT_CLAIM_DELAY_SPAN 154U /* J1939-81: the answer's delay is 0 .. 153 ms */
#define AAC_BIT 63U

void tire_j1939_name_default(tire_j1939_name_t *name)
{
    if (name != NULL) {
        name->identity_number = 0U;
        name->manufacturer_code = 0U;
        name->ecu_instance = 0U;
        name->function_instance = 0U;
        name->function = 0U;
        name->vehicle_system = 0U;
        name->vehicle_system_instance = 0U;
        name->industry_group = TIRE_J1939_INDUSTRY_AGRICULTURE;
        name->arbitrary_address_capable = true;
    }
}

int8_t tire_j1939_name_check(const tire_j1939_name_t *name)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (name != NULL) {
        const bool fits = (name->identity_number <= 0x1FFFFFU) && (name->manufacturer_code <= 0x7FFU) &&
                          (name->ecu_instance <= 7U) && (name->function_instance <= 0x1FU) &&
                          (name->vehicle_system <= 0x7FU) && (name->vehicle_system_instance <= 0x0FU) &&
                          (name->industry_group <= 7U);
        rc = fits ? TIRE_OK : TIRE_ERR_CONFIG;
    }
    return rc;
}

/* Bit layout from bit 0 (J1939-81): identity 21, manufacturer 11, ECU
 * instance 3, function instance 5, function 8, reserved 1, vehicle system 7,
 * vehicle system instance 4, industry group 3, arbitrary address capable 1. */
/* cppcheck-suppress misra-c2012-8.7 ; deviation D1: public API, called from outside core/ */
uint64_t tire_j1939_name_pack(const tire_j1939_name_t *name)
{
    uint64_t v = 0U;
    if (name != NULL) {
        v = ((uint64_t)name->identity_number) & 0x1FFFFFU;
        v |= (((uint64_t)name->manufacturer_code) & 0x7FFU) << 21U;
        v |= (((uint64_t)name->ecu_instance) & 0x07U) << 32U;
        v |= (((uint64_t)name->function_instance) & 0x1FU) << 35U;
        v |= ((uint64_t)name->function) << 40U;
        v |= (((uint64_t)name->vehicle_system) & 0x7FU) << 49U;
        v |= (((uint64_t)name->vehicle_system_instance) & 0x0FU) << 56U;
        v |= (((uint64_t)name->industry_group) & 0x07U) << 60U;
        v |= name->arbitrary_address_capable ? (((uint64_t)1U) << AAC_BIT) : 0U;
    }
    return v;
}

void tire_j1939_name_unpack(uint64_t value, tire_j1939_name_t *name)
{
    if (name != NULL) {
        name->identity_number = (uint32_t)(value & 0x1FFFFFU);
        name->manufacturer_code = (uint16_t)((value >> 21U) & 0x7FFU);
        name->ecu_instance = (uint8_t)((value >> 32U) & 0x07U);
        name->function_instance = (uint8_t)((value >> 35U) & 0x1FU);
        name->function = (uint8_t)((value >> 40U) & 0xFFU);
        name->vehicle_system = (uint8_t)((value >> 49U) & 0x7FU);
        name->vehicle_system_instance = (uint8_t)((value >> 56U) & 0x0FU);
        name->industry_group = (uint8_t)((value >> 60U) & 0x07U);
        name->arbitrary_address_capable = ((value >> AAC_BIT) & 1U) != 0U;
    }
}

/* cppcheck-suppress misra-c2012-8.7 ; deviation D1: public API, called from outside core/ */
void tire_j1939_address_claimed_frame(uint64_t name, uint8_t sa, tire_can_frame_t *frame)
{
    if (frame != NULL) {
        frame->id = (PRIORITY_NM << 26U) | (PF_ADDRESS_CLAIMED << 16U) | ((uint32_t)TIRE_J1939_ADDRESS_GLOBAL << 8U) | sa;
        frame->extended = true;
        frame->dlc = 8U;
        for (uint32_t i = 0U; i < 8U; i++) {
            const uint32_t shift = 8U * i;
            frame->data[i] = (uint8_t)((name >> shift) & 0xFFU);
        }
    }
}

/* PDU format of a J1939 identifier; 0 (never a PF used here) unless the
 * frame is extended with EDP = DP = 0. */
static uint32_t pdu_format(const tire_can_frame_t *frame)
{
    uint32_t pf = 0U;
    if (frame->extended && (((frame->id >> 24U) & 0x03U) == 0U)) {
        pf = (frame->id >> 16U) & 0xFFU;
    }
    return pf;
}

/* cppcheck-suppress misra-c2012-8.7 ; deviation D1: public API, called from outside core/ */
int8_t tire_j1939_claimed_name(const tire_can_frame_t *frame, uint64_t *name)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((frame != NULL) && (name != NULL)) {
        rc = TIRE_ERR_FRAME_ID;
        if ((pdu_format(frame) == PF_ADDRESS_CLAIMED) && (frame->dlc == 8U)) {
            uint64_t v = 0U;
            for (uint32_t i = 0U; i < 8U; i++) {
                const uint32_t shift = 8U * i;
                v |= ((uint64_t)frame->data[i]) << shift;
            }
            *name = v;
            rc = TIRE_OK;
        }
    }
    return rc;
}

static bool in_self_config(uint32_t address)
{
    return (address >= TIRE_J1939_SELF_CONFIG_FIRST) && (address <= TIRE_J1939_SELF_CONFIG_LAST);
}

static void mark_taken(tire_j1939_t *claim, uint32_t address)
{
    if (in_self_config(address)) {
        const uint32_t k = address - TIRE_J1939_SELF_CONFIG_FIRST;
        claim->taken[k / 8U] = (uint8_t)((uint32_t)claim->taken[k / 8U] | (1U << (k % 8U)));
    }
}

static bool is_taken(const tire_j1939_t *claim, uint32_t address)
{
    const uint32_t k = address - TIRE_J1939_SELF_CONFIG_FIRST;
    return (((uint32_t)claim->taken[k / 8U] >> (k % 8U)) & 1U) != 0U;
}

int8_t tire_j1939_start(tire_j1939_t *claim, const tire_j1939_name_t *name, uint8_t preferred_address,
                        uint32_t now_ms)
{
    int8_t rc = TIRE_OK;
    if ((claim == NULL) || (name == NULL)) {
        rc = TIRE_ERR_ARGUMENT;
    } else if ((tire_j1939_name_check(name) != TIRE_OK) || (preferred_address >= TIRE_J1939_ADDRESS_NULL)) {
        rc = TIRE_ERR_CONFIG;
    } else {
        claim->name = tire_j1939_name_pack(name);
        claim->state = TIRE_J1939_CLAIMING;
        claim->address = preferred_address;
        claim->claim_due = true;
        claim->claim_sent = false;
        claim->sent_ms = now_ms;
        claim->due_ms = now_ms;
        /* one seed per NAME: two nodes that cannot claim answer at different delays */
        claim->random = (uint32_t)(claim->name & 0xFFFFFFFFU) ^ (uint32_t)(claim->name >> 32U);
        claim->contentions = 0U;
        for (uint32_t i = 0U; i < sizeof claim->taken; i++) {
            claim->taken[i] = 0U;
        }
    }
    return rc;
}

static void cannot_claim(tire_j1939_t *claim, uint32_t now_ms)
{
    claim->state = TIRE_J1939_CANNOT_CLAIM;
    claim->address = TIRE_J1939_ADDRESS_NULL;
    claim->claim_due = true;
    claim->claim_sent = false;
    claim->due_ms = now_ms;
}

/* Another NAME, lower than ours, claimed our address. */
static void lose(tire_j1939_t *claim, uint32_t now_ms)
{
    bool moved = false;
    mark_taken(claim, claim->address);
    if (((claim->name >> AAC_BIT) & 1U) != 0U) {
        /* the next free address after ours, wrapping within 128-247 */
        const uint32_t from = in_self_config(claim->address) ? ((uint32_t)claim->address - TIRE_J1939_SELF_CONFIG_FIRST)
                                                             : (SELF_CONFIG_COUNT - 1U);
        for (uint32_t k = 1U; (k <= SELF_CONFIG_COUNT) && !moved; k++) {
            const uint32_t candidate = TIRE_J1939_SELF_CONFIG_FIRST + ((from + k) % SELF_CONFIG_COUNT);
            if (!is_taken(claim, candidate)) {
                claim->address = (uint8_t)candidate;
                claim->state = TIRE_J1939_CLAIMING;
                claim->claim_due = true;
                claim->claim_sent = false;
                moved = true;
            }
        }
    }
    if (!moved) {
        cannot_claim(claim, now_ms);
    }
}

static void on_claim(tire_j1939_t *claim, uint32_t sa, uint64_t name, uint32_t now_ms)
{
    if (name != claim->name) { /* our own NAME: our echo, nothing to settle */
        if ((sa == claim->address) && (claim->state != TIRE_J1939_CANNOT_CLAIM)) {
            claim->contentions++;
            if (name < claim->name) {
                lose(claim, now_ms);
            } else {
                claim->claim_due = true; /* we win: repeat the claim */
            }
        } else {
            mark_taken(claim, sa);
        }
    }
}

static void on_request(tire_j1939_t *claim, uint32_t now_ms)
{
    if (claim->state == TIRE_J1939_CANNOT_CLAIM) {
        /* Numerical Recipes' 32-bit LCG; the delay from its high bits */
        claim->random = (claim->random * 1664525U) + 1013904223U;
        claim->due_ms = now_ms + ((claim->random >> 16U) % CANNOT_CLAIM_DELAY_SPAN);
    }
    claim->claim_due = true;
}

int8_t tire_j1939_receive(tire_j1939_t *claim, const tire_can_frame_t *frame, uint32_t now_ms)
{
    int8_t handled = TIRE_ERR_ARGUMENT;
    uint64_t name = 0U;
    if ((claim == NULL) || (frame == NULL)) {
        /* handled stays TIRE_ERR_ARGUMENT */
    } else if (tire_j1939_claimed_name(frame, &name) == TIRE_OK) {
        on_claim(claim, frame->id & 0xFFU, name, now_ms);
        handled = 1;
    } else if ((pdu_format(frame) == PF_REQUEST) && (frame->dlc >= 3U)) {
        const uint32_t ps = (frame->id >> 8U) & 0xFFU;
        const uint32_t pgn = (uint32_t)frame->data[0] | ((uint32_t)frame->data[1] << 8U) |
                             ((uint32_t)frame->data[2] << 16U);
        const bool to_us = (ps == TIRE_J1939_ADDRESS_GLOBAL) ||
                           ((ps == claim->address) && (claim->state != TIRE_J1939_CANNOT_CLAIM));
        handled = TIRE_OK;
        if ((pgn == TIRE_J1939_PGN_ADDRESS_CLAIMED) && to_us) {
            on_request(claim, now_ms);
            handled = 1;
        }
    } else {
        handled = TIRE_OK; /* not network management */
    }
    return handled;
}

int8_t tire_j1939_due(const tire_j1939_t *claim, uint32_t now_ms, tire_can_frame_t *frame)
{
    int8_t due = TIRE_ERR_ARGUMENT;
    if ((claim != NULL) && (frame != NULL)) {
        /* a Cannot Claim answer waits for its delay (modular time: due when now - due_ms is "non-negative") */
        const bool waiting = (claim->state == TIRE_J1939_CANNOT_CLAIM) && ((now_ms - claim->due_ms) >= 0x80000000U);
        due = TIRE_OK;
        if (claim->claim_due && !waiting) {
            tire_j1939_address_claimed_frame(claim->name, claim->address, frame);
            due = 1;
        }
    }
    return due;
}

void tire_j1939_sent(tire_j1939_t *claim, uint32_t now_ms)
{
    if (claim != NULL) {
        claim->claim_due = false;
        if ((claim->state == TIRE_J1939_CLAIMING) && !claim->claim_sent) {
            claim->claim_sent = true; /* the wait runs from the first claim of this address */
            claim->sent_ms = now_ms;
        }
    }
}

int8_t tire_j1939_stands(tire_j1939_t *claim, uint32_t now_ms)
{
    int8_t stands = TIRE_ERR_ARGUMENT;
    if (claim != NULL) {
        if ((claim->state == TIRE_J1939_CLAIMING) && claim->claim_sent &&
            (!in_self_config(claim->address) || ((now_ms - claim->sent_ms) >= TIRE_J1939_CLAIM_WAIT_MS))) {
            claim->state = TIRE_J1939_CLAIMED;
        }
        stands = (claim->state == TIRE_J1939_CLAIMED) ? 1 : TIRE_OK;
    }
    return stands;
}

tire_j1939_state_t tire_j1939_state(const tire_j1939_t *claim)
{
    return (claim != NULL) ? claim->state : TIRE_J1939_CANNOT_CLAIM;
}

uint8_t tire_j1939_address(const tire_j1939_t *claim)
{
    return (claim != NULL) ? claim->address : (uint8_t)TIRE_J1939_ADDRESS_NULL;
}

uint32_t tire_j1939_contentions(const tire_j1939_t *claim)
{
    return (claim != NULL) ? claim->contentions : 0U;
}
