#!/usr/bin/env bash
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
"$GNUPLOT" -e "data='$data'; soils='$soils'" tools/figures.gp
echo "figures: docs/figures/load_sweep.png docs/figures/sinkage.png docs/figures/slip_sweep.png"
