#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Online soil identification (core/tire_soil_id.h, docs/identification.md):
# make bench's section, sourced by tools/bench/bench.sh (its say, step,
# $work, $BUILD), and the figures tests/test_identify.sh pins.
#
#   bench-identify.sh --values DIR   the accuracy figures as "key value" lines
#                                    (no emulator); DIR holds the runs
#
# Each soil below, none of them a preset, drives the true tyre (tire-sim
# --model truth: the ring model on the reference sidewall, double, 0.05 ms)
# through 12 s of slip steps from 0.05 to 0.45 at 3 kN and back at 5 kN; its
# soil torque and ring sinkage at each 10 ms row become the measured
# scenario's drive_torque_Nm and sinkage_m. tire-sim identify (the float
# core) identifies a soil from it, from LETE sand as the initial guess, with
# the sinkage and without it. The identified soil, and each preset, then
# predict drawbar pull and torque at 4 kN and slips 0.1 .. 0.4 (tire-sim
# sweep), against the true tyre's (tire-sim sweep --model truth). The score
# of a prediction is its largest error over 10 % of the true value or 30 N
# (pull) and 10 N m (torque): 1 is the target's edge.
BUILD=${BUILD:-build}
SIM="$BUILD/tire-sim"
REF_SIM="$BUILD/f64/tire-sim"

# The soils: name, then --soil-set words, then where they come from. Wong,
# Theory of Ground Vehicles, Table 2.3 gives n, k_c, k_phi, c, phi; K is the
# preset's of the same kind (sandy loam 25 mm, clayey soil 6 mm); c1 0.43
# and c2 0.32 are the initial guess's (LETE's, and four of the five presets').
ID_SOILS=(
    "rubicon|n=0.66 k_c=6.9e3 k_phi=752e3 c_pa=3.7e3 phi_deg=29.8 K_m=0.025|Rubicon sandy loam, 43 % (Wong, Table 2.3)"
    "upland|n=1.10 k_c=74.6e3 k_phi=2080e3 c_pa=3.3e3 phi_deg=33.7 K_m=0.025|Upland sandy loam, 51 % (Wong, Table 2.3)"
    "michigan|n=0.4 k_c=11.42e3 k_phi=808.96e3 c_pa=9.65e3 phi_deg=35 K_m=0.025|Sandy loam (Michigan), 23 % (Wong, Table 2.3)"
    "clay55|n=0.7 k_c=16.03e3 k_phi=1262.53e3 c_pa=2.07e3 phi_deg=10 K_m=0.006|Clayey soil (Thailand), 55 % (Wong, Table 2.3)"
    "lete_perturbed|n=0.95 k_c=61.2e3 k_phi=3180.6e3 c_pa=2.0e3 phi_deg=26 K_m=0.018|LETE sand perturbed: n +20 %, k_c and k_phi -40 %, c +54 %, phi -16 %, K +50 %"
)
ID_PRESETS="lete dry_sand sandy_loam clayey_soil clay_loam"
ID_SWEEP="--load 4000 --slip 0.1:0.4:0.05"

# id_drive FILE [constant]: the drive: 2 m/s, 110 kPa, 10 ms rows, 18 steps
# of 2/3 s; slips 0.05 .. 0.45 at 3 kN, then 0.45 .. 0.05 at 5 kN; constant:
# slip 0.2 throughout, the load switching between 3 and 5 kN every step.
id_drive() {
    awk -v constant="${2:-}" 'BEGIN {
        R = 0.35785; v = 2.0
        print "t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm"
        for (k = 0; k < 1200; k++) {
            t = k * 0.01; seg = int(k / (1200 / 18))
            if (constant != "") { s = 0.2; W = (seg % 2) ? 5000 : 3000 }
            else if (seg < 9) { s = 0.05 + 0.05 * seg; W = 3000 }
            else { s = 0.45 - 0.05 * (seg - 9); W = 5000 }
            printf "%.2f,0,%.4f,%.6f,%.1f,110.0,\n", t, v, v / ((1 - s) * R), W
        } }' >"$1"
}

# id_sets WORDS: each K=V word as a --soil-set option
id_sets() { local w; for w in $1; do printf -- '--soil-set %s ' "$w"; done; }

# id_measure DRIVE TRUTH OUT [nosinkage] [NOISE SEED]: the drive's rows with
# the true tyre's torque (and sinkage) at their instants, each times
# 1 + NOISE x N(0, 1) when NOISE is given
id_measure() {
    awk -F, -v nos="${4:-}" -v noise="${5:-0}" -v seed="${6:-1}" '
        function gauss() { return sqrt(-2 * log(1 - rand())) * cos(6.283185307179586 * rand()) }
        BEGIN { srand(seed) }
        NR == FNR { if (FNR > 1) { k = sprintf("%d,%d", int($1 * 1000 + 0.5), $2); m[k] = $5; h[k] = $8 } next }
        FNR == 1 { print $0 (nos ? "" : ",sinkage_m"); next }
        {
            k = sprintf("%d,%d", int($1 * 1000 + 0.5), $2)
            if (!(k in m)) { print "bench-identify: no true row at " k > "/dev/stderr"; exit 1 }
            tq = m[k] * (1 + noise * gauss()); hh = h[k] * (1 + noise * gauss())
            printf "%s,%s,%s,%s,%s,%s,%.6g%s\n", $1, $2, $3, $4, $5, $6, tq, nos ? "" : sprintf(",%.6g", hh)
        }' "$2" "$1" >"$3"
}

# id_score TRUE_SWEEP SWEEP: "score pull_N torque_Nm", the largest of each
id_score() {
    paste -d, "$1" "$2" | awk -F, 'NR > 1 {
        dp = $15 - $6; dq = $16 - $7; dp = dp < 0 ? -dp : dp; dq = dq < 0 ? -dq : dq
        tp = 0.1 * ($6 < 0 ? -$6 : $6); tp = tp < 30 ? 30 : tp
        tq = 0.1 * ($7 < 0 ? -$7 : $7); tq = tq < 10 ? 10 : tq
        s = dp / tp; if (dq / tq > s) s = dq / tq
        if (s > m) m = s; if (dp > mp) mp = dp; if (dq > mq) mq = dq }
        END { printf "%.3f %.1f %.1f\n", m, mp, mq }'
}

# id_run DIR NAME MEASURED [INITIAL]: identify, then predict; prints
# "score pull_N torque_Nm confidence status" and keeps DIR/NAME.words
id_run() {
    local dir=$1 name=$2 meas=$3 init=${4:-lete}
    "$SIM" identify --soil "$init" --scenario "$meas" >"$dir/$name.id" 2>"$dir/$name.err" ||
        { echo "bench-identify: tire-sim identify failed on $meas:" >&2; cat "$dir/$name.err" >&2; return 1; }
    tail -1 "$dir/$name.id" >"$dir/$name.words"
    # shellcheck disable=SC2046 # one option per word
    "$SIM" sweep --soil "$init" $(id_sets "$(cat "$dir/$name.words")") $ID_SWEEP >"$dir/$name.sweep" 2>/dev/null
    local conf status
    conf=$(sed -n 's/^confidence=\([0-9.]*\) .*/\1/p' "$dir/$name.id")
    status=$(awk -F, 'NR == 2 { print $10 }' "$dir/$name.id")
    echo "$(id_score "$dir/truth.sweep" "$dir/$name.sweep") $conf $status"
}

# id_truth DIR WORDS [DRIVE]: the true tyre on the soil through the drive, and its steady states at 4 kN
id_truth() {
    local dir=$1 words=$2 drive=${3:-$1/drive.csv}
    # shellcheck disable=SC2046
    "$REF_SIM" run --model truth $(id_sets "$words") --scenario "$drive" --tick-ms 0.05 --refresh-ms 0 >"$dir/truth.run"
    # shellcheck disable=SC2046
    "$REF_SIM" sweep --model truth $(id_sets "$words") $ID_SWEEP >"$dir/truth.sweep"
}

# id_values DIR: every figure of the section as "key value" lines
id_values() {
    local out=$1 entry name words dir p best best_name r
    mkdir -p "$out"
    id_drive "$out/drive.csv"
    for entry in "${ID_SOILS[@]}"; do
        IFS='|' read -r name words _ <<<"$entry"
        dir="$out/$name"
        mkdir -p "$dir"
        id_truth "$dir" "$words" "$out/drive.csv" || return 1
        id_measure "$out/drive.csv" "$dir/truth.run" "$dir/meas.csv" || return 1
        id_measure "$out/drive.csv" "$dir/truth.run" "$dir/meas-torque.csv" nosinkage || return 1
        r=$(id_run "$dir" sinkage "$dir/meas.csv") || return 1
        echo "$name.sinkage $r"
        r=$(id_run "$dir" torque "$dir/meas-torque.csv") || return 1
        echo "$name.torque $r"
        best=""
        for p in $ID_PRESETS; do
            "$SIM" sweep --soil "$p" $ID_SWEEP >"$dir/preset-$p.sweep" 2>/dev/null
            r=$(id_score "$dir/truth.sweep" "$dir/preset-$p.sweep")
            if [ -z "$best" ] || awk -v a="${r%% *}" -v b="${best%% *}" 'BEGIN { exit !(a < b) }'; then
                best=$r
                best_name=$p
            fi
        done
        echo "$name.preset $best $best_name"
    done
    # Rubicon again: measurement noise, other initial guesses, less driving, a constant slip
    dir="$out/rubicon"
    id_measure "$out/drive.csv" "$dir/truth.run" "$dir/meas-noise.csv" "" 0.02 7
    id_measure "$out/drive.csv" "$dir/truth.run" "$dir/meas-noise-torque.csv" nosinkage 0.02 7
    echo "rubicon.noise.sinkage $(id_run "$dir" noise "$dir/meas-noise.csv")"
    echo "rubicon.noise.torque $(id_run "$dir" noise-torque "$dir/meas-noise-torque.csv")"
    for p in clay_loam dry_sand; do
        echo "rubicon.from_$p.sinkage $(id_run "$dir" "from-$p" "$dir/meas.csv" "$p")"
    done
    for s in 3 6 9; do
        awk -F, -v s="$s" 'NR == 1 || $1 + 0 < s' "$dir/meas.csv" >"$dir/meas-$s.csv"
        echo "rubicon.after_${s}s.sinkage $(id_run "$dir" "after-$s" "$dir/meas-$s.csv")"
    done
    mkdir -p "$out/constant"
    id_drive "$out/constant/drive.csv" constant
    IFS='|' read -r _ words _ <<<"${ID_SOILS[0]}"
    id_truth "$out/constant" "$words" "$out/constant/drive.csv" || return 1
    id_measure "$out/constant/drive.csv" "$out/constant/truth.run" "$out/constant/meas.csv" || return 1
    echo "rubicon.constant.sinkage $(id_run "$out/constant" sinkage "$out/constant/meas.csv")"
    grep -q 'is low: the stored slips spread over 0.000' "$out/constant/sinkage.err" && echo "rubicon.constant.says_why yes"
    return 0
}

if [ "${1:-}" = --values ]; then
    [ -n "${2:-}" ] || { echo "usage: bench-identify.sh --values DIR" >&2; exit 2; }
    id_values "$2"
    exit $?
fi

# ---------------------------------------------------------- make bench ---
step "online soil identification"
# shellcheck disable=SC2154 # $work is bench.sh's
idw="$work/identify"
rm -rf "$idw"
id_values "$idw" >"$idw.values" || { echo "bench: the identification runs failed" >&2; exit 1; }
iv() { awk -v k="$1" -v n="${2:-2}" '$1 == k { print $n; exit }' "$idw.values"; }
say "## Online soil identification (core/tire_soil_id.h)"
say ""
say "tools/bench/bench-identify.sh (docs/identification.md): each soil, none a preset, under the true tyre"
say "(\`tire-sim run --model truth\`, double, 0.05 ms) for 12 s at 2 m/s: slips 0.05 to 0.45 in steps of 2/3 s"
say "at 3 kN, then back at 5 kN. Its soil torque and ring sinkage at each 10 ms row are the measured"
say "scenario's \`drive_torque_Nm\` and \`sinkage_m\`; \`tire-sim identify\` (float core, one sample and one step"
say "each 10 ms) starts from LETE sand. The identified soil and every preset then predict drawbar pull and"
say "torque at 4 kN and slips 0.1 .. 0.4 (\`tire-sim sweep\`) against the true tyre's. Score: the largest"
say "error over 10 % of the true value or 30 N / 10 N m (target: at most 1, and at most half the best"
say "preset's); largest pull N / torque N m error; the identifier's confidence. Reproduce:"
say "\`BUILD=build bash tools/bench/bench-identify.sh --values DIR\`."
say ""
# id_times: how many times the best preset's score the identified one is (more than 100: "> 100")
id_times() { awk -v a="$1" -v b="$2" 'BEGIN { if (b * 100 < a) print "> 100"; else printf "%.1f", a / b }'; }
say "| soil | torque and sinkage: score (pull N / torque N m), confidence | torque alone: score (pull N / torque N m), confidence | best preset: score (pull N / torque N m) | best preset's score over the identified: with sinkage / torque alone |"
say "|---|---|---|---|---|"
for entry in "${ID_SOILS[@]}"; do
    IFS='|' read -r name _ what <<<"$entry"
    s=$(iv "$name.sinkage")
    t=$(iv "$name.torque")
    b=$(iv "$name.preset")
    say "| $what | $s ($(iv "$name.sinkage" 3) / $(iv "$name.sinkage" 4)), $(iv "$name.sinkage" 5) | $t ($(iv "$name.torque" 3) / $(iv "$name.torque" 4)), $(iv "$name.torque" 5) | $(iv "$name.preset" 5): $b ($(iv "$name.preset" 3) / $(iv "$name.preset" 4)) | $(id_times "$b" "$s") / $(id_times "$b" "$t") |"
done
say ""
say "Rubicon sandy loam again, one thing changed at a time:"
say ""
say "| run | score | pull N / torque N m | confidence | status |"
say "|---|---|---|---|---|"
for k in "noise.sinkage:2 % noise on each torque and sinkage sample (one seed)" "noise.torque:the same, torque alone" \
    "from_clay_loam.sinkage:clay loam as the initial guess" \
    "from_dry_sand.sinkage:dry sand as the initial guess (its c1 0.18 against the truth's 0.43)" \
    "after_3s.sinkage:the first 3 s only (3 kN, slips 0.05 .. 0.2)" "after_6s.sinkage:the first 6 s only (3 kN alone)" \
    "after_9s.sinkage:the first 9 s" "constant.sinkage:slip 0.2 throughout, loads 3 and 5 kN"; do
    key=rubicon.${k%%:*}
    say "| ${k#*:} | $(iv "$key") | $(iv "$key" 3) / $(iv "$key" 4) | $(iv "$key" 5) | $(iv "$key" 6) |"
done
say ""
say "Under the constant slip the estimate stays the initial guess and \`tire-sim identify\` says why on stderr"
say "($(iv rubicon.constant.says_why | sed 's/yes/checked/')): the score is LETE's."
say ""

# The identifier's cost on the Cortex-M4F: its own image, built here from
# the core and the bare-metal port's start-up and clock.
step "online soil identification on the emulated Cortex-M4F"
cat >"$idw/bench_identify.c" <<'EOF'
/* SPDX-License-Identifier: MIT */
/* The identifier's calls on the emulated Cortex-M4F, in instructions
 * (tools/bench/bench-identify.sh writes and builds this). */
#include <stdio.h>

#include "bench_clock.h"
#include "tire_soil_id.h"

static tire_soil_identifier_t id;

int main(void)
{
    const double ipc = (double)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS / (double)bench_clock_start();
    tire_soil_id_config_t c;
    tire_soil_id_config_default(&c);
    c.settle_s = TIRE_R(0.0);
    tire_soil_t truth = c.initial; /* Rubicon sandy loam, as the bench's first soil */
    truth.exponent_n = TIRE_R(0.66);
    truth.k_c = TIRE_R(6.9e3);
    truth.k_phi = TIRE_R(752e3);
    truth.cohesion_pa = TIRE_R(3.7e3);
    truth.friction_rad = TIRE_R(0.5201081);
    truth.shear_modulus_m = TIRE_R(0.025);
    const tire_real_t weight = (c.wheel.rim_mass_kg + c.wheel.ring_mass_kg) * TIRE_R(9.80665);
    tire_soil_id_sample_t samples[18];
    for (unsigned k = 0; k < 18U; k++) {
        tire_output_t o;
        const tire_real_t w = (k < 9U) ? TIRE_R(3000.0) : TIRE_R(5000.0);
        const tire_real_t s = TIRE_R(0.05) * (tire_real_t)((k % 9U) + 1U);
        (void)tire_rigid_equilibrium(&c.wheel, &truth, w + weight, s, &o);
        samples[k].torque_nm = o.wheel_torque_nm;
        samples[k].slip = s;
        samples[k].load_n = w;
        samples[k].sinkage_m = o.sinkage_m;
    }
    uint64_t t0 = bench_clock_counts();
    for (unsigned k = 0; k < 20U; k++) {
        (void)tire_soil_id_init(&id, &c);
    }
    const double init = (double)(bench_clock_counts() - t0) * ipc / 20.0;
    t0 = bench_clock_counts();
    for (unsigned k = 0; k < 360U; k++) {
        (void)tire_soil_id_add_sample(&id, &samples[k % 18U]);
    }
    const double add = (double)(bench_clock_counts() - t0) * ipc / 360.0;
    double sum = 0.0, worst = 0.0, end_sum = 0.0;
    unsigned ends = 0U, calls = 0U, converged_at = 0U;
    tire_soil_id_estimate_t e;
    for (unsigned k = 0; k < 18U * 40U; k++) {
        t0 = bench_clock_counts();
        const int8_t rc = tire_soil_id_step(&id);
        const double n = (double)(bench_clock_counts() - t0) * ipc;
        sum += n;
        calls++;
        worst = (n > worst) ? n : worst;
        if (rc == TIRE_SOIL_ID_SWEEP_DONE) {
            end_sum += n;
            ends++;
            (void)tire_soil_id_get(&id, &e);
            if ((converged_at == 0U) && ((e.status & TIRE_SOIL_ID_STATUS_CONVERGED) != 0U)) {
                converged_at = ends;
            }
        }
    }
    t0 = bench_clock_counts();
    for (unsigned k = 0; k < 200U; k++) {
        (void)tire_soil_id_get(&id, &e);
    }
    const double get = (double)(bench_clock_counts() - t0) * ipc / 200.0;
    printf("bench-identify: init %.0f, add_sample %.0f, get %.0f\n", init, add, get);
    printf("bench-identify: step mean %.0f, worst %.0f, sweep-ending call mean %.0f, calls %u, sweeps %u\n",
           sum / (double)calls, worst, end_sum / (double)ends, calls, ends);
    printf("bench-identify: first converged sweep %u, accepted steps %u, confidence %.3f\n", converged_at,
           (unsigned)e.iterations, (double)e.confidence);
    double err_pull = 0.0, err_torque = 0.0;
    for (unsigned k = 0; k <= 6U; k++) {
        tire_output_t a, b;
        const tire_real_t s = TIRE_R(0.1) + (TIRE_R(0.05) * (tire_real_t)k);
        (void)tire_rigid_equilibrium(&c.wheel, &truth, TIRE_R(4000.0) + weight, s, &a);
        (void)tire_rigid_equilibrium(&c.wheel, &e.soil, TIRE_R(4000.0) + weight, s, &b);
        const double dp = (double)(b.drawbar_pull_n - a.drawbar_pull_n);
        const double dq = (double)(b.wheel_torque_nm - a.wheel_torque_nm);
        err_pull = (dp * dp > err_pull * err_pull) ? ((dp < 0.0) ? -dp : dp) : err_pull;
        err_torque = (dq * dq > err_torque * err_torque) ? ((dq < 0.0) ? -dq : dq) : err_torque;
    }
    printf("bench-identify: prediction error at 4 kN: pull %.2f N, torque %.2f N m\n", err_pull, err_torque);
    printf("bench-identify: state %u B\n", (unsigned)sizeof id);
    return 0;
}
EOF
id_image="$idw/bench-identify-m4.elf"
# shellcheck disable=SC2046 # the core's sources, one word each
arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -std=c99 -O2 -g -ffunction-sections \
    -fdata-sections -Icore -Iport/bare-metal "$idw/bench_identify.c" $(ls core/*/*.c) port/bare-metal/bench_clock.c \
    port/bare-metal/startup.c -T port/bare-metal/mps2_an386.ld --specs=rdimon.specs -Wl,--gc-sections -lm -o "$id_image" ||
    { echo "bench: the identification image did not build" >&2; exit 1; }
timeout 900 qemu-system-arm -M mps2-an386 -nographic -icount shift=0 -semihosting-config enable=on,target=native \
    -kernel "$id_image" >"$idw/m4.txt" 2>&1 || true
idm() { sed -n "s/^bench-identify: $1 //p" "$idw/m4.txt" | head -1 | tr -c '0-9.\n' ' ' | awk -v n="$2" '{ print $n }'; }
id_flash=$(arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -std=c99 -O2 -ffunction-sections \
    -Icore -c core/soil/tire_soil_id.c -o "$idw/tire_soil_id.o" && arm-none-eabi-size "$idw/tire_soil_id.o" | awk 'NR == 2 { print $1 + $2 }') || true
step_mean=$(sed -n 's/^bench-identify: step mean \([0-9]*\),.*/\1/p' "$idw/m4.txt")
step_worst=$(sed -n 's/^bench-identify: step mean [0-9]*, worst \([0-9]*\),.*/\1/p' "$idw/m4.txt")
say "### Its cost on the Cortex-M4F (QEMU -icount, instructions)"
say ""
say "The identifier in its own image (written and built by bench-identify.sh from the core, the bare-metal"
say "port's start-up and clock; float core, -O2), Table 1 wheel, LETE as the initial guess, on the 18"
say "steady states of Rubicon sandy loam at 3 and 5 kN and slips 0.05 .. 0.45 (the core's own equilibrium):"
say "init, add_sample (a sample merged into its slot) and get each over many calls; every step call of 40"
say "sweeps timed alone. A step call evaluates one slot: a rigid-wheel equilibrium and six quadratures at"
say "the point under test, and the equilibrium again at the estimate while a step is under test; the call"
say "that ends a sweep adds the 5 x 5 solves. Load: one step per wheel every 10 ms (the bus's input"
say "cycle, as tire-sim identify runs it), 4 wheels, 168 MHz at an assumed 1.25 cycles per instruction."
say ""
say "| call | instructions |"
say "|---|---|"
say "| tire_soil_id_init | $(idm "init" 1) |"
say "| tire_soil_id_add_sample | $(idm "init" 2) |"
say "| tire_soil_id_get | $(idm "init" 3) |"
say "| tire_soil_id_step, mean over every call | $step_mean |"
say "| tire_soil_id_step, worst call | $step_worst |"
say "| tire_soil_id_step, the calls that end a sweep (mean) | $(sed -n 's/.*sweep-ending call mean \([0-9]*\),.*/\1/p' "$idw/m4.txt") |"
say ""
say "One step per wheel each 10 ms: $(awk -v m="$step_mean" 'BEGIN { printf "%.0f", m / 10 }') instructions per wheel per ms on average,"
say "$(awk -v m="$step_mean" 'BEGIN { printf "%.1f", 4 * m / 10 * 1000 * 1.25 / 168e6 * 100 }') % of the CPU for 4 wheels; the worst call"
say "takes $(awk -v m="$step_worst" 'BEGIN { printf "%.2f", m * 1.25 / 168e6 * 1e3 }') ms at 168 MHz. State: $(idm "state" 1) B a wheel (tire_soil_identifier_t);"
say "flash: ${id_flash:-?} B (core/soil/tire_soil_id.c, text + data), the equilibrium and quadrature it calls being the tick's."
say "On the target: $(sed -n 's/^bench-identify: first converged sweep \([0-9]*\), accepted steps \([0-9]*\), confidence \([0-9.]*\)/first converged sweep \1, \2 accepted steps, confidence \3/p' "$idw/m4.txt");"
say "$(sed -n 's/^bench-identify: prediction error at 4 kN: /prediction error at 4 kN, slips 0.1 .. 0.4: /p' "$idw/m4.txt")."
say ""
