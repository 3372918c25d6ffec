/* SPDX-License-Identifier: MIT */
/*
 * candump.c - one line of a candump log, checked strictly (candump.h).
 */
#define _XOPEN_SOURCE 700

#include "candump.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NOT_A_LINE "not a candump line ('(TIME) IFACE ID#DATA', or 'IFACE ID [N] XX ...' with or without (TIME))"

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

static const char *skip_space(const char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
        p++;
    }
    return p;
}

/* The next whitespace-separated word of *p into word (at most size - 1
 * characters); false when there is none or it is longer. */
static bool next_word(const char **p, char *word, size_t size)
{
    const char *s = skip_space(*p);
    size_t n = 0;
    while (s[n] != '\0' && !isspace((unsigned char)s[n])) {
        n++;
    }
    if (n == 0 || n >= size) {
        return false;
    }
    memcpy(word, s, n);
    word[n] = '\0';
    *p = s + n;
    return true;
}

/* "(SECONDS)" or "(YYYY-MM-DD HH:MM:SS.UUUUUU)" at *p. */
static const char *parse_time(const char **p, double *t_s)
{
    const char *s = *p + 1;
    const char *close = strchr(s, ')');
    if (close == NULL || close - s > 40) {
        return "timestamp without ')'";
    }
    char text[48];
    memcpy(text, s, (size_t)(close - s));
    text[close - s] = '\0';
    char *end = NULL;
    struct tm tm;
    memset(&tm, 0, sizeof tm);
    const char *rest = strptime(text, "%Y-%m-%d %H:%M:%S", &tm);
    if (rest != NULL && *rest == '.') { /* candump -t A */
        tm.tm_isdst = -1;
        const time_t whole = mktime(&tm);
        const double frac = strtod(rest, &end);
        if (whole == (time_t)-1 || end == rest || *end != '\0') {
            return "bad date timestamp";
        }
        *t_s = (double)whole + frac;
    } else {
        *t_s = strtod(text, &end);
        if (end == text || *end != '\0' || !isfinite(*t_s)) {
            return "timestamp is not a number of seconds";
        }
    }
    *p = close + 1;
    return NULL;
}

/* The identifier: 3 hex digits (11-bit) or 8 (29-bit, or an error frame). */
static const char *parse_id(const char *text, size_t len, candump_frame_t *f)
{
    if (len != 3U && len != 8U) {
        return "identifier must have 3 (11-bit) or 8 (29-bit) hex digits";
    }
    uint32_t v = 0;
    for (size_t i = 0; i < len; i++) {
        const int d = hex_digit(text[i]);
        if (d < 0) {
            return "identifier is not hexadecimal";
        }
        v = (v << 4U) | (uint32_t)d;
    }
    if (len == 3U && v > 0x7FFU) {
        return "11-bit identifier above 7FF";
    }
    if (v > 0x3FFFFFFFU) {
        return "identifier above 3FFFFFFF (29 bits, and bit 29 for an error frame)";
    }
    f->id = v;
    f->extended = (len == 8U);
    return NULL;
}

/* candump -L: "ID#DATA" in frame, then optionally R or T. */
static const char *parse_log_frame(const char *frame, const char *rest, candump_frame_t *f)
{
    rest = skip_space(rest);
    if ((*rest == 'R' || *rest == 'T') && (rest[1] == '\0' || isspace((unsigned char)rest[1]))) {
        rest = skip_space(rest + 1); /* candump -x: received or transmitted */
    }
    if (*rest != '\0') {
        return "unexpected text after the frame";
    }
    const char *hash = strchr(frame, '#');
    const char *what = parse_id(frame, (size_t)(hash - frame), f);
    if (what != NULL) {
        return what;
    }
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
        f->data[i] = (uint8_t)((hi << 4) | lo);
    }
    f->dlc = (uint8_t)(n / 2U);
    return NULL;
}

/* candump: "[TX|RX F F] ID [N] XX XX ... ['ASCII' | ERRORFRAME]" from p;
 * word is the first word after the interface. */
static const char *parse_long_frame(const char *word, const char *p, bool has_time, candump_frame_t *f)
{
    char id[16];
    char len[8];
    bool shaped = true;
    if (strcmp(word, "TX") == 0 || strcmp(word, "RX") == 0) { /* candump -x: direction, BRS, ESI */
        char flag[8];
        shaped = next_word(&p, flag, sizeof flag) && next_word(&p, flag, sizeof flag) && next_word(&p, id, sizeof id);
    } else if (strlen(word) < sizeof id) {
        strcpy(id, word);
    } else {
        shaped = false;
    }
    shaped = shaped && next_word(&p, len, sizeof len) && len[0] == '[';
    if (!shaped) { /* with a timestamp it was meant to be a frame */
        return has_time ? "frame without '#' (candump -L) or length '[N]' (candump)" : NOT_A_LINE;
    }
    const char *what = parse_id(id, strlen(id), f);
    if (what != NULL) {
        return what;
    }
    if (isdigit((unsigned char)len[1]) && isdigit((unsigned char)len[2]) && len[3] == ']' && len[4] == '\0') {
        return "CAN FD frame: not decoded (the node's bus is classic CAN)";
    }
    if (!(len[1] >= '0' && len[1] <= '8') || len[2] != ']' || len[3] != '\0') {
        return "length must be [0] .. [8]";
    }
    const unsigned n = (unsigned)(len[1] - '0');
    p = skip_space(p);
    if (strncmp(p, "remote request", 14) == 0) {
        f->remote = true;
        p += 14;
    } else {
        for (unsigned i = 0; i < n; i++) {
            char byte[8];
            if (!next_word(&p, byte, sizeof byte)) {
                return "fewer data bytes than its length";
            }
            const int hi = hex_digit(byte[0]);
            const int lo = (hi >= 0) ? hex_digit(byte[1]) : -1;
            if (lo < 0 || byte[2] != '\0') {
                return "data is not hexadecimal";
            }
            f->data[i] = (uint8_t)((hi << 4) | lo);
        }
        f->dlc = (uint8_t)n;
        p = skip_space(p);
        if (*p == '\'') { /* candump -a: the bytes as ASCII, up to the closing quote */
            const char *close = strrchr(p, '\'');
            p = (close > p) ? close + 1 : p;
        } else if (strncmp(p, "ERRORFRAME", 10) == 0 && (f->id & CANDUMP_ERR_FLAG) != 0U) {
            p += 10;
        }
    }
    return (*skip_space(p) == '\0') ? NULL : "unexpected text after the frame";
}

const char *candump_parse_line(const char *line, candump_frame_t *f)
{
    memset(f, 0, sizeof *f);
    const char *p = skip_space(line);
    if (*p == '(') {
        const char *what = parse_time(&p, &f->t_s);
        if (what != NULL) {
            return what;
        }
        f->has_time = true;
    }
    char iface[32];
    char frame[64];
    if (!next_word(&p, iface, sizeof iface)) {
        return NOT_A_LINE;
    }
    const char *before = p;
    if (!next_word(&p, frame, sizeof frame)) {
        const char *s = skip_space(before);
        return (*s == '\0') ? NOT_A_LINE : "frame longer than 63 characters";
    }
    return (strchr(frame, '#') != NULL) ? parse_log_frame(frame, p, f) : parse_long_frame(frame, p, f->has_time, f);
}

bool candump_is_detail_line(const char *line)
{
    return line[0] == '\t';
}

bool candump_dropped(const char *line, unsigned long *dropped)
{
    return sscanf(line, "DROPCOUNT: dropped %lu CAN frame", dropped) == 1;
}
