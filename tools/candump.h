/*
 * candump.h - one line of a `candump -L` log: "(TIME) IFACE ID#DATA", ID 3
 * or 8 hex digits, DATA up to 8 bytes in hex or R (remote), optionally
 * " R" / " T" after it (candump -x).
 */
#ifndef CANDUMP_H
#define CANDUMP_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    double t_s;
    uint32_t id;
    bool extended; /* 29-bit identifier */
    uint8_t dlc;   /* data bytes (0 for a remote frame) */
    uint8_t data[8];
} candump_frame_t;

/* Parses one line; NULL when it is a classic CAN frame, else what is wrong. */
const char *candump_parse_line(const char *line, candump_frame_t *frame);

#endif
