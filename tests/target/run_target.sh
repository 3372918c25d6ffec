#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make test-target: the core's unit tests on an emulated Cortex-M4F (QEMU
# mps2-an386, semihosting: the same sources and summary line as on the host),
# then the golden scenario through the firmware's CAN path on the target and
# on the host: fixed-point frames must match bit for bit, float frames too
# (both IEEE single precision, no contraction, the core's own math). Last, the
# same scenario's input frames through the Linux node (tirenode --replay):
# every frame it sends, address claim and status flags included, must be the
# firmware's, at the same tick - one node module behind both ports.
set -u
BUILD=${BUILD:-build}
QEMU=${QEMU:-qemu-system-arm}
passed=0
failed=0
result() { if [ "$2" -eq 0 ]; then passed=$((passed + 1)); echo "ok   target: $1"; else failed=$((failed + 1)); echo "FAIL target: $1"; fi; }
if ! command -v "$QEMU" >/dev/null; then
    echo "FAIL target: $QEMU not found: install the Debian package qemu-system-arm"
    echo "0 passed, 1 failed"
    exit 1
fi
run() { # machine elf [extra qemu options]
    local machine=$1 elf=$2
    shift 2
    timeout 600 "$QEMU" -M "$machine" -nographic -semihosting-config enable=on,target=native "$@" -kernel "$elf"
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

run mps2-an386 "$BUILD/target/test-core-m4.elf" >"$tmp/unit.txt" 2>&1
st=$?
sed 's/^/  m4: /' "$tmp/unit.txt" | grep -E 'FAIL|  m4:   |passed' | head -40
line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$tmp/unit.txt" | tail -1)
host_line=$("$BUILD/test-core-f32" | tail -1)
[ "$st" -eq 0 ] && [ -n "$line" ] && [ "$line" = "$host_line" ]
result "unit tests on the emulated Cortex-M4F: '$line' (host: '$host_line'), exit status $st" $?

run mps2-an386 "$BUILD/target/golden-m4.elf" >"$tmp/golden-m4.txt" 2>&1
st=$?
"$BUILD/target/golden-host" >"$tmp/golden-host.txt"
for tag in fixed float; do
    n=$(grep -c "^$tag [0-9]" "$tmp/golden-host.txt")
    diff <(grep "^$tag" "$tmp/golden-host.txt") <(grep "^$tag" "$tmp/golden-m4.txt") >"$tmp/diff.txt"
    d=$?
    [ "$st" -eq 0 ] && [ "$d" -eq 0 ] && [ "$n" -gt 400 ]
    result "golden scenario, $tag link: $n transmitted frames identical on target and host" $?
    [ "$d" -eq 0 ] || head -5 "$tmp/diff.txt"
done
grep done "$tmp/golden-m4.txt" | sed 's/^/  m4: /'

models=(fixed:lssvm-q float:lssvm)
for pair in "${models[@]}"; do
    tag=${pair%%:*}
    grep "^rx $tag " "$tmp/golden-host.txt" | cut -d' ' -f3- >"$tmp/rx-$tag.log"
    # the firmware's "TAG TICK ID#DATA" lines and the replay's "(T) replay ID#DATA" as "TICK ID#DATA"
    grep "^$tag [0-9]" "$tmp/golden-host.txt" | cut -d' ' -f2- >"$tmp/fw-$tag.txt"
    "$BUILD/tirenode" --replay "$tmp/rx-$tag.log" --model "${pair#*:}" --duration-s 0.9 2>"$tmp/replay-$tag.err" |
        awk '{ t = substr($1, 2, length($1) - 2); printf "%d %s\n", t * 1000 + 0.5, $3 }' >"$tmp/linux-$tag.txt"
    n=$(wc -l <"$tmp/fw-$tag.txt")
    status=$(grep -c ' 18FF2[4-7]8A#' "$tmp/fw-$tag.txt")
    diff "$tmp/fw-$tag.txt" "$tmp/linux-$tag.txt" >"$tmp/diff.txt"
    d=$?
    [ "$d" -eq 0 ] && [ "$n" -gt 400 ] && [ "$status" -gt 200 ] && [ "$(head -1 "$tmp/fw-$tag.txt")" = "0 18EEFF8A#00000000000000A0" ]
    result "golden scenario, $tag link: the Linux node (tirenode --replay) sends the firmware's $n frames, claim first, $status status bytes equal" $?
    [ "$d" -eq 0 ] || head -5 "$tmp/diff.txt"
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
