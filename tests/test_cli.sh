#!/usr/bin/env bash
# tire-sim from the outside: CSV shapes, physical numbers, every bad argument
# and bad scenario file gets its message and exit status.
set -u
BUILD=${BUILD:-build}
SIM="$BUILD/tire-sim"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
check() { # name, then a command that must succeed
    local name=$1
    shift
    if "$@" >"$tmp/check.log" 2>&1; then
        passed=$((passed + 1)); echo "ok   cli: $name"
    else
        failed=$((failed + 1)); echo "FAIL cli: $name"; sed 's/^/  /' "$tmp/check.log" | head -20
    fi
}
# expect STATUS PATTERN -- command...: exit status and a stderr line matching PATTERN
expect() {
    local want=$1 pattern=$2
    shift 3
    "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" -ne "$want" ]; then echo "exit $got, wanted $want: $*"; cat "$tmp/err"; return 1; fi
    grep -qE "$pattern" "$tmp/err" || { echo "stderr lacks /$pattern/: $(cat "$tmp/err")"; return 1; }
}

header='soil,model,load_N,slip,sinkage_m,drawbar_pull_N,torque_Nm,motion_resistance_N,vertical_force_N'

sweep_shapes() {
    "$SIM" sweep --soil lete --load 2000:8000:500 --slip 0.2 --model baseline --tick-ms 1 >"$tmp/a.csv" || return 1
    [ "$(head -1 "$tmp/a.csv")" = "$header" ] || { echo "bad header"; return 1; }
    [ "$(tail -n +2 "$tmp/a.csv" | wc -l)" -eq 13 ] || { echo "want 13 rows"; return 1; }
    "$SIM" sweep --soil lete --load 4000 --slip -0.2:0.6:0.05 >"$tmp/b.csv" || return 1
    [ "$(tail -n +2 "$tmp/b.csv" | wc -l)" -eq 17 ] || { echo "want 17 rows"; return 1; }
    awk -F, 'NR>1 && ($1!="lete" || $2!="baseline" || NF!=9) {exit 1}' "$tmp/b.csv"
}
check "sweep CSV header and one row per point (ends included)" sweep_shapes

every_soil() {
    for soil in lete dry_sand sandy_loam clayey_soil clay_loam; do
        "$SIM" sweep --soil $soil --load 2000:8000:3000 --slip -0.2:0.6:0.4 >"$tmp/s.csv" || return 1
        # 9 rows, sinkage in (0, R), vertical force = load + 125.5 N wheel weight
        awk -F, -v s=$soil 'NR>1 { n++; if ($5 <= 0 || $5 >= 0.35785) bad=1;
             if ($9 - $3 < 125 || $9 - $3 > 126) bad=1 }
             END { if (n != 9 || bad) { print s ": bad rows"; exit 1 } }' "$tmp/s.csv" || return 1
    done
}
check "sweep works on every soil with physical sinkage and force balance" every_soil

scale_check() { # DESIGN.md 2 (the sweep's vertical force includes the wheel weight)
    "$SIM" sweep --soil lete --load 4294.5 --slip 0.2 | awk -F, 'NR==2 {
        ok = ($5 > 0.0223 && $5 < 0.0237) && ($6 > 910 && $6 < 970) && ($7 > 600 && $7 < 640);
        printf "sinkage %s pull %s torque %s\n", $5, $6, $7; exit !ok }'
}
check "sweep: LETE 4420 N vertical, s = 0.2 gives ~23 mm, ~0.94 kN, ~0.62 kN m" scale_check

soil_set() {
    a=$("$SIM" sweep --soil lete --load 4000 --slip 0.2 | awk -F, 'NR==2 {print $5}')
    b=$("$SIM" sweep --soil lete --soil-set k_phi=10602e3 --load 4000 --slip 0.2 | awk -F, 'NR==2 {print $5}')
    awk -v a="$a" -v b="$b" 'BEGIN { exit !(b < 0.7 * a) }' # stiffer soil sinks less
}
check "--soil-set overrides a soil parameter" soil_set

check "--help prints usage" bash -c "'$SIM' --help | grep -q 'usage: tire-sim sweep'"
check "no arguments: usage, exit 2" expect 2 'usage' -- "$SIM"
check "unknown command" expect 2 "unknown command 'fly'" -- "$SIM" fly
check "unknown soil" expect 2 "unknown soil 'mud'" -- "$SIM" sweep --soil mud --load 1 --slip 0
check "unknown model" expect 2 "unknown model 'svm'.*available: baseline, lssvm, lssvm-q" -- "$SIM" sweep --load 4000 --slip 0.2 --model svm

lssvm_every_soil() { # the trained map: same steady state as the baseline (README "Known limits")
    for soil in lete dry_sand sandy_loam clayey_soil clay_loam; do
        for model in lssvm lssvm-q; do
            "$SIM" sweep --soil $soil --model $model --load 2000:8000:3000 --slip -0.2:0.6:0.4 >"$tmp/l.csv" || return 1
            "$SIM" sweep --soil $soil --model baseline --load 2000:8000:3000 --slip -0.2:0.6:0.4 >"$tmp/b.csv" || return 1
            paste -d, "$tmp/l.csv" "$tmp/b.csv" | awk -F, -v m=$model 'NR>1 { n++; if ($2 != m) bad=1;
                for (i = 5; i <= 9; i++) { d = $i - $(i+9); if (d < 0) d = -d; s = ($(i+9) < 0 ? -$(i+9) : $(i+9)) + 1;
                if (d / s > 1e-3) bad=1 } } END { exit (n != 9 || bad) }' || { echo "$soil $model differs"; return 1; }
        done
    done
}
check "sweep --model lssvm and lssvm-q on every soil" lssvm_every_soil
check "reversed range" expect 2 'stop >= start' -- "$SIM" sweep --load 8000:2000:500 --slip 0.2
check "zero step" expect 2 'step > 0' -- "$SIM" sweep --load 2000:8000:0 --slip 0.2
check "non-number" expect 2 "'abc' is not a finite number" -- "$SIM" sweep --load abc --slip 0.2
check "slip of 1" expect 2 'slip must stay' -- "$SIM" sweep --load 4000 --slip 1
check "negative load" expect 2 'load must stay' -- "$SIM" sweep --load -10 --slip 0.2
check "missing --slip" expect 2 'needs --load and --slip' -- "$SIM" sweep --load 4000
check "option without value" expect 2 "needs a value" -- "$SIM" sweep --load
check "unknown option" expect 2 "unknown option '--lode'" -- "$SIM" sweep --lode 4000 --slip 0.2
check "tick out of range" expect 2 'tick-ms' -- "$SIM" sweep --load 4000 --slip 0.2 --tick-ms 50
check "bad soil override" expect 2 "unknown key 'q'" -- "$SIM" sweep --load 4000 --slip 0.2 --soil-set q=1
check "soil override out of range" expect 2 'out of range' -- "$SIM" sweep --load 4000 --slip 0.2 --soil-set K_m=0
check "reference refuses the float build" expect 2 'double build' -- "$SIM" reference

scen_header='t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm'
run_scenario() {
    "$SIM" run --scenario tools/scenarios/field_pass.csv >"$tmp/run.csv" || return 1
    # 6 s at 1 ms, 4 wheels: 6001 ticks x 4 rows + header
    [ "$(wc -l <"$tmp/run.csv")" -eq $((6001 * 4 + 1)) ] || { echo "rows: $(wc -l <"$tmp/run.csv")"; return 1; }
    # wheel 3 at 3.5 s: implement engaged, slip 0.25 at 4.4 kN, pulling
    awk -F, '$1=="3.500000" && $2==3 { found=1; if ($9 < 0.24 || $9 > 0.26 || $3 < 900 || $10 != 0) exit 1 }
             END { exit !found }' "$tmp/run.csv"
}
check "run: field scenario, one row per tick and wheel" run_scenario

run_tick() {
    "$SIM" run --scenario tools/scenarios/field_pass.csv --tick-ms 5 >"$tmp/run5.csv" || return 1
    [ "$(wc -l <"$tmp/run5.csv")" -eq $((1201 * 4 + 1)) ]
}
check "run: --tick-ms 5" run_tick

printf '%s\n0,0,1,3.5,4000,110,\n0.5,0,nan,3.5,4000,110,\n' "$scen_header" >"$tmp/nan.csv"
run_nan() { # NaN ground speed: flagged (bit 0), outputs held and finite
    "$SIM" run --scenario "$tmp/nan.csv" --until-s 0.6 >"$tmp/nan.out" || return 1
    awk -F, '$1=="0.600000" { found=1; if ($10 % 2 != 1 || $3 ~ /nan|inf/) exit 1 } END { exit !found }' "$tmp/nan.out"
}
check "run: NaN input is flagged in status, outputs finite" run_nan

printf 'time,wheel\n' >"$tmp/h.csv"
check "run: wrong header" expect 1 'h.csv:1: header must be exactly' -- "$SIM" run --scenario "$tmp/h.csv"
printf '%s\n0,0,1,3.5,4000,110,\n0.1,0,1,x3,4000,110,\n' "$scen_header" >"$tmp/n.csv"
check "run: non-number names file, line and column" expect 1 "n.csv:3: column wheel_speed_radps: 'x3' is not a number" -- "$SIM" run --scenario "$tmp/n.csv"
printf '%s\n0,0,1,3.5,4000\n' "$scen_header" >"$tmp/c.csv"
check "run: missing columns" expect 1 'c.csv:2: expected 7 columns, found 5' -- "$SIM" run --scenario "$tmp/c.csv"
printf '%s\n0,0,1,3.5,4000,110,,9\n' "$scen_header" >"$tmp/e.csv"
check "run: extra columns" expect 1 'e.csv:2: expected 7 columns, found more than 7' -- "$SIM" run --scenario "$tmp/e.csv"
printf '%s\n0.2,0,1,3.5,4000,110,\n0.1,0,1,3.5,4000,110,\n' "$scen_header" >"$tmp/t.csv"
check "run: decreasing time" expect 1 't.csv:3: column t_s: times must not decrease' -- "$SIM" run --scenario "$tmp/t.csv"
printf '%s\n0,7,1,3.5,4000,110,\n' "$scen_header" >"$tmp/w.csv"
check "run: wheel index" expect 1 'w.csv:2: column wheel: must be 0, 1, 2 or 3' -- "$SIM" run --scenario "$tmp/w.csv"
: >"$tmp/empty.csv"
check "run: empty file" expect 1 'empty.csv:1: empty file' -- "$SIM" run --scenario "$tmp/empty.csv"
check "run: missing file" expect 1 "cannot open scenario '/nonexistent.csv'" -- "$SIM" run --scenario /nonexistent.csv

readme_table() { # the README's message table is the codec's (tire-dbc --markdown)
    "$BUILD/tire-dbc" --markdown >"$tmp/table.md" || return 1
    sed -n '/<!-- messages: tire-dbc --markdown -->/,/<!-- \/messages -->/p' README.md | sed '1d;$d' >"$tmp/readme.md"
    diff -u "$tmp/table.md" "$tmp/readme.md"
}
check "README message table matches tire-dbc --markdown" readme_table

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
