#!/usr/bin/env bash
# make test-target: the core's unit tests on an emulated Cortex-M4F (QEMU
# mps2-an386, semihosting: the same sources and summary line as on the host),
# then the golden scenario through the firmware's CAN receive path on the
# target and on the host: fixed-point frames must match bit for bit, float
# frames too (both IEEE single precision, no contraction, the core's own math).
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
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
