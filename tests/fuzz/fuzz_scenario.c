/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L
/* libFuzzer target: the scenario reader (tools/lib/scenario.c) of tire-sim run
 * and tireplay on arbitrary bytes. It must return rows that keep its
 * contract (wheel 0-3, times in 0 .. SCENARIO_T_MAX_S and non-decreasing) or
 * reject the file with a message, never crash or leak. The reader exits on
 * an error; run.sh builds it with exit() mapped to fuzz_exit(), which returns
 * here through longjmp. */
#include <setjmp.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
void fuzz_exit(int status);

static jmp_buf on_exit_env;
static scenario_reader_t reader; /* static: it must survive the longjmp */

void fuzz_exit(int status)
{
    if (status != 1) {
        abort(); /* the reader's errors exit with status 1 only */
    }
    longjmp(on_exit_env, 1);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[] = "/tmp/tire-fuzz-scenario-XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) {
        return 0;
    }
    const ssize_t written = write(fd, data, size);
    close(fd);
    if (written == (ssize_t)size && setjmp(on_exit_env) == 0) {
        if (scenario_open(&reader, path, "fuzz")) {
            scenario_row_t row;
            double last_t = 0.0;
            while (scenario_next(&reader, &row)) {
                if (row.wheel >= SCENARIO_WHEELS || !(row.t_s >= last_t) || !(row.t_s <= SCENARIO_T_MAX_S)) {
                    abort();
                }
                last_t = row.t_s;
            }
        }
    }
    scenario_close(&reader);
    unlink(path);
    return 0;
}
