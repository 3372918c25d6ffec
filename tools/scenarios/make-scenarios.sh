#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Writes the bus-like transient scenarios of this folder (all but field_pass.csv,
# which is written by hand): inputs as the node receives them, one frame per
# wheel every 10 ms, each value held until the next frame (zero-order hold).
#
#   bash tools/scenarios/make-scenarios.sh [DIR [FRAME_MS]]
#
# DIR defaults to tools/scenarios, FRAME_MS (the input cycle) to 10; a finer
# FRAME_MS samples the same signals more densely (make bench compares the
# input holds against 1 ms frames).
#
# The same 4-wheel vehicle in every file (0 FL, 1 FR, 2 RL, 3 RR): 2 m/s,
# front 2.5 kN at 140 kPa and slip 0.10, rear 3.5 kN at 160 kPa and slip 0.12,
# steady for the first 0.5 s. The values are the continuous signal of each
# event sampled at the frame times (the frame at t carries the signal at t).
# Deterministic: the same bytes on every run.
set -eu
dir=${1:-tools/scenarios}
frame_ms=${2:-10}
case $frame_ms in
1 | 2 | 5 | 10) ;;
*) echo "make-scenarios: FRAME_MS must be 1, 2, 5 or 10, not '$frame_ms'" >&2; exit 2 ;;
esac
mkdir -p "$dir"

# scenario NAME COMMENT AWK-BODY: AWK-BODY sets load, slip (or omega), torque
# for wheel w at time t; the frame loop, the vehicle and the format are here.
scenario() {
    local name=$1 comment=$2 body=$3 until=$4
    awk -v until_s="$until" -v comment="$comment" -v frame_ms="$frame_ms" '
        function clamp01(x) { return x < 0 ? 0 : (x > 1 ? 1 : x) }
        # a ramp of d over [t0, t0 + dt], sampled at t
        function ramp(t, t0, dt, d) { return d * clamp01((t - t0) / dt) }
        BEGIN {
            pi = 3.14159265358979; R = 0.35785; v = 2.0
            print "t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm"
            n = split(comment, lines, "|")
            for (i = 1; i <= n; i++) print "# " lines[i]
            per_s = 1000 / frame_ms
            tfmt = (frame_ms == 10) ? "%.2f" : "%.3f"
            frames = int(until_s * per_s + 0.5)
            for (k = 0; k <= frames; k++) {
                t = k / per_s
                for (w = 0; w < 4; w++) {
                    rear = (w >= 2)
                    load = rear ? 3500 : 2500; p = rear ? 160 : 140; slip = rear ? 0.12 : 0.10
                    omega = ""; torque = ""
                    '"$body"'
                    if (omega == "") omega = sprintf("%.4f", v / ((1 - slip) * R))
                    printf tfmt ",%d,%.4f,%s,%.1f,%.1f,%s\n", t, w, v, omega, load, p, torque
                }
            }
        }' >"$dir/$name.tmp"
    mv "$dir/$name.tmp" "$dir/$name"
}

scenario load_ramps.csv \
"Load ramps over 20 ms (3 frames), 4 wheels, 10 ms input cycle, 3 s:|0.5 s +2 kN on every wheel, 1.5 s back; 2.0 s pitch: front +3 kN, rear -2 kN;|2.5 s back. Written by make-scenarios.sh." \
'load += ramp(t, 0.5, 0.02, 2000) - ramp(t, 1.5, 0.02, 2000)
 d = rear ? -2000 : 3000
 load += ramp(t, 2.0, 0.02, d) - ramp(t, 2.5, 0.02, d)' 3.0

scenario slip_changes.csv \
"Slip changes over 100 ms, 4 wheels, 10 ms input cycle, 3.5 s:|0.5 s to 0.4 (rear 0.5), 1.5 s to -0.2 (braking), 2.5 s back to 0.1 (rear 0.12).|Written by make-scenarios.sh." \
's0 = slip; s1 = rear ? 0.5 : 0.4
 slip = s0 + ramp(t, 0.5, 0.1, s1 - s0) + ramp(t, 1.5, 0.1, -0.2 - s1) + ramp(t, 2.5, 0.1, s0 + 0.2)' 3.5

for f in 3 6 15 20; do
    scenario "load_osc_${f}hz.csv" \
"Load oscillation at $f Hz, +-1 kN on every wheel from 0.5 s (front and rear in|opposite phase), 4 wheels, 10 ms input cycle, 3 s. Written by make-scenarios.sh." \
'if (t >= 0.5) load += (rear ? -1000 : 1000) * sin(2 * pi * '"$f"' * (t - 0.5))' 3.0
done

scenario torque_ripple_30hz.csv \
"Drive-torque ripple at 30 Hz, 4 wheels, 10 ms input cycle, 3 s: wheel speed|measured until 0.5 s, then not available (nan): the rim spin follows the|drive torque (fallback), 0.1 m x load, with a +-30 % ripple at 30 Hz from 1.0 s.|Written by make-scenarios.sh." \
'torque = sprintf("%.1f", 0.1 * load * (1 + ((t >= 1.0) ? 0.3 * sin(2 * pi * 30 * (t - 1.0)) : 0)))
 if (t >= 0.5) omega = "nan"' 3.0

scenario low_pressure_sweep.csv \
"Slow slip sweep at low inflation pressure, 4 wheels, 10 ms input cycle, 3.5 s:|every tyre at 70 kPa; from 0.5 s the slip rises from 0.05 to 0.45 over|2.5 s, then holds. Written by make-scenarios.sh." \
'p = 70; slip = 0.05 + ramp(t, 0.5, 2.5, 0.40)' 3.5

echo "make-scenarios: load_ramps.csv slip_changes.csv load_osc_{3,6,15,20}hz.csv torque_ripple_30hz.csv low_pressure_sweep.csv in $dir" >&2
