#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Transient error against a fine-step double reference: every scenario is run
# by the float simulator at each tick and by the double simulator at a fine
# tick, both through `tire-sim run` (the same inputs, 10 ms frames held), and
# the largest differences of drawbar pull, vertical force and wheel torque
# over all wheels and all common tick times are printed as CSV:
#
#   scenario,model,tick_ms,drawbar_pull_N,vertical_force_N,torque_Nm
#
# usage: tools/scripts/transient.sh [--scenarios "F ..."] [--models "M ..."] [--ticks "T ..."]
#                           [--ref-tick-ms T] [--run-args "..."] [--ref-args "..."] [--ref-dir DIR]
#                           [--ref-cache DIR]
# Defaults: every tools/scenarios/*.csv, models baseline lssvm lssvm-q, ticks
# 1 2 5, reference at 0.05 ms. FLOAT_SIM and REF_SIM name the simulators
# (default $BUILD/tire-sim and $BUILD/f64/tire-sim): FLOAT_SIM of another
# checkout measures its code against the same reference. --run-args go to the
# float runs, --ref-args to the reference runs (options of `tire-sim run`).
# --ref-dir drives the reference with DIR/NAME.csv instead of the scenario
# NAME.csv itself: the same signals in finer frames (make-scenarios.sh DIR 1)
# measure how far the runs' 10 ms frames are from the signal itself.
# --ref-cache DIR keeps the reference runs there and takes them from there
# when present (the reference is the slow part): give every combination of
# --ref-dir, --ref-tick-ms and --ref-args its own DIR.
set -eu
BUILD=${BUILD:-build}
FLOAT_SIM=${FLOAT_SIM:-$BUILD/tire-sim}
REF_SIM=${REF_SIM:-$BUILD/f64/tire-sim}
scenarios=$(ls tools/scenarios/*.csv)
models="baseline lssvm lssvm-q"
ticks="1 2 5"
ref_tick=0.05
run_args=""
ref_args=""
ref_dir=""
ref_cache=""
die() { echo "transient: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
    [ $# -ge 2 ] || die "option '$1' needs a value"
    case $1 in
    --scenarios) scenarios=$2 ;;
    --models) models=$2 ;;
    --ticks) ticks=$2 ;;
    --ref-tick-ms) ref_tick=$2 ;;
    --run-args) run_args=$2 ;;
    --ref-args) ref_args=$2 ;;
    --ref-dir) ref_dir=$2 ;;
    --ref-cache) ref_cache=$2 ;;
    *) die "unknown option '$1'" ;;
    esac
    shift 2
done
for sim in "$FLOAT_SIM" "$REF_SIM"; do
    [ -x "$sim" ] || { echo "transient: no simulator '$sim' (make all)" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -z "$ref_cache" ] || mkdir -p "$ref_cache"
echo "scenario,model,tick_ms,drawbar_pull_N,vertical_force_N,torque_Nm"
for scn in $scenarios; do
    [ -r "$scn" ] || { echo "transient: cannot read scenario '$scn'" >&2; exit 1; }
    ref_scn=$scn
    [ -z "$ref_dir" ] || ref_scn="$ref_dir/$(basename "$scn")"
    [ -r "$ref_scn" ] || { echo "transient: cannot read scenario '$ref_scn'" >&2; exit 1; }
    for model in $models; do
        # the reference rows on the 1 ms grid: every tick compared lies on it
        ref="$work/ref.csv"
        rm -f "$ref"
        [ -z "$ref_cache" ] || ref="$ref_cache/$(basename "$ref_scn" .csv)-$model.csv"
        if [ ! -s "$ref" ]; then
            # shellcheck disable=SC2086
            "$REF_SIM" run --scenario "$ref_scn" --model "$model" --tick-ms "$ref_tick" $ref_args |
                awk -F, 'NR > 1 && $1 ~ /000$/' >"$ref.tmp"
            mv "$ref.tmp" "$ref"
        fi
        for tick in $ticks; do
            # shellcheck disable=SC2086
            "$FLOAT_SIM" run --scenario "$scn" --model "$model" --tick-ms "$tick" $run_args >"$work/run.csv"
            awk -F, -v scn="$(basename "$scn" .csv)" -v model="$model" -v tick="$tick" '
                function abs(x) { return x < 0 ? -x : x }
                NR == FNR { k = $1 "," $2; dp[k] = $3; fz[k] = $4; tq[k] = $5; next }
                FNR > 1 {
                    k = $1 "," $2
                    if (!(k in fz)) next
                    n++
                    e = abs($3 - dp[k]); if (e > edp) edp = e
                    e = abs($4 - fz[k]); if (e > efz) efz = e
                    e = abs($5 - tq[k]); if (e > etq) etq = e
                }
                END {
                    if (n == 0) { print "transient: no common tick times in " scn > "/dev/stderr"; exit 1 }
                    printf "%s,%s,%s,%.1f,%.1f,%.1f\n", scn, model, tick, edp, efz, etq
                }' "$ref" "$work/run.csv"
        done
    done
done
