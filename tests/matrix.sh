#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Compiler matrix of the core and its unit tests: gcc and clang, -O0 and -O2,
# 64-bit and -m32, all warnings as errors (float and double builds are the
# two binaries of every cell). Each cell builds into its own tree and runs.
# Then the host tools with both compilers at -O2 (64-bit), warnings as errors.
set -u
BUILD=${BUILD:-build}
passed=0
mkdir -p "$BUILD/matrix"
failed=0
for cc in gcc clang; do
    command -v $cc >/dev/null || { echo "FAIL matrix: $cc missing (Debian packages gcc, clang)"; failed=$((failed + 1)); continue; }
    for opt in -O0 -O2; do
        for arch in 64 32; do
            flags="$opt -g"
            [ "$arch" = 32 ] && flags="$flags -m32"
            dir="$BUILD/matrix/$cc$opt-m$arch"
            name="$cc $opt -m$arch"
            if ! make --no-print-directory -s CC=$cc BUILD="$dir" OPT="$flags" "$dir/test-core-f32" "$dir/test-core-f64" \
                >"$dir.log" 2>&1; then
                failed=$((failed + 1)); echo "FAIL matrix: $name does not build"
                grep -E 'error|cannot find' "$dir.log" | head -3
                [ "$arch" = 32 ] && echo "  (-m32 needs the Debian package gcc-multilib)"
                continue
            fi
            ok=0
            for v in f32 f64; do
                "$dir/test-core-$v" >"$dir-$v.out" 2>&1 || ok=1
            done
            if grep -q 'Exec format error' "$dir-f32.out"; then
                # Said, not skipped: the build (warnings as errors) is the check this kernel allows.
                passed=$((passed + 1)); echo "ok   matrix: $name builds; not run: this kernel cannot execute 32-bit binaries"
            elif [ $ok -eq 0 ]; then
                passed=$((passed + 1)); echo "ok   matrix: $name: float $(tail -1 "$dir-f32.out"), double $(tail -1 "$dir-f64.out")"
            else
                failed=$((failed + 1)); echo "FAIL matrix: $name"; grep -hE 'FAIL|  tests' "$dir"-f*.out | head -6
            fi
        done
    done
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
