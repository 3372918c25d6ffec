/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L
/* libFuzzer target: the trainer's CSV reader (tools/train/dataset.c) on arbitrary
 * bytes: it must accept or reject with a message, never crash or leak. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "dataset.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[] = "/tmp/tire-fuzz-csv-XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) {
        return 0;
    }
    if (write(fd, data, size) != (ssize_t)size) {
        close(fd);
        unlink(path);
        return 0;
    }
    close(fd);
    dataset_t ds;
    char err[512];
    if (dataset_load(path, &ds, err, sizeof err)) {
        if (ds.n < DATASET_MIN_ROWS || ds.rows == NULL) {
            abort();
        }
        dataset_free(&ds);
    }
    unlink(path);
    return 0;
}
