/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the candump line parser (tools/lib/candump.c) of
 * tire-candecode and tirenode --replay on arbitrary bytes. A line it accepts
 * must survive a round trip: printed back in candump -L syntax, and in plain
 * candump syntax, it parses to the same frame (remote flag included). An accepted identifier stays inside what
 * candump.h documents: 11-bit up to 7FF; 8-digit up to 1FFFFFFF, or with
 * bit 29 (an error frame) set and bits 30-31 clear. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "candump.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char line[256];
    const size_t n = (size < sizeof line) ? size : sizeof line - 1U;
    memcpy(line, data, n);
    line[n] = '\0';
    candump_frame_t f;
    if (candump_parse_line(line, &f) == NULL) {
        if (f.dlc > 8U || (!f.extended && f.id > 0x7FFU)) {
            abort();
        }
        if (f.extended && f.id > 0x1FFFFFFFU && ((f.id & CANDUMP_ERR_FLAG) == 0U || f.id > 0x3FFFFFFFU)) {
            abort(); /* above 29 bits only as an error frame */
        }
        if (f.remote && f.dlc != 0U) {
            abort(); /* a remote frame carries no data */
        }
        char again[128];
        int used = snprintf(again, sizeof again, "(0.0) vcan0 %0*X#", f.extended ? 8 : 3, (unsigned)f.id);
        for (unsigned i = 0; i < f.dlc; i++) {
            used += snprintf(again + used, sizeof again - (size_t)used, "%02X", f.data[i]);
        }
        candump_frame_t g;
        if (f.remote) {
            (void)snprintf(again + used, sizeof again - (size_t)used, "R");
        }
        if (candump_parse_line(again, &g) != NULL || g.id != f.id || g.extended != f.extended ||
            g.remote != f.remote || g.dlc != f.dlc || memcmp(g.data, f.data, f.dlc) != 0) {
            abort();
        }
        /* and in plain candump syntax (candump -t a), with the remote request spelled out */
        used = snprintf(again, sizeof again, " (0.000000)  vcan0  %0*X   [%u] ", f.extended ? 8 : 3, (unsigned)f.id,
                        f.remote ? 0U : (unsigned)f.dlc);
        for (unsigned i = 0; i < f.dlc; i++) {
            used += snprintf(again + used, sizeof again - (size_t)used, " %02X", f.data[i]);
        }
        if (f.remote) {
            (void)snprintf(again + used, sizeof again - (size_t)used, " remote request");
        }
        if (candump_parse_line(again, &g) != NULL || g.id != f.id || g.extended != f.extended ||
            g.remote != f.remote || g.dlc != f.dlc || memcmp(g.data, f.data, f.dlc) != 0 || !g.has_time) {
            abort();
        }
    }
    return 0;
}
