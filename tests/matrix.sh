#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Compiler matrix of the core and its unit tests: gcc and clang, -O0 and -O2,
# 64-bit and 32-bit x86 with SSE2 math, all warnings as errors (float and
# double builds are the two binaries of every cell). Each cell builds into its
# own tree and runs; 32-bit binaries run under qemu-i386 where this kernel
# cannot execute them. One more cell, gcc -O2 on the x87 (excess precision,
# FLT_EVAL_METHOD 2), is held to bounds instead of bits: its rigid-contact
# outputs against the SSE2 cell's (docs/testing.md "Where bits are promised").
# Then the host tools with both compilers at -O2 (64-bit), warnings as errors.
set -u
BUILD=${BUILD:-build}
passed=0
mkdir -p "$BUILD/matrix"
failed=0

# The rigid contact's last outputs that the unit tests print (test_contact.c),
# of two runs: every value within a relative 1e-5 (of 1 N, 1 N m or 1 mm at least).
finals_close() { # out_a, out_b
    paste -d' ' <(grep 'rigid final' "$1") <(grep 'rigid final' "$2") | awk '
        { n++; h = NF / 2; if (h != int(h) || $1 != $(h + 1)) bad = 1
          for (i = 1; i <= h; i++) if ($i ~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) {
              a = $i + 0; b = $(i + h) + 0; d = a - b; if (d < 0) d = -d
              m = (a < 0 ? -a : a); if (m < 1e-3) m = 1e-3
              if (d > 1e-5 * m) { bad = 1; print "  " $0 }
          } }
        END { exit (n == 0 || bad) }'
}

# run_tests DIR ARCH: the cell's two binaries at once, natively or, for a
# 32-bit cell on a kernel that cannot execute 32-bit code, under qemu-i386
run_tests() {
    local dir=$1 arch=$2 v runner="" pids=""
    if [ "$arch" != 64 ]; then
        echo 'int main(void) { return 0; }' | $cc -m32 -x c - -o "$dir.probe" 2>/dev/null
        "$dir.probe" 2>/dev/null
        if [ $? -eq 126 ]; then
            command -v qemu-i386 >/dev/null || { echo "qemu-i386 missing: install the Debian package qemu-user" | tee "$dir-f32.out"; return 1; }
            runner=qemu-i386
            echo " (under qemu-i386: this kernel cannot execute 32-bit binaries)" >"$dir.runner"
        fi
    fi
    # Emulated, a cell takes many minutes: gcc -O2 runs every case, the other
    # 32-bit cells the cases where excess precision showed (the rigid
    # contact's pinned bits and printed outputs, the quadrature against its
    # reference), and say so.
    local suites=""
    if [ -n "$runner" ] && [ "$cc:$opt:$arch" != "gcc:-O2:32" ]; then
        suites="contact: the rigid,terrain: 8+8"
        echo " (under qemu-i386: this kernel cannot execute 32-bit binaries; the suites $suites only)" >"$dir.runner"
    fi
    for v in f32 f64; do
        TH_SUITES=$suites $runner "$dir/test-core-$v" >"$dir-$v.out" 2>&1 &
        pids="$pids $!"
    done
    local st=0 pid
    for pid in $pids; do wait "$pid" || st=1; done
    return $st
}

cells=""
for cc in gcc clang; do
    for opt in -O0 -O2; do cells="$cells $cc:$opt:64 $cc:$opt:32"; done
done
cells="$cells gcc:-O2:x87"
for cell in $cells; do
    IFS=: read -r cc opt arch <<<"$cell"
    command -v $cc >/dev/null || { echo "FAIL matrix: $cc missing (Debian packages gcc, clang)"; failed=$((failed + 1)); continue; }
    flags="$opt -g"
    case $arch in
        32) flags="$flags -m32 -msse2 -mfpmath=sse" ;;
        x87) flags="$flags -m32 -mfpmath=387" ;;
    esac
    dir="$BUILD/matrix/$cc$opt-m$arch"
    name="$cc $opt -m$arch"
    [ "$arch" = 32 ] && name="$cc $opt -m32 SSE2"
    [ "$arch" = x87 ] && name="$cc $opt -m32 x87"
    rm -f "$dir.runner"
    if ! make --no-print-directory -s CC=$cc BUILD="$dir" OPT="$flags" "$dir/test-core-f32" "$dir/test-core-f64" \
        >"$dir.log" 2>&1; then
        failed=$((failed + 1)); echo "FAIL matrix: $name does not build"
        grep -E 'error|cannot find' "$dir.log" | head -3
        [ "$arch" != 64 ] && echo "  (-m32 needs the Debian package gcc-multilib)"
        continue
    fi
    ok=0
    run_tests "$dir" "$arch" || ok=1
    how=$(cat "$dir.runner" 2>/dev/null)
    if [ "$arch" = x87 ] && [ $ok -eq 0 ]; then
        ref="$BUILD/matrix/$cc$opt-m32"
        for v in f32 f64; do
            finals_close "$dir-$v.out" "$ref-$v.out" || { ok=1; echo "  $v: rigid-contact outputs not within 1e-5 of $ref-$v.out"; }
        done
    fi
    if [ $ok -eq 0 ]; then
        passed=$((passed + 1)); echo "ok   matrix: $name: float $(tail -1 "$dir-f32.out"), double $(tail -1 "$dir-f64.out")$how"
    else
        failed=$((failed + 1)); echo "FAIL matrix: $name$how"; grep -hE 'FAIL|  tests|qemu' "$dir"-f*.out | head -6
    fi
done
# The host tools (tools/, port/linux-socketcan/) with both compilers at -O2,
# 64-bit, warnings as errors, into the -O2 -m64 cell's tree (its core reused);
# one sweep point shows the binary runs.
tools_bins="tire-sim f64/tire-sim tire-datagen tire-train tire-dbc tire-candecode tirenode tireplay"
for cc in gcc clang; do
    command -v $cc >/dev/null || continue # said above
    dir="$BUILD/matrix/$cc-O2-m64"
    name="$cc -O2 -m64 host tools"
    mkdir -p "$dir"
    if ! make --no-print-directory -s CC=$cc BUILD="$dir" OPT="-O2 -g" $(for b in $tools_bins; do echo "$dir/$b"; done) \
        >"$dir-tools.log" 2>&1; then
        failed=$((failed + 1)); echo "FAIL matrix: $name do not build"
        grep -E 'error|cannot find' "$dir-tools.log" | head -3
        continue
    fi
    if [ "$("$dir/tire-sim" sweep --load 4000 --slip 0.2 2>&1 | wc -l)" -eq 2 ]; then
        passed=$((passed + 1)); echo "ok   matrix: $name: $(echo $tools_bins | wc -w) programs build, tire-sim sweep runs"
    else
        failed=$((failed + 1)); echo "FAIL matrix: $name: tire-sim sweep"; "$dir/tire-sim" sweep --load 4000 --slip 0.2 2>&1 | head -3
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
