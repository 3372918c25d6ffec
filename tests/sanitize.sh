#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The host test suite built with -fsanitize=address,undefined,float-divide-by-zero
# (make sanitize-build): any report aborts the binary and fails its part.
set -u
BUILD=${BUILD:-build/asan}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
passed=0
failed=0
part() { # name, command...
    local name=$1
    shift
    if "$@" >/tmp/sanitize.$$ 2>&1 && ! grep -qE 'runtime error|ERROR: (Address|Leak)Sanitizer' /tmp/sanitize.$$; then
        passed=$((passed + 1)); echo "ok   sanitize: $name ($(tail -1 /tmp/sanitize.$$))"
    else
        failed=$((failed + 1)); echo "FAIL sanitize: $name"; grep -E 'runtime error|Sanitizer|FAIL' /tmp/sanitize.$$ | head -10
    fi
    rm -f /tmp/sanitize.$$
}
part "core unit tests, float" "$BUILD/test-core-f32"
part "core unit tests, double" "$BUILD/test-core-f64"
part "DBC against the codec" "$BUILD/test-dbc" gen/tire.dbc
part "tire-sim command line" env BUILD="$BUILD" bash tests/test_cli.sh
part "tire-datagen and tire-train" env BUILD="$BUILD" bash tests/test_train.sh
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
