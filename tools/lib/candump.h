/* SPDX-License-Identifier: MIT */
/*
 * candump.h - one line of a candump log, checked strictly. Two forms:
 *   candump -L:  "(TIME) IFACE ID#DATA", DATA up to 8 bytes in hex or R
 *                (remote, optionally with its length digit), optionally
 *                " R" / " T" after it (candump -L -x);
 *   candump:     "[(TIME)] IFACE [TX|RX F F] ID [N] XX XX ...", with
 *                "remote request" for a remote frame and an optional
 *                ASCII column ('...', candump -a) or ERRORFRAME after the
 *                bytes; TIME only with -t: seconds (a, d, z) or
 *                "YYYY-MM-DD HH:MM:SS.UUUUUU" (A, local time).
 * ID has 3 hex digits (11-bit) or 8 (29-bit). An 8-digit ID is at most
 * 1FFFFFFF, or has bit 29 (CAN_ERR_FLAG, 0x20000000) set: candump prints an
 * error frame that way, "2000xxxx". Such an ID is accepted (up to
 * 3FFFFFFF) and reported as it is, so a user of the frame must not take it
 * for a data frame; bits 30 and 31 (the kernel's RTR and EFF flags, never
 * printed in the ID) are rejected. CAN FD frames are rejected.
 *
 * A line that starts with a tab is candump -e's description of the error
 * frame before it: candump_is_detail_line() tells, and the user skips it.
 * A "DROPCOUNT: dropped N CAN frame(s) ..." line (candump -d) says the
 * capture lost N frames there: candump_dropped() reads N.
 */
#ifndef CANDUMP_H
#define CANDUMP_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    bool has_time; /* the line had a timestamp */
    double t_s;    /* seconds (0 without a timestamp) */
    uint32_t id;
    bool extended; /* 29-bit identifier (8 digits) */
    bool remote;   /* remote frame: a request, no data */
    uint8_t dlc;   /* data bytes (0 for a remote frame) */
    uint8_t data[8];
} candump_frame_t;

#define CANDUMP_ERR_FLAG 0x20000000U /* bit 29 of an 8-digit ID: an error frame */

/* Parses one line; NULL when it is a classic CAN frame, else what is wrong. */
const char *candump_parse_line(const char *line, candump_frame_t *frame);

/* True for a candump -e error description line (it starts with a tab). */
bool candump_is_detail_line(const char *line);

/* True for a candump -d DROPCOUNT line; *dropped is its N. */
bool candump_dropped(const char *line, unsigned long *dropped);

#endif
