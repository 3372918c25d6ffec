/*
 * candump.h - one line of a `candump -L` log: "(TIME) IFACE ID#DATA", ID 3
 * or 8 hex digits, DATA up to 8 bytes in hex or R (remote, optionally with
 * its length digit), optionally " R" / " T" after it (candump -x).
 *
 * An 8-digit ID is at most 1FFFFFFF (29 bits), or has bit 29 (CAN_ERR_FLAG,
 * 0x20000000) set: candump prints an error frame that way, "2000xxxx#...".
 * Such an ID is accepted (up to 3FFFFFFF) and reported as it is, so a user
 * of the frame must not take it for a data frame; bits 30 and 31 (the
 * kernel's RTR and EFF flags, never printed in the ID) are rejected.
 */
#ifndef CANDUMP_H
#define CANDUMP_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    double t_s;
    uint32_t id;
    bool extended; /* 29-bit identifier (8 digits) */
    bool remote;   /* remote frame "ID#R": a request, no data */
    uint8_t dlc;   /* data bytes (0 for a remote frame) */
    uint8_t data[8];
} candump_frame_t;

#define CANDUMP_ERR_FLAG 0x20000000U /* bit 29 of an 8-digit ID: an error frame */

/* Parses one line; NULL when it is a classic CAN frame, else what is wrong. */
const char *candump_parse_line(const char *line, candump_frame_t *frame);

#endif
