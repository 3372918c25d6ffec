#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make demo: the main job without CAN hardware. Paper-style rig sweeps as
# tables, a 4-wheel field scenario stepped as the node steps it, and the figures.
set -eu
BUILD=${BUILD:-build}
SIM="$BUILD/tire-sim"
# CSV to aligned columns (awk only: no extra package)
table() { awk -F, '{ line = " "; for (i = 1; i <= NF; i++) line = line sprintf(" %-*s", (i <= 2) ? 11 : 15, $i); print line }'; }
echo "Rig sweep, LETE sand, slip 0.2, 1 m/s (paper Fig. 6-7); vertical force includes the 125.5 N wheel weight:"
"$SIM" sweep --soil lete --load 2000:8000:1000 --slip 0.2 | table
echo
echo "Rig sweep, LETE sand, 4000 N (paper Fig. 8):"
"$SIM" sweep --soil lete --load 4000 --slip -0.2:0.6:0.1 | table
echo
echo "Vehicle mode: tools/scenarios/field_pass.csv (4 wheels, implement engages at 2-3 s,"
echo "slip burst on wheel 3 at 4.0-4.5 s), stepped as the node does (its tick, refresh and step); selected ticks:"
"$SIM" run --scenario tools/scenarios/field_pass.csv |
    awk -F, 'NR == 1 || $1 == "1.000000" || $1 == "3.500000" || ($1 == "4.250000" && $2 == 3) || $1 == "6.000000"' |
    cut -d, -f1-3,5,8-10 | table
echo
bash tools/scripts/figures.sh
