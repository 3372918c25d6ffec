#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# uml-smoke.sh - self-test for uml-run.sh: vcan0 works (candump sees frames
# sent with cansend, 11- and 29-bit IDs), exit status, stdout/stderr,
# environment and cwd reach the caller / the command, and timeouts fire.
#
# Usage: tests/hil/uml-smoke.sh        (prints ok/FAIL lines, then
#                                       "N passed, N failed"; exit 0 iff all pass)
# Internal: uml-smoke.sh --inner runs the CAN checks; uml-run.sh starts it.
set -u

here=$(cd "$(dirname "$0")" && pwd)
run="$here/uml-run.sh"
pass=0 fail=0

check() {  # check NAME COND... : run COND, print ok/FAIL NAME
    local name=$1; shift
    if "$@"; then echo "ok   - $name"; pass=$((pass + 1))
    else echo "FAIL - $name"; fail=$((fail + 1)); fi
}

# ---------------------------------------------------------------------------
# Inside the vcan machine (UML guest, or host with vcan).
if [ "${1:-}" = --inner ]; then
    have() { command -v "$1" >/dev/null; }
    for t in candump cansend ip; do check "$t available" have "$t"; done
    check "vcan0 is up" bash -c "ip -o link show dev vcan0 | grep -q '[<,]UP[,>]'"
    check "cwd preserved ($2)" test "$PWD" = "$2"
    check "BUILD passed in" test "${BUILD:-}" = "smoke-build"
    check "UML_PASS_ENV var passed in" test "${SMOKE_TOKEN:-}" = "a b'c\$d"

    tmp=$(mktemp -d "${TMPDIR:-/tmp}/uml-smoke.XXXXXX") || exit 1
    trap 'rm -rf "$tmp"' EXIT
    candump -L vcan0 >"$tmp/dump" 2>"$tmp/dump.err" &
    cd_pid=$!
    # Frames sent before candump has bound its socket are lost: wait until
    # its receiver shows up in the CAN proc list (plain sleep as fallback).
    for _ in $(seq 50); do
        grep -qE '^ +vcan0 ' /proc/net/can/rcvlist_all 2>/dev/null && break
        sleep 0.05
    done
    sleep 0.1
    sent_ok=1
    for f in 123#DEADBEEF 123#CAFE 7FF#0011223344556677 18FF0012#0102; do
        cansend vcan0 "$f" || sent_ok=0
    done
    check "cansend accepted 4 frames" test "$sent_ok" = 1
    sleep 0.3
    kill -INT "$cd_pid" 2>/dev/null; wait "$cd_pid" 2>/dev/null
    frames=$(awk '{print $2, $3}' "$tmp/dump")
    has() { grep -qxF "vcan0 $1" <<<"$frames"; }
    check "frame 123#DEADBEEF captured" has 123#DEADBEEF
    check "frame 123#CAFE captured" has 123#CAFE
    check "frame 7FF#0011223344556677 captured" has 7FF#0011223344556677
    check "3 standard (11-bit) frames captured" \
        test "$(grep -cE '^vcan0 [0-9A-F]{3}#' <<<"$frames")" = 3
    check "29-bit frame 18FF0012#0102 captured as extended" has 18FF0012#0102
    check "no unexpected frames ($(wc -l <"$tmp/dump") captured)" test "$(wc -l <"$tmp/dump")" = 4
    if [ "$fail" -gt 0 ]; then
        echo "# candump output:"; sed 's/^/#   /' "$tmp/dump" "$tmp/dump.err"
    fi
    echo "# inner: $pass passed, $fail failed (mode ${UML_RUN_MODE:-?})"
    [ "$fail" = 0 ]
    exit
fi

# ---------------------------------------------------------------------------
# Outer driver, on the host.
out=$(mktemp -d "${TMPDIR:-/tmp}/uml-smoke-host.XXXXXX") || exit 1
trap 'rm -rf "$out"' EXIT

# 1. CAN checks inside; stream and keep their ok/FAIL lines to count them.
start=$(date +%s%N)
BUILD=smoke-build SMOKE_TOKEN="a b'c\$d" UML_PASS_ENV=SMOKE_TOKEN \
    "$run" --timeout 120 -- "$here/uml-smoke.sh" --inner "$PWD" | tee "$out/inner"
inner_rc=${PIPESTATUS[0]}
echo "# boot+run took $(( ($(date +%s%N) - start) / 1000000 )) ms"
pass=$((pass + $(grep -c '^ok ' "$out/inner")))
fail=$((fail + $(grep -c '^FAIL ' "$out/inner")))
check "inner checks ran and exited 0 (rc=$inner_rc)" \
    test "$inner_rc" = 0 -a "$(grep -c '^# inner:' "$out/inner")" = 1

# 2. Failing command's status propagates.
"$run" --timeout 60 -- false
rc=$?
check "uml-run.sh -- false exits 1 (rc=$rc)" test "$rc" = 1

# 3. Arbitrary status, with stdout and stderr kept apart.
"$run" --timeout 60 -- sh -c 'echo to-stdout; echo to-stderr >&2; exit 7' \
    >"$out/so" 2>"$out/se"
rc=$?
check "exit 7 propagates (rc=$rc)" test "$rc" = 7
check "stdout reaches caller's stdout" grep -qx to-stdout "$out/so"
check "stderr reaches caller's stderr" grep -qx to-stderr "$out/se"
check "stdout has no UML console noise" test "$(wc -l <"$out/so")" = 1

# 4. Timeout kills the run and reports 124.
"$run" --timeout 3 -- sleep 60 >/dev/null 2>&1
rc=$?
check "--timeout 3 -- sleep 60 exits 124 (rc=$rc)" test "$rc" = 124

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
