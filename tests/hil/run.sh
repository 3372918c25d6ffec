#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make hil: the hardware-in-the-loop checks (hil_checks.sh) twice, each in
# its own User-Mode Linux (or on the host where the kernel has vcan): once
# on a quiet host, once with a CPU-bound job on the host beside it, which
# this script starts and stops. Lines of the second run read "hil (load)".
# Prints "N passed, N failed" last, over both runs.
set -u
BUILD=${BUILD:-build}
export BUILD
here=$(cd "$(dirname "$0")" && pwd)
passed=0
failed=0
run() { # label, extra words for the log
    local log
    log=$(mktemp)
    HIL_LABEL=$1 UML_PASS_ENV=HIL_LABEL "$here/uml-run.sh" --timeout 600 -- bash "$here/hil_checks.sh" 2>&1 | tee "$log" | grep -vE '^[0-9]+ passed, [0-9]+ failed$'
    local st=${PIPESTATUS[0]}
    local line
    line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$log" | tail -1)
    rm -f "$log"
    if [ -z "$line" ]; then
        failed=$((failed + 1)); echo "FAIL $1: no summary line (exit $st)"; return
    fi
    passed=$((passed + ${line%% passed*}))
    local f=${line#*, }
    f=${f%% failed*}
    [ "$st" -ne 0 ] && [ "$f" -eq 0 ] && { f=1; echo "FAIL $1: exit $st"; }
    failed=$((failed + f))
}
run "hil"
# a CPU-bound job on the host for the whole second run: busy arithmetic, no I/O
awk 'BEGIN { for (;;) x = (x * 1103515245 + 12345) % 2147483648 }' &
load=$!
echo "  CPU-bound job (pid $load) running beside the second run"
run "hil (load)"
kill "$load" 2>/dev/null
wait "$load" 2>/dev/null
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
