/*
 * candump.c - one line of a `candump -L` log, checked strictly.
 */
#include "candump.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

const char *candump_parse_line(const char *line, candump_frame_t *f)
{
    double *t = &f->t_s;
    uint8_t *data = f->data;
    char iface[32];
    char frame[64];
    int used = 0;
    f->remote = false;
    f->dlc = 0;
    if (sscanf(line, " (%lf) %31s %63s%n", t, iface, frame, &used) != 3 || !isfinite(*t)) {
        return "not a candump -L line '(TIME) IFACE ID#DATA'";
    }
    const char *rest = line + used;
    if (*rest != '\0' && !isspace((unsigned char)*rest)) {
        return "frame longer than 63 characters";
    }
    while (isspace((unsigned char)*rest)) {
        rest++;
    }
    if ((*rest == 'R' || *rest == 'T') && (rest[1] == '\0' || isspace((unsigned char)rest[1]))) {
        rest++; /* candump -x: received or transmitted */
        while (isspace((unsigned char)*rest)) {
            rest++;
        }
    }
    if (*rest != '\0') {
        return "unexpected text after the frame";
    }
    const char *hash = strchr(frame, '#');
    if (hash == NULL) {
        return "frame without '#'";
    }
    const size_t id_len = (size_t)(hash - frame);
    if (id_len != 3U && id_len != 8U) {
        return "identifier must have 3 (11-bit) or 8 (29-bit) hex digits";
    }
    uint32_t v = 0;
    for (size_t i = 0; i < id_len; i++) {
        const int d = hex_digit(frame[i]);
        if (d < 0) {
            return "identifier is not hexadecimal";
        }
        v = (v << 4U) | (uint32_t)d;
    }
    if (id_len == 3U && v > 0x7FFU) {
        return "11-bit identifier above 7FF";
    }
    if (v > 0x3FFFFFFFU) {
        return "identifier above 3FFFFFFF (29 bits, and bit 29 for an error frame)";
    }
    f->id = v;
    f->extended = (id_len == 8U);
    const char *p = hash + 1;
    if (p[0] == '#') {
        return "CAN FD frame: not decoded (the node's bus is classic CAN)";
    }
    if (p[0] == 'R') { /* remote frame, optionally with its length digit */
        f->remote = true;
        return (p[1] == '\0' || (isdigit((unsigned char)p[1]) && p[2] == '\0')) ? NULL : "bad remote frame";
    }
    const size_t n = strlen(p);
    if ((n % 2U) != 0U) {
        return "odd number of hex digits in the data";
    }
    if (n > 16U) {
        return "more than 8 data bytes";
    }
    for (size_t i = 0; i < n / 2U; i++) {
        const int hi = hex_digit(p[2U * i]);
        const int lo = hex_digit(p[(2U * i) + 1U]);
        if (hi < 0 || lo < 0) {
            return "data is not hexadecimal";
        }
        data[i] = (uint8_t)((hi << 4) | lo);
    }
    f->dlc = (uint8_t)(n / 2U);
    return NULL;
}
