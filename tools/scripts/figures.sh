#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make figures: the paper's figures 6-8 as rig sweeps of every soil, drawn by
# gnuplot into docs/figures/. CSVs stay in $BUILD/figures for inspection.
set -eu
BUILD=${BUILD:-build}
GNUPLOT=${GNUPLOT:-gnuplot}
SIM="$BUILD/tire-sim"
data="$BUILD/figures"
mkdir -p "$data" docs/figures
command -v "$GNUPLOT" >/dev/null || { echo "figures: gnuplot not found: install the Debian package gnuplot-nox" >&2; exit 1; }
soils="lete dry_sand sandy_loam clayey_soil clay_loam"
for soil in $soils; do
    "$SIM" sweep --soil "$soil" --load 2000:8000:500 --slip 0.2 >"$data/load_$soil.csv"
    "$SIM" sweep --soil "$soil" --load 4000 --slip -0.2:0.6:0.05 >"$data/slip_$soil.csv"
done
# The paper's comparison: baseline vs LSSVM link on LETE sand.
for model in baseline lssvm; do
    "$SIM" sweep --soil lete --model "$model" --load 2000:8000:500 --slip 0.2 >"$data/model_load_$model.csv"
    "$SIM" sweep --soil lete --model "$model" --load 4000 --slip -0.2:0.6:0.05 >"$data/model_slip_$model.csv"
done
# Where the link matters: a 3 Hz load oscillation (4 +- 1.5 kN) at 60 and 240 kPa.
R=0.35785
for p in 60 240; do
    awk -v p="$p" -v R="$R" 'BEGIN {
        print "t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm";
        for (k = 0; k <= 150; k++) { t = k * 0.01; a = (t < 0.5) ? t / 0.5 : 1;
            printf "%.2f,0,1,%.6f,%.1f,%d,\n", t, 1 / (0.8 * R), 4000 + 1500 * a * sin(2 * 3.14159265 * 3 * t), p } }' \
        >"$data/wobble_$p.scn"
    for model in baseline lssvm; do
        "$SIM" run --scenario "$data/wobble_$p.scn" --model "$model" --with-link >"$data/wobble_${model}_$p.csv"
    done
done
"$GNUPLOT" -e "data='$data'; soils='$soils'" tools/scripts/figures.gp
echo "figures: docs/figures/{load_sweep,sinkage,slip_sweep,models,transient}.png"
