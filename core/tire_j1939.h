/* SPDX-License-Identifier: MIT */
/*
 * tire_j1939.h - SAE J1939-81 network management for the tire-force node:
 * the 64-bit NAME and the address-claim procedure (docs/can.md "Address
 * claim"). Portable C99 in the core's style: the caller owns the state,
 * passes the time, and sends the frames this module asks for; no OS calls,
 * no allocation, no static mutable state.
 *
 * The procedure (J1939-81):
 * - at start the node sends Address Claimed (PGN 60928, 0xEE00, to the
 *   global address 255, priority 6, data: the NAME little-endian) from its
 *   preferred address, and again in answer to a Request (PGN 59904, 0xEA00)
 *   for PGN 60928 sent to it or to 255;
 * - it sends nothing else until its claim stands: 250 ms after the claim
 *   when the address is in the self-configurable range 128-247, at once
 *   otherwise;
 * - when another node claims the same address, the lower NAME wins. A
 *   winner repeats its claim. A loser that is arbitrary-address capable
 *   claims the next address of 128-247 that nobody has claimed; otherwise
 *   (or when none is left) it sends Cannot Claim: Address Claimed from the
 *   null address 254, and afterwards only answers Requests for the claim,
 *   again with Cannot Claim, after a pseudo-random delay of 0-153 ms so that
 *   several such nodes do not collide.
 *
 * Cost: every function is constant time except tire_j1939_receive on a lost
 * contention, which scans the 120 self-configurable addresses once. Return
 * codes, costs and stack as tire.h states ("The return codes of the core").
 * The claim state keeps no pointer: the NAME is copied in.
 *
 * Threads, reentrancy and interrupts: no global mutable state; every
 * function is reentrant on distinct instances. One tire_j1939_t must not be
 * used from two contexts at once without the caller's lock: tire_node.h
 * calls it from its own receive, tick and transmit, in the node's context.
 * May run in an ISR: the NAME functions (default, check, pack, unpack), the
 * getters, tire_j1939_address_claimed_frame and tire_j1939_claimed_name
 * (O(1), pure or read-only), and the claim's own calls on a claim no other
 * context uses meanwhile (short; tire_j1939_receive's scan is bounded by
 * the self-configurable range). Nothing is shared between instances.
 */
#ifndef TIRE_J1939_H
#define TIRE_J1939_H

#include <stdbool.h>
#include <stdint.h>

#include "tire_can.h"

#ifdef __cplusplus
extern "C" {
#endif

/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_PGN_REQUEST 0xEA00U
/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_PGN_ADDRESS_CLAIMED 0xEE00U
/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_ADDRESS_GLOBAL 255U
/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_ADDRESS_NULL 254U
/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_SELF_CONFIG_FIRST 128U
/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_SELF_CONFIG_LAST 247U
/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_CLAIM_WAIT_MS 250U
/* cppcheck-suppress misra-c2012-2.5 ; deviation D1 */
#define TIRE_J1939_INDUSTRY_AGRICULTURE 2U

/* The NAME fields (J1939-81), each at most its width. */
typedef struct {
    uint32_t identity_number;        /* 21 bits: unique per unit of one manufacturer */
    uint16_t manufacturer_code;      /* 11 bits: assigned by SAE */
    uint8_t ecu_instance;            /* 3 bits */
    uint8_t function_instance;       /* 5 bits */
    uint8_t function;                /* 8 bits */
    uint8_t vehicle_system;          /* 7 bits */
    uint8_t vehicle_system_instance; /* 4 bits */
    uint8_t industry_group;          /* 3 bits: 2 agriculture and forestry */
    bool arbitrary_address_capable;  /* may move within 128-247 when it loses */
} tire_j1939_name_t;

/* The node's default NAME: industry group 2, arbitrary-address capable, the
 * other fields 0 (a product sets its SAE manufacturer code, its function and
 * a per-unit identity number). Cannot fail: does nothing for NULL. O(1);
 * stack at most 16 B. */
void tire_j1939_name_default(tire_j1939_name_t *name);
/* TIRE_OK when every field fits its width, TIRE_ERR_CONFIG when one does
 * not, TIRE_ERR_ARGUMENT for NULL. Keeps no pointer. O(1);
 * stack at most 16 B. */
int8_t tire_j1939_name_check(const tire_j1939_name_t *name);
/* The 64-bit NAME, bit 0 the identity number's least significant bit; the
 * lower value wins a contention. Pure conversions that cannot fail: each
 * field is masked to its width; pack gives 0 for NULL, unpack does nothing
 * for NULL. O(1); stack at most 16 B. */
uint64_t tire_j1939_name_pack(const tire_j1939_name_t *name);
void tire_j1939_name_unpack(uint64_t value, tire_j1939_name_t *name);

typedef enum {
    TIRE_J1939_CLAIMING = 0, /* claim sent (or to be sent), waiting for it to stand */
    TIRE_J1939_CLAIMED,      /* the address is the node's: other traffic allowed */
    TIRE_J1939_CANNOT_CLAIM  /* lost and no address left: silent but for Cannot Claim */
} tire_j1939_state_t;

/* Caller-owned claim state; fields are private (read them through the
 * functions below). */
typedef struct {
    uint64_t name;
    tire_j1939_state_t state;
    uint8_t address;          /* claimed or being claimed; 254 after Cannot Claim */
    bool claim_due;           /* an Address Claimed (or Cannot Claim) waits to be sent */
    bool claim_sent;          /* the current claim went out at sent_ms */
    uint32_t sent_ms;
    uint32_t due_ms;          /* a Cannot Claim answer is sent from this time on */
    uint32_t random;          /* state of the pseudo-random delay */
    uint32_t contentions;     /* claims of the node's address by another NAME */
    uint8_t taken[16];        /* 128-247 claimed by other NAMEs, one bit each */
} tire_j1939_t;

/* Starts the procedure at now_ms: the first Address Claimed is due at once.
 * Returns TIRE_OK; TIRE_ERR_ARGUMENT for NULL; TIRE_ERR_CONFIG for a NAME
 * tire_j1939_name_check rejects or a preferred address of 254 or 255. *claim
 * is not written on failure. O(1); stack at most 48 B. */
int8_t tire_j1939_start(tire_j1939_t *claim, const tire_j1939_name_t *name, uint8_t preferred_address,
                        uint32_t now_ms);

/* Offers a received frame. Returns 1 when it was network management (an
 * Address Claimed, or a Request for PGN 60928 to this node or to all): the
 * caller then does not treat it as data; TIRE_OK (0) for any other frame,
 * which leaves *claim unchanged; TIRE_ERR_ARGUMENT for NULL. Keeps no
 * pointer. O(1) but for a lost contention, which adds one scan of the 120
 * self-configurable addresses; stack at most 64 B. */
int8_t tire_j1939_receive(tire_j1939_t *claim, const tire_can_frame_t *frame, uint32_t now_ms);

/* The frame the procedure wants sent at now_ms, if any: returns 1 with
 * *frame written, TIRE_OK (0) when nothing is due (*frame not written),
 * TIRE_ERR_ARGUMENT for NULL. The caller sends it and reports success with
 * tire_j1939_sent(); a frame not sent stays due. tire_j1939_sent cannot
 * fail (does nothing for NULL). Both O(1); stack at most 16 B. */
int8_t tire_j1939_due(const tire_j1939_t *claim, uint32_t now_ms, tire_can_frame_t *frame);
void tire_j1939_sent(tire_j1939_t *claim, uint32_t now_ms);

/* Whether the node may send other traffic at now_ms: 1 when its claim
 * stands, TIRE_OK (0) while it does not, TIRE_ERR_ARGUMENT for NULL; a claim
 * that has waited its time becomes TIRE_J1939_CLAIMED here. O(1);
 * stack at most 16 B. */
int8_t tire_j1939_stands(tire_j1939_t *claim, uint32_t now_ms);

/* Getters that cannot fail: the state (TIRE_J1939_CANNOT_CLAIM for NULL),
 * the address in use (254 after Cannot Claim, and for NULL) and how often
 * another NAME claimed the node's address (0 for NULL). O(1);
 * stack at most 16 B. */
tire_j1939_state_t tire_j1939_state(const tire_j1939_t *claim);
uint8_t tire_j1939_address(const tire_j1939_t *claim);
uint32_t tire_j1939_contentions(const tire_j1939_t *claim);

/* The Address Claimed frame of NAME from source address sa (254: Cannot
 * Claim). Cannot fail: does nothing for NULL. O(1); stack at most 16 B. */
void tire_j1939_address_claimed_frame(uint64_t name, uint8_t sa, tire_can_frame_t *frame);
/* The NAME an Address Claimed frame carries: TIRE_OK with *name written;
 * TIRE_ERR_FRAME_ID for any other frame (*name not written);
 * TIRE_ERR_ARGUMENT for NULL. Keeps no pointer. O(1); stack at most 16 B. */
int8_t tire_j1939_claimed_name(const tire_can_frame_t *frame, uint64_t *name);

#ifdef __cplusplus
}
#endif

#endif /* TIRE_J1939_H */
