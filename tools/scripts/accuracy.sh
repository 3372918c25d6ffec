#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Accuracy at the bus against the true tyre (docs/design.md "Accuracy at the
# bus"): the ring model with the reference sidewall as its link (`tire-sim
# --model truth`, double, 0.05 ms) drives nothing but the comparison. Each
# link is run twice on the same scenario and contact:
#   model: the double simulator at 0.05 ms, its Jacobian every tick: what the
#          link itself gets wrong (its model error);
#   node:  the float simulator with no timing option, which is the node's
#          configuration (tick, refresh schedule, stagger, input handling).
# Both are compared with the true tyre on the bus instants (every 10 ms, the
# node's output cycle) after --from-s, over every wheel, matched by whole
# microseconds. One CSV row per scenario, contact, link and run:
#
#   scenario,contact,link,run,rms_pull_N,rms_fz_N,rms_torque_Nm,max_pull_N,max_fz_N,max_torque_Nm
#
# usage: tools/scripts/accuracy.sh [--scenarios "F ..."] [--links "L ..."] [--contacts "C ..."]
#                                  [--node-args "..."] [--runs "model node"] [--from-s S]
#                                  [--cache DIR] [--progress]
# Defaults: every tools/scenarios/*.csv; links baseline lssvm lssvm-q int-baseline
# int-lssvm; contacts rigid flexible (the integer tick has the rigid contact only,
# so its links are left out of the flexible rows); --from-s 0.2. --node-args go to
# the node runs (e.g. "--tick-ms 2" for a point of the accuracy-cost front).
# The integer tick's model run is its float twin's (int-baseline: baseline,
# int-lssvm: lssvm-q, the same map in the same fixed point): a 0.05 ms tick is
# below the integer tick's format. --cache DIR keeps the true-tyre and model
# runs, which do not depend on --node-args; it is not keyed by the tree, so
# empty it after a change of the core. FLOAT_SIM and REF_SIM name the
# simulators (default $BUILD/tire-sim and $BUILD/f64/tire-sim).
set -eu
BUILD=${BUILD:-build}
FLOAT_SIM=${FLOAT_SIM:-$BUILD/tire-sim}
REF_SIM=${REF_SIM:-$BUILD/f64/tire-sim}
scenarios=$(ls tools/scenarios/*.csv)
links="baseline lssvm lssvm-q int-baseline int-lssvm"
contacts="rigid flexible"
runs="model node"
node_args=""
from_s=0.2
cache=""
progress=false
die() { echo "accuracy: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
    case $1 in
    --progress) progress=true; shift; continue ;;
    -h | --help) sed -n 's/^# \{0,1\}//p' "$0" | sed -n '2,/^$/p'; exit 0 ;;
    esac
    [ $# -ge 2 ] || die "option '$1' needs a value"
    case $1 in
    --scenarios) scenarios=$2 ;;
    --links) links=$2 ;;
    --contacts) contacts=$2 ;;
    --runs) runs=$2 ;;
    --node-args) node_args=$2 ;;
    --from-s) from_s=$2 ;;
    --cache) cache=$2 ;;
    *) die "unknown option '$1' (see --help)" ;;
    esac
    shift 2
done
for sim in "$FLOAT_SIM" "$REF_SIM"; do
    [ -x "$sim" ] || { echo "accuracy: no simulator '$sim' (make all)" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "$cache" ] || cache="$work/cache"
mkdir -p "$cache"
# bus FILE: the rows of a run on the bus instants, keyed by whole microseconds
bus() {
    awk -F, 'NR > 1 { us = int($1 * 1e6 + 0.5); if (us % 10000 == 0) print us "," $2 "," $3 "," $4 "," $5 }' "$1"
}
# cached NAME SIM ARGS...: the bus rows of one fine run, kept in the cache
cached() {
    local name=$1 sim=$2
    shift 2
    if [ ! -s "$cache/$name" ]; then
        "$sim" run "$@" >"$work/run.csv" || die "'$sim run $*' failed"
        bus "$work/run.csv" >"$cache/$name.tmp"
        mv "$cache/$name.tmp" "$cache/$name"
    fi
    echo "$cache/$name"
}
# compare REF RUN: the RMS and largest errors of RUN's bus rows against REF's
compare() {
    awk -F, -v from_us="$(awk -v s="$from_s" 'BEGIN { printf "%d", s * 1e6 + 0.5 }')" '
        function abs(x) { return x < 0 ? -x : x }
        NR == FNR { k = $1 "," $2; p[k] = $3; z[k] = $4; q[k] = $5; next }
        $1 >= from_us {
            k = $1 "," $2
            if (!(k in z)) next
            n++
            e = $3 - p[k]; sp += e * e; if (abs(e) > mp) mp = abs(e)
            e = $4 - z[k]; sz += e * e; if (abs(e) > mz) mz = abs(e)
            e = $5 - q[k]; sq += e * e; if (abs(e) > mq) mq = abs(e)
        }
        END {
            if (n == 0) { print "accuracy: no common bus instants" > "/dev/stderr"; exit 1 }
            printf "%.2f,%.2f,%.2f,%.1f,%.1f,%.1f\n", sqrt(sp / n), sqrt(sz / n), sqrt(sq / n), mp, mz, mq
        }' "$1" "$2"
}
echo "scenario,contact,link,run,rms_pull_N,rms_fz_N,rms_torque_Nm,max_pull_N,max_fz_N,max_torque_Nm"
for scn in $scenarios; do
    [ -r "$scn" ] || die "cannot read scenario '$scn'"
    name=$(basename "$scn" .csv)
    for contact in $contacts; do
        truth=$(cached "$name-$contact-truth" "$REF_SIM" --scenario "$scn" --model truth --contact "$contact" \
            --tick-ms 0.05 --refresh-ms 0)
        for link in $links; do
            case $link in int-*) [ "$contact" = rigid ] || continue ;; esac
            for r in $runs; do
                if [ "$r" = model ]; then
                    fine=$link
                    case $link in int-baseline) fine=baseline ;; int-lssvm) fine=lssvm-q ;; esac
                    sim=$REF_SIM
                    [ "$fine" = lssvm-q ] && sim=$FLOAT_SIM # the fixed-point map's own numbers
                    out=$(cached "$name-$contact-$fine-model" "$sim" --scenario "$scn" --model "$fine" \
                        --contact "$contact" --tick-ms 0.05 --refresh-ms 0)
                else
                    # shellcheck disable=SC2086
                    "$FLOAT_SIM" run --scenario "$scn" --model "$link" --contact "$contact" $node_args \
                        >"$work/node.csv" || die "'$FLOAT_SIM run' on $scn ($link, $contact) failed"
                    bus "$work/node.csv" >"$work/node.bus"
                    out="$work/node.bus"
                fi
                echo "$name,$contact,$link,$r,$(compare "$truth" "$out")"
            done
        done
        ! $progress || echo "accuracy: $name $contact done" >&2
    done
done
