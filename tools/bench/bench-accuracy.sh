#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The bench's section "Accuracy at the bus against the true tyre": every
# scenario of tools/scenarios in both contacts through tools/scripts/accuracy.sh
# (each link's error against the true tyre on the 10 ms bus instants, at
# 0.05 ms in double, its model error, and at the node's configuration), the
# verdicts of the two product targets, and the accuracy-cost front of the
# baseline and LSSVM links (rigid contact) over tick, refresh and the step's
# theta, drawn by gnuplot. Prints the section as Markdown on stdout (bench.sh
# appends it to docs/benchmarks.md), progress on stderr.
#
# usage: tools/bench/bench-accuracy.sh [--cost FILE] [--bench-log FILE] [--work DIR]
#                                      [--cache DIR] [--figure PNG] [--no-front]
#   --cost FILE       the core's M4F cost per point: lines TICK_MS REFRESH_MS LINK
#                     INSTR_PER_WHEEL_MS, '#' comments (default tools/bench/front-cost.txt)
#   --bench-log FILE  the bench's M4F log: its lines "bench: core per wheel-ms tick T
#                     refresh R link L: N" take precedence over --cost
#   --work DIR        the CSVs and the figure's data (default $BUILD/bench/accuracy)
#   --cache DIR       accuracy.sh's cache of the true-tyre and model runs (default
#                     DIR/cache under --work; emptied first: the runs depend on the tree)
#   --figure PNG      the front's figure (default docs/figures/accuracy_front.png)
#   --no-front        the accuracy tables only (no front, no figure, no gnuplot)
# Needs gnuplot (Debian package gnuplot-nox) for the figure.
set -eu
BUILD=${BUILD:-build}
GNUPLOT=${GNUPLOT:-gnuplot}
export BUILD
cost_file=tools/bench/front-cost.txt
bench_log=""
work="$BUILD/bench/accuracy"
cache=""
figure=docs/figures/accuracy_front.png
front=true
die() { echo "bench-accuracy: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
    case $1 in
    -h | --help) sed -n 's/^# \{0,1\}//p' "$0" | sed -n '2,/^$/p'; exit 0 ;;
    --no-front) front=false; shift; continue ;;
    esac
    [ $# -ge 2 ] || die "option '$1' needs a value"
    case $1 in
    --cost) cost_file=$2 ;;
    --bench-log) bench_log=$2 ;;
    --work) work=$2 ;;
    --cache) cache=$2 ;;
    --figure) figure=$2 ;;
    *) die "unknown option '$1' (see --help)" ;;
    esac
    shift 2
done
step() { echo "bench-accuracy: $*" >&2; }
say() { printf '%s\n' "$*"; }
if $front; then
    command -v "$GNUPLOT" >/dev/null || { echo "bench-accuracy: gnuplot not found: install the Debian package gnuplot-nox" >&2; exit 1; }
    [ -r "$cost_file" ] || die "cannot read the cost file '$cost_file'"
fi
mkdir -p "$work"
[ -n "$cache" ] || { cache="$work/cache"; rm -rf "$cache"; }
mkdir -p "$cache"

# the node's configuration (tire-sim run's defaults): the tick as --help states
# it, the refresh period and theta as core/tire.h defines them
sim_default() { "$BUILD/tire-sim" run --help 2>&1 | grep -e "$1" | sed -n 's/.*default \([0-9.]*\).*/\1/p'; }
tick_ms=$(sim_default '--tick-ms')
refresh_ms=$(awk '$1 == "#define" && $2 == "TIRE_REFRESH_NODE_US" { sub(/U$/, "", $3); print $3 / 1000 }' core/tire.h)
theta=$(awk '$1 == "#define" && $2 == "TIRE_STEP_THETA_NUM" { sub(/U$/, "", $3); print $3 }' core/tire.h)
[ -n "$tick_ms" ] && [ -n "$refresh_ms" ] && [ -n "$theta" ] || die "cannot read the defaults of '$BUILD/tire-sim run --help'"
step "every scenario, both contacts, five links (tools/scripts/accuracy.sh)"
bash tools/scripts/accuracy.sh --cache "$cache" --progress >"$work/accuracy.csv"
scenarios=$(tail -n +2 "$work/accuracy.csv" | cut -d, -f1 | sort -u | tr '\n' ' ')
nscn=$(echo $scenarios | wc -w)

say "## Accuracy at the bus against the true tyre"
say ""
say "The true tyre is the ring model with the reference sidewall (tools/lib/sidewall.c, the model"
say "tire-datagen records the training data from) as its rim-ring link, in double at 0.05 ms with its"
say "Jacobian every tick (\`tire-sim --model truth\`): the stand-in for a measured tyre. Each link runs the"
say "same scenario and contact twice: *model*, the link in double at 0.05 ms with its Jacobian every tick"
say "(what the link itself gets wrong: its model error; the integer links' model run is their float twin's,"
say "int-baseline: baseline, int-lssvm: lssvm-q); *node*, the float simulator at the node's configuration"
say "(\`tire-sim run\` without timing options: $tick_ms ms tick, Jacobian every $refresh_ms ms, wheels staggered, theta $theta/16)."
say "Error: the difference from the true tyre on the bus instants (every 10 ms, the node's output cycle)"
say "after 0.2 s, over every wheel; RMS and largest, drawbar pull N / vertical force F_z N / torque N m."
say "Every scenario of tools/scenarios ($nscn). Reproduce: \`bash tools/scripts/accuracy.sh --cache DIR\`"
say "(one CSV row per scenario, contact, link and run), or this section: \`bash tools/bench/bench-accuracy.sh\`."
say ""
say "Targets, at the node's configuration on every scenario: (a) *integration adds at most half the"
say "model error*: an LSSVM link's node RMS <= 1.5 x its model RMS + 10 N (2 N m for torque), each output,"
say "both contacts; (b) *the learned link is worth it*: the geometric mean over the scenarios of LSSVM node"
say "RMS / baseline node RMS <= 0.6 on pull, F_z and torque, in each contact. A miss is stated with its"
say "excess."
say ""

# the per-contact tables with the verdicts of (a)
for contact in rigid flexible; do
    say "### $contact contact: error against the true tyre, RMS and largest"
    say ""
    say "| scenario | link | model RMS pull / F_z / torque | node RMS pull / F_z / torque | node largest pull / F_z / torque | (a) node RMS <= 1.5 x model + 10 N (2 N m) |"
    say "|---|---|---|---|---|---|"
    awk -F, -v contact="$contact" -v scns="$scenarios" -v misses="$work/misses-$contact.txt" '
        NR == 1 { next }
        $2 == contact { k = $1 "," $3 "," $4; rms[k] = $5 " / " $6 " / " $7; mx[k] = $8 " / " $9 " / " $10
                        r[k, 1] = $5; r[k, 2] = $6; r[k, 3] = $7; have[$1 "," $3] = 1 }
        END {
            split("pull F_z torque", what, " "); split("10 10 2", add, " ")
            nl = split("baseline lssvm lssvm-q int-baseline int-lssvm", links, " ")
            ns = split(scns, scn, " ")
            for (i = 1; i <= ns; i++) for (j = 1; j <= nl; j++) {
                s = scn[i]; l = links[j]
                if (!((s "," l) in have)) continue
                m = s "," l ",model"; n = s "," l ",node"
                v = "-"
                if (l ~ /lssvm/) {
                    v = ""; checks += 3
                    for (o = 1; o <= 3; o++) {
                        b = sprintf("%.2f", 1.5 * r[m, o] + add[o]) + 0
                        if (r[n, o] > b + 1e-9) {
                            v = v (v == "" ? "" : "; ") sprintf("%s %.2f > %.2f (+%.2f)", what[o], r[n, o], b, r[n, o] - b)
                            printf "%s %s %s %.2f %.2f\n", l, s, what[o], r[n, o], b > misses
                        }
                    }
                    if (v == "") v = "yes"; else v = "**no**: " v
                }
                printf "| %s | %s | %s | %s | %s | %s |\n", s, l, rms[m], rms[n], mx[n], v
            }
            close(misses)
        }' "$work/accuracy.csv"
    touch "$work/misses-$contact.txt"
    say ""
    for l in lssvm lssvm-q int-lssvm; do
        [ "$contact" = rigid ] || [ "$l" != int-lssvm ] || continue
        n=$(awk -v l="$l" '$1 == l' "$work/misses-$contact.txt" | wc -l)
        if [ "$n" -eq 0 ]; then
            say "(a) on the $l link, $contact contact: holds on all $((3 * nscn)) scenario-outputs."
        else
            say "(a) on the $l link, $contact contact: **misses $n of $((3 * nscn))** scenario-outputs: $(awk -v l="$l" '$1 == l {
                printf "%s%s %s by %.2f", sep, $2, $3, $4 - $5; sep = ", " }' "$work/misses-$contact.txt")."
        fi
    done
    say ""
done

# the geometric means of the ratios (b): RMS floored at 0.01, the CSV's resolution
# geomean CONTACT LINK REF RUN: "pull fz torque" of geomean over scenarios of LINK RMS / REF RMS
geomean() {
    awk -F, -v c="$1" -v l="$2" -v b="$3" -v run="$4" -v fmt=%.2f -f tools/scripts/accuracy-geomean.awk "$work/accuracy.csv" |
        sed 's/^nan nan nan$/- - -/'
}
verdict_b() { # "pull fz torque" ratios: the verdict of (b) and its margins
    echo "$1" | awk '{ split("pull F_z torque", w, " "); v = ""; m = ""
        for (o = 1; o <= 3; o++) {
            if ($o + 0 <= 0.6) m = m (m == "" ? "" : ", ") sprintf("%s by %.2f", w[o], 0.6 - $o)
            else v = v (v == "" ? "" : ", ") sprintf("%s by %.2f (%.2f > 0.6)", w[o], $o - 0.6, $o)
        }
        if (v == "") printf "yes; margins %s", m
        else printf "**no**: misses %s%s", v, (m == "" ? "" : "; holds on " m) }'
}
say "### Summary: is the learned link worth it"
say ""
say "Geometric mean over the $nscn scenarios of the ratio of RMS errors against the true tyre (an RMS below"
say "0.01, the CSV's resolution, counts as 0.01), at the model (0.05 ms, double) and at the node's"
say "configuration; (b) is the target at the node: <= 0.6 on each output. The integer pair is rigid only."
say ""
say "| contact | ratio | model: pull / F_z / torque | node: pull / F_z / torque | (b) at the node, <= 0.6 |"
say "|---|---|---|---|---|"
: >"$work/summary.txt"
for contact in rigid flexible; do
    for pair in lssvm:baseline lssvm-q:baseline int-lssvm:int-baseline; do
        l=${pair%%:*}
        b=${pair#*:}
        [ "$contact" = rigid ] || [ "$b" != int-baseline ] || continue
        gm=$(geomean "$contact" "$l" "$b" model)
        gn=$(geomean "$contact" "$l" "$b" node)
        say "| $contact | $l / $b | ${gm// / / } | ${gn// / / } | $(verdict_b "$gn") |"
        [ "$pair" != lssvm:baseline ] || {
            echo "bench: accuracy $contact lssvm/baseline geomean pull F_z torque: $gn" >>"$work/summary.txt"
            echo "bench: accuracy model $contact lssvm/baseline geomean pull F_z torque: $gm" >>"$work/summary.txt"
        }
    done
done
say ""
say "The same, machine-readable (node first, then the model at 0.05 ms):"
say ""
say '```text'
say "$(awk '$3 != "model"' "$work/summary.txt")"
say "$(awk '$3 == "model"' "$work/summary.txt")"
say '```'
say ""
cat "$work/summary.txt" >&2

$front || exit 0

# the accuracy-cost front: baseline and LSSVM, rigid contact, node runs only
points="1:0:16 1:0:10 1:8:16 1:8:10 1:16:16 1:16:10 2:0:16 2:0:10 2:8:16 2:8:10 2:16:16 2:16:10 5:0:16 5:8:16 5:16:16"
run_point() {
    local t=${1%%:*} rest=${1#*:}
    local r=${rest%%:*} th=${rest#*:}
    bash tools/scripts/accuracy.sh --runs node --links "baseline lssvm" --contacts rigid --cache "$cache" \
        --node-args "--tick-ms $t --refresh-ms $r --step-theta $th" >"$work/front-$t-$r-$th.csv"
}
# two points at a time: the true-tyre runs are in the cache already
set -- $points
while [ $# -gt 0 ]; do
    step "front: tick/refresh/theta $1 ${2:-}"
    run_point "$1" &
    p1=$!
    p2=""
    if [ $# -ge 2 ]; then run_point "$2" & p2=$!; fi
    wait "$p1" || die "accuracy.sh failed at the point $1"
    [ -z "$p2" ] || wait "$p2" || die "accuracy.sh failed at the point $2"
    shift
    [ $# -eq 0 ] || shift
done
# cost T R LINK: the bench log's M4F figure, else the cost file's; prints "N SOURCE"
cost() {
    local n=""
    if [ -n "$bench_log" ] && [ -r "$bench_log" ]; then
        n=$(sed -n "s/^bench: core per wheel-ms tick $1 refresh $2 link $3: *\([0-9.]*\).*/\1/p" "$bench_log" | head -1)
        [ -z "$n" ] || { echo "$n log"; return; }
    fi
    n=$(awk -v t="$1" -v r="$2" -v l="$3" '$1 !~ /^#/ && $1 == t && $2 == r && $3 == l { print $4; exit }' "$cost_file")
    [ -n "$n" ] || die "no cost for tick $1 refresh $2 link $3 in $cost_file"
    echo "$n file"
}
: >"$work/front.txt"
: >"$work/front-baseline.dat"
: >"$work/front-lssvm.dat"
for p in $points; do
    t=${p%%:*}
    rest=${p#*:}
    r=${rest%%:*}
    th=${rest#*:}
    for l in baseline lssvm; do
        g=$(awk -F, -v l="$l" 'function fl(x) { return x < 0.01 ? 0.01 : x }
            NR > 1 && $3 == l { n++; for (o = 1; o <= 3; o++) s[o] += log(fl($(4 + o))) }
            END { printf "%.2f %.2f %.2f\n", exp(s[1] / n), exp(s[2] / n), exp(s[3] / n) }' "$work/front-$t-$r-$th.csv")
        c=$(cost "$t" "$r" "$l")
        set -- $c
        echo "$t $r $th $l $1 $2 $g" >>"$work/front.txt"
        echo "$1 $g $t/$r/$th" >>"$work/front-$l.dat"
    done
done
from_log=$(awk '$6 == "log"' "$work/front.txt" | wc -l)
say "### The accuracy-cost front (baseline and LSSVM links, rigid contact)"
say ""
say "The node runs of the table above at other ticks, refresh periods and weights of the step: tick 1, 2"
say "and 5 ms, the Jacobian every tick (refresh 0), every 8 or every 16 ms, theta 16/16 (linearly implicit"
say "Euler) or 10/16; the node runs at $tick_ms ms, every $refresh_ms ms, theta $theta/16. The core uses theta 16/16 above a 2 ms tick anyway, so the 5 ms points are run"
say "at 16 only. Error: the geometric mean over the $nscn scenarios of the node RMS against the true tyre."
say "Cost: the core's Cortex-M4F instructions per wheel per ms of simulated time at that tick and refresh"
if [ "$from_log" -eq "$(wc -l <"$work/front.txt")" ]; then
    say "(core alone, staggered wheels), from the M4F run of this same bench."
else
    say "(core alone, staggered wheels) from tools/bench/front-cost.txt, which is seeded from the M4F tables"
    say "\"Refresh period\" and \"CPU load\" above at a 1 ms tick (per 4-wheel tick / 4 / tick in ms; the Jacobian"
    say "every tick at 2 and 5 ms is the 10 ms row scaled, every 16 ms at 2 and 5 ms estimated from tire_step's cost"
    say "per call without and with a refresh); the costs come from the M4F table of this same bench"
    say "run once it prints them per tick and refresh ($from_log of $(wc -l <"$work/front.txt") do now)."
fi
say "Budgets per wheel-ms: 4 200 instructions on the LSSVM link, 2 000 on the baseline link. Reproduce:"
say "\`bash tools/scripts/accuracy.sh --runs node --links \"baseline lssvm\" --contacts rigid --node-args \"--tick-ms T --refresh-ms R --step-theta N\"\`."
say ""
say "| tick ms | refresh ms | theta /16 | instructions per wheel-ms, baseline / lssvm | baseline: pull / F_z / torque | lssvm: pull / F_z / torque | lssvm / baseline: pull / F_z / torque |"
say "|---|---|---|---|---|---|---|"
awk '{ k = $1 " " $2 " " $3; if (!(k in c)) order[++n] = k
       c[k] = c[k] (c[k] == "" ? "" : " / ") sprintf("%.0f", $5); e[k, $4] = $7 " / " $8 " / " $9
       for (o = 1; o <= 3; o++) v[k, $4, o] = $(6 + o) }
     END { for (i = 1; i <= n; i++) { k = order[i]; split(k, f, " ")
             printf "| %s | %s | %s | %s | %s | %s | %.2f / %.2f / %.2f |\n", f[1], (f[2] == 0 ? "0 (every tick)" : f[2]), f[3], c[k],
                 e[k, "baseline"], e[k, "lssvm"], v[k, "lssvm", 1] / v[k, "baseline", 1],
                 v[k, "lssvm", 2] / v[k, "baseline", 2], v[k, "lssvm", 3] / v[k, "baseline", 3] } }' "$work/front.txt" |
    while IFS= read -r line; do say "$line"; done
say ""
mkdir -p "$(dirname "$figure")"
"$GNUPLOT" -e "out='$figure'; data='$work'" tools/bench/accuracy-front.gp
say "Figure: $figure (the geometric-mean RMS error of F_z and of pull against the cost, log scales; points"
say "labelled tick/refresh/theta, the budgets as vertical lines)."
say ""
say "![The accuracy-cost front: error of F_z and of pull against M4F instructions per wheel-ms](figures/$(basename "$figure"))"
say ""
step "section done"
