#!/usr/bin/env bash
# make lint: static analysis of core/ (and the generated model).
#   cppcheck (warning, style, performance, portability): zero findings
#   clang-tidy bugprone-*, cert-*, misc-no-recursion, readability-braces-*: zero
#   cppcheck's MISRA C:2012 addon: not yet zero; the findings per rule may not
#   grow beyond tests/lint/misra_baseline.txt (README "Static analysis")
set -u
passed=0
failed=0
result() { if [ "$2" -eq 0 ]; then passed=$((passed + 1)); echo "ok   lint: $1"; else failed=$((failed + 1)); echo "FAIL lint: $1"; fi; }
for tool in cppcheck clang-tidy; do
    command -v $tool >/dev/null || { echo "FAIL lint: $tool missing: install the Debian packages cppcheck clang-tidy"; echo "0 passed, 1 failed"; exit 1; }
done
src="core/*.c gen/tire_lssvm_model.c"
out=$(cppcheck --enable=warning,style,performance,portability --std=c99 -q --inline-suppr -Icore -Igen \
      --template='{file}:{line}: {severity}: {id}: {message}' $src 2>&1)
[ -z "$out" ] || echo "$out" | sed 's/^/  /'
test -z "$out"
st=$?
result "cppcheck: $(echo -n "$out" | grep -c . ) findings" $st
tidy=$(clang-tidy --quiet --checks='-*,bugprone-*,cert-*,misc-no-recursion,readability-braces-around-statements,-bugprone-easily-swappable-parameters' \
       $src -- -std=c99 -Icore -Igen 2>/dev/null | grep -E 'warning:|error:')
[ -z "$tidy" ] || echo "$tidy" | sed 's/^/  /' | head -20
test -z "$tidy"
st=$?
result "clang-tidy (bugprone, cert, no-recursion, braces): $(echo -n "$tidy" | grep -c .) findings" $st
misra_raw=$(cppcheck --addon=misra --std=c99 -q -Icore -Igen core/*.c 2>&1)
if echo "$misra_raw" | grep -qiE 'python|addon.*(fail|error)'; then
    echo "  $(echo "$misra_raw" | grep -iE 'python|addon' | head -2)"
    echo "FAIL lint: the MISRA addon did not run (it needs the Debian package python3)"
    echo "$passed passed, $((failed + 1)) failed"
    exit 1
fi
misra=$(echo "$misra_raw" | grep -oE 'misra-c2012-[0-9]+\.[0-9]+' | sort | uniq -c | awk '{ print $2, $1 }')
[ -n "$misra" ] || { echo "FAIL lint: the MISRA addon reported nothing at all: did it run?"; echo "$passed passed, $((failed + 1)) failed"; exit 1; }
total=$(echo "$misra" | awk '{ s += $2 } END { print s + 0 }')
grown=$(echo "$misra" | awk 'NR == FNR { base[$1] = $2; next } { if (!($1 in base) || $2 > base[$1]) print $1 " " $2 " (baseline " ($1 in base ? base[$1] : 0) ")" }' \
        tests/lint/misra_baseline.txt -)
[ -z "$grown" ] || echo "$grown" | sed 's/^/  more than the baseline: /'
test -z "$grown"
st=$?
result "MISRA C:2012 (cppcheck addon): $total findings, none beyond the baseline of $(awk '{ s += $2 } END { print s }' tests/lint/misra_baseline.txt) (not yet zero)" $st
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
