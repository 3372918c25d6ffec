#!/usr/bin/env bash
# Hardware-in-the-loop checks of tirenode on vcan0 (run by tests/hil/run.sh,
# inside User-Mode Linux where the host kernel has no CAN). can-utils are the
# independent peers: candump captures, cansend injects, cangen floods.
#
# Phases (their boundaries are marked on the capture's clock):
#   tireplay plays tools/scenarios/field_pass.csv (4 wheels, 6 s); meanwhile
#   cansend injects a bad CRC, a short frame, an unknown PGN, command counters
#   inputs stop: outputs must turn "not available" within 3 cycles
#   tireplay plays a steady scenario (3 s): outputs recover; during it
#   cangen floods the bus with unknown proprietary-B frames (1.5 s)
#   ip link set vcan0 down, then up; tireplay again (1.5 s): outputs resume
#   SIGTERM: clean exit with a summary line
set -u
BUILD=${BUILD:-build}
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
result() { # name, status
    if [ "$2" -eq 0 ]; then passed=$((passed + 1)); echo "ok   hil: $1"; else failed=$((failed + 1)); echo "FAIL hil: $1"; fi
}
for tool in candump cansend cangen ip; do
    command -v $tool >/dev/null || { echo "FAIL hil: $tool missing: install the Debian packages can-utils iproute2"; echo "0 passed, 1 failed"; exit 1; }
done
enc() { "$BUILD/tire-candecode" --encode "$@"; }

# steady input scenario: every wheel at 1.5 m/s, slip 0.15, 3 kN, 150 kPa
steady() { # duration_s file
    awk -v d="$1" 'BEGIN { print "t_s,wheel,ground_speed_mps,wheel_speed_radps,load_N,pressure_kPa,drive_torque_Nm";
        for (k = 0; k * 0.01 <= d; k++) for (w = 0; w < 4; w++)
            printf "%.2f,%d,1.5,%.5f,3000,150,\n", k * 0.01, w, 1.5 / (0.85 * 0.35785) }' >"$2"
}
steady 3.0 "$tmp/steady3.csv"
steady 1.5 "$tmp/steady15.csv"

mark() { echo "$1 $(date +%s.%N)" >>"$tmp/marks"; }  # phase boundaries, same clock as candump -t A
at() { awk -v k="$1" '$1 == k { print $2 }' "$tmp/marks"; }
# Capture the node's and the player's PGNs only (0xFF10-0xFF4F): not the flood's 0xFF50.
candump -L -t A vcan0,18FF1000:00FFF000,18FF2000:00FFF000,18FF3000:00FFF000,18FF4000:00FFF000 >"$tmp/bus.log" 2>/dev/null &
dump=$!
sleep 0.2
"$BUILD/tirenode" --iface vcan0 --model lssvm 2>"$tmp/node.err" &
node=$!
sleep 0.3
t0=$(date +%s.%N)
"$BUILD/tireplay" --scenario tools/scenarios/field_pass.csv 2>"$tmp/play1.err" &
play=$!
sleep 0.9
# (3) bad frames: a corrupted CRC, a 7-byte frame, an unknown PGN, command counters 9, 9 (repeated), 14 (jump)
good=$(enc TireWheelState 0 3 3.0 1.0 3000)
cansend vcan0 "${good%#*}#00${good#*#??}"            # CRC byte zeroed
cansend vcan0 "${good%#*}#$(echo "${good#*#}" | cut -c1-14)" # DLC 7
cansend vcan0 "18FF5027#0102030405060708"              # proprietary B, not ours
cansend vcan0 "$(enc TireCommand 0 9 na na)"
cansend vcan0 "$(enc TireCommand 0 9 na na)"
cansend vcan0 "$(enc TireCommand 0 14 na na)"
wait $play
mark play1_end
sleep 0.7
mark play2_start
"$BUILD/tireplay" --scenario "$tmp/steady3.csv" 2>"$tmp/play2.err" &
play=$!
sleep 0.5
mark flood_start
cangen vcan0 -g 0.5 -e -I 18FF50AA -L 8 -D i -n 3000 2>/dev/null & # ~2000 frames/s: a saturated 250 kbit/s bus
flood=$!
sleep 1.5
mark flood_end
kill $flood 2>/dev/null
wait $flood 2>/dev/null
wait $play
mark play2_end
sleep 0.3
ip link set vcan0 down   # candump ends here ("network is down"): a second capture follows
sleep 0.5
ip link set vcan0 up
mark link_up
wait $dump 2>/dev/null
candump -L -t A vcan0,18FF1000:00FFF000,18FF2000:00FFF000,18FF3000:00FFF000,18FF4000:00FFF000 >"$tmp/bus2.log" 2>/dev/null &
dump=$!
sleep 0.2
mark play3_start
"$BUILD/tireplay" --scenario "$tmp/steady15.csv" 2>"$tmp/play3.err"
mark play3_end
sleep 0.3
kill -TERM $node
wait $node
node_rc=$?
sleep 0.2
kill $dump 2>/dev/null
wait $dump 2>/dev/null

cat "$tmp/bus.log" "$tmp/bus2.log" | "$BUILD/tire-candecode" >"$tmp/bus.csv"
summary=$(grep 'tirenode: exit' "$tmp/node.err" || true)
echo "  $summary"
stat_of() { echo "$summary" | grep -oE "[0-9]+ $1" | grep -oE '^[0-9]+'; }

# Scenario time: the first TireWheelState frame on the bus is the player's t = 0.
T0=$(awk -F, '$2 == "TireWheelState" && $3 == 0 { print $1; exit }' "$tmp/bus.csv")
"$BUILD/tire-sim" run --scenario tools/scenarios/field_pass.csv --model lssvm >"$tmp/sim.csv"

# (1) agreement with tire-sim at the steady phases of the field scenario:
# the node's outputs averaged over +-50 ms around t, against the simulator at t
agree() {
    local ok=0
    for t in 1.8 3.8 5.8; do
        for w in 0 1 2 3; do
            node_v=$(awk -F, -v T0="$T0" -v t="$t" -v w="$w" '$2 == "TireForces" && $3 == w && $4 == "ok" && $7 != "na" {
                s = $1 - T0; if (s > t - 0.05 && s < t + 0.05) { n++; dp += $7; fz += $8; tq += $9 } }
                END { if (n) printf "%.1f %.1f %.1f", dp / n, fz / n, tq / n }' "$tmp/bus.csv")
            sim_v=$(awk -F, -v t="$t" -v w="$w" '$1 + 0 == t + 0 && $2 == w { printf "%.1f %.1f %.1f", $3, $4, $5 }' "$tmp/sim.csv")
            if ! awk -v a="$node_v" -v b="$sim_v" 'BEGIN { split(a, x, " "); split(b, y, " ");
                    if (length(x) < 3 || length(y) < 3) exit 1;
                    for (i = 1; i <= 3; i++) { d = x[i] - y[i]; if (d < 0) d = -d; tol = 0.02 * (y[i] < 0 ? -y[i] : y[i]) + 5;
                        if (d > tol) exit 1 } }'; then
                echo "  t=$t wheel $w: node [$node_v] vs tire-sim [$sim_v]"
                ok=1
            fi
        done
    done
    return $ok
}
agree
result "node outputs agree with tire-sim run on the same scenario (2 % + 5 N, 3 phases x 4 wheels)" $?

# (2) stale: after the last input frame of the first run, outputs turn "na" within 3 input cycles + 1 output cycle
last_in=$(awk -F, -v E="$(at play1_end)" '$2 ~ /^TireWheelState/ && $1 < E + 0.1 { t = $1 } END { print t }' "$tmp/bus.csv")
first_na=$(awk -F, -v L="$last_in" '$2 == "TireForces" && $3 == 0 && $1 > L && $7 == "na" { print $1; exit }' "$tmp/bus.csv")
stale_ok=$(awk -v a="$last_in" -v b="$first_na" 'BEGIN { exit !(b != "" && b - a <= 0.045) }' && echo 0 || echo 1)
echo "  last input $last_in, first not-available output $first_na"
result "inputs stop: outputs not available within 3 cycles, status bit stale set" "$stale_ok"
status_stale=$(awk -F, -v L="$last_in" '$2 == "TireResistance" && $3 == 0 && $1 > L + 0.05 && $1 < L + 0.5 { print $10; exit }' "$tmp/bus.csv")
[ -n "$status_stale" ] && [ $((status_stale & 1)) -eq 1 ]
result "stale outputs carry status bit 0 (input stale)" $?
recover=$(awk -F, -v A="$(at play2_start)" -v B="$(at flood_start)" '$2 == "TireForces" && $3 == 0 && $1 > A + 0.1 && $1 < B && $7 != "na" { n++ } END { print n + 0 }' "$tmp/bus.csv")
[ "$recover" -gt 25 ]
result "inputs return: outputs valid again ($recover valid frames of wheel 0 in the 0.4 s before the flood)" $?

# (3) rejected frames counted, outputs undisturbed (check 1 covers the same window)
[ "$(stat_of 'bad CRC')" -ge 1 ] && [ "$(stat_of 'bad length')" -ge 1 ] && [ "$(stat_of 'bad counter')" -ge 2 ] &&
    [ "$(stat_of 'unknown id')" -ge 1 ]
result "bad CRC, short frame, repeated and jumping counters, unknown PGN rejected and counted" $?

# (4) flood: the output cycle holds (10 ms), judged over the flood window, misses reported
read -r in_flood span <<<"$(awk -F, -v A="$(at flood_start)" -v B="$(at flood_end)" '$2 == "TireForces" && $3 == 0 && $1 > A && $1 < B { n++ } END { printf "%d %.3f", n, B - A }' "$tmp/bus.csv")"
echo "  during the flood: $in_flood TireForces0 frames in $span s (10 ms cycle: $(awk -v s="$span" 'BEGIN { printf "%d", s / 0.01 }')), unknown frames counted $(stat_of 'unknown id'), deadline misses $(stat_of 'deadline misses')"
awk -v n="$in_flood" -v s="$span" 'BEGIN { exit !(n >= 0.8 * s / 0.01) }' && [ "$(stat_of 'unknown id')" -ge 500 ]
result "a cangen flood does not stop the tick: output cycle kept within 20 %" $?

# (5) interface down and up: outputs resume
after_up=$(awk -F, -v A="$(at play3_start)" -v B="$(at play3_end)" '$2 == "TireForces" && $3 == 0 && $1 > A + 0.1 && $1 < B && $7 != "na" { n++ } END { print n + 0 }' "$tmp/bus.csv")
[ "$after_up" -gt 50 ]
result "vcan0 down and up: the node recovers without restart ($after_up valid frames of wheel 0 after)" $?

# (6) SIGTERM
[ "$node_rc" -eq 0 ] && echo "$summary" | grep -q 'exit on Terminated'
result "SIGTERM: exit status 0 with a summary line" $?

# E2E on the node's own frames: every one passes the CRC; counter gaps only where frames were dropped
bad_crc=$(awk -F, '$2 ~ /^Tire(Forces|Resistance|NodeStatus)/ && $4 == "bad_crc" { n++ } END { print n + 0 }' "$tmp/bus.csv")
jumps=$(awk -F, '$2 ~ /^Tire(Forces|Resistance|NodeStatus)/ && $4 == "counter_jump" { n++ } END { print n + 0 }' "$tmp/bus.csv")
echo "  node frames: $bad_crc bad CRC, $jumps counter jumps, $(stat_of 'dropped') transmit drops counted by the node"
[ "$bad_crc" -eq 0 ] && [ "$jumps" -le "$(stat_of 'dropped')" ]
result "every node frame passes the CRC; counter jumps only at counted transmit drops" $?
for f in play1 play2 play3; do sed "s/^/  $f: /" "$tmp/$f.err"; done

# bad options and environments of the node: a message and a non-zero exit each
bad_opts() {
    "$BUILD/tirenode" --bogus 2>"$tmp/e1"; [ $? -eq 2 ] && grep -q "unknown option '--bogus'" "$tmp/e1" || return 1
    "$BUILD/tirenode" --tick-ms 50 2>"$tmp/e2"; [ $? -eq 2 ] && grep -q 'not a whole number in 1 .. 10' "$tmp/e2" || return 1
    "$BUILD/tirenode" --iface nosuch0 2>"$tmp/e3"; [ $? -eq 1 ] && grep -q "no interface 'nosuch0'" "$tmp/e3" || return 1
    "$BUILD/tirenode" --help | grep -q 'usage: tirenode' || return 1
    if command -v setpriv >/dev/null; then # --rt without the capabilities
        setpriv --reuid=65534 --regid=65534 --clear-groups "$BUILD/tirenode" --rt --duration-s 0.1 2>"$tmp/e4"
        [ $? -eq 1 ] && grep -q -- '--rt: SCHED_FIFO not permitted' "$tmp/e4" || return 1
    fi
}
bad_opts
result "bad options, a missing interface and --rt without permission give a message and an exit status" $?

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
