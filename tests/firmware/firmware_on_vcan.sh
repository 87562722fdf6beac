#!/usr/bin/env bash
# firmware_on_vcan.sh BINARY_DIR SOURCE_DIR INTERFACE DDS_DOMAIN
#
# ep-firmware on real SocketCAN (run it through hil/can_environment.sh, which gives it a
# vcan natively or in the VM): the firmware's checks beyond what the HIL scenarios
# check. Needs the weights ctest's hil.export_weights made in BINARY_DIR/hil-runs/weights.
#   1. no motor answers: ARMING sends one well-formed "enter motor mode" frame to every motor
#      each tick for the arming timeout, then SAFE with cause arming_timeout: one zero-torque
#      frame and three "exit motor mode" frames per motor; `ep telemetry` receives it all
#   2. the bus goes down while it runs: SAFE with cause bus_error, reported over DDS
#   3. real time against the plant: the firmware on its own timer arms, runs and stays in RUN
#   4. SIGTERM: SAFE with cause stop_requested, exit status 0
# The frame rate is printed, not asserted: wall-clock timing on a shared machine (and under
# qemu's TCG) is a measurement (tests/benchmarks/firmware_loop_jitter.cpp), not a pass/fail.
set -euo pipefail
bin=$1 src=$2 iface=$3 domain=$4
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
weights=$bin/hil-runs/weights/controller.epw
[ -f "$weights" ] || { echo "FAIL: $weights is missing (ctest runs hil.export_weights first)"; exit 1; }
fail() { echo "FAIL: $*"; for log in "$work"/*.log; do echo "--- $log"; tail -20 "$log"; done; exit 1; }
ok() { echo "ok   $*"; }

# 1. Arming with nobody answering.
candump -L "$iface" > "$work/arming.dump" 2>/dev/null & dump=$!
"$bin/bin/ep" telemetry --domain "$domain" --count 250 --timeout 120 --csv "$work/arming.csv" \
  2> "$work/telemetry.log" & telemetry=$!
sleep 1
set +e
"$bin/bin/ep-firmware" --weights "$weights" --can "$iface" --dds-domain "$domain" --priority 0 \
  --max-ticks 250 2> "$work/arming.log"
status=$?
wait $telemetry; telemetry_status=$?
set -e
kill $dump; wait $dump 2>/dev/null || true
[ $status -eq 3 ] || fail "arming: ep-firmware exited $status, expected 3 (stopped after a fault)"
grep -q "stopped in SAFE (cause arming_timeout)" "$work/arming.log" || fail "arming: no arming_timeout"
for id in 001 002 003 004 005 006; do
  enter=$(grep -c " $id#FFFFFFFFFFFFFFFC\$" "$work/arming.dump" || true)
  zero=$(grep -c " $id#8000800000000800\$" "$work/arming.dump" || true)
  exit_frames=$(grep -c " $id#FFFFFFFFFFFFFFFD\$" "$work/arming.dump" || true)
  total=$(grep -c " $id#" "$work/arming.dump" || true)
  [ "$enter" -eq 200 ] && [ "$zero" -eq 1 ] && [ "$exit_frames" -eq 3 ] && [ "$total" -eq 204 ] ||
    fail "arming: motor $id got $enter enter, $zero zero-torque, $exit_frames exit frames of $total (expected 200, 1, 3 of 204)"
done
rate=$(grep " 001#FFFFFFFFFFFFFFFC\$" "$work/arming.dump" |
       awk -F'[()]' 'NR == 1 { first = $2 } { last = $2; n++ } END { printf "%.1f", (n - 1) / (last - first) }')
ok "arming: 200 enter-motor-mode frames to each motor (one per tick, measured $rate Hz at a configured 200 Hz), then SAFE arming_timeout with zero torque and exit frames"
[ $telemetry_status -eq 0 ] || fail "ep telemetry exited $telemetry_status (fewer than 250 samples?)"
grep -q ",ARMING,none," "$work/arming.csv" || fail "telemetry: no ARMING sample"
grep -q ",SAFE,arming_timeout," "$work/arming.csv" || fail "telemetry: no SAFE arming_timeout sample"
ok "ep telemetry: $(($(wc -l < "$work/arming.csv") - 1)) samples, ARMING then SAFE arming_timeout"

# 2. The bus goes down under the running firmware.
"$bin/bin/ep" telemetry --domain "$domain" --count 1000000 --timeout 30 --csv "$work/down.csv" \
  2> "$work/telemetry-down.log" & telemetry=$!
sleep 1
"$bin/bin/ep-firmware" --weights "$weights" --can "$iface" --dds-domain "$domain" --priority 0 \
  2> "$work/down.log" & firmware=$!
sleep 1
ip link set "$iface" down
sleep 1
ip link set "$iface" up
kill -TERM $firmware
set +e
wait $firmware; status=$?
kill -INT $telemetry; wait $telemetry
set -e
grep -q "stopped in SAFE (cause bus_error)" "$work/down.log" || fail "bus down: no bus_error"
[ $status -eq 3 ] || fail "bus down: ep-firmware exited $status, expected 3"
grep -q ",SAFE,bus_error," "$work/down.csv" || fail "telemetry: no SAFE bus_error sample"
ok "bus down: SAFE bus_error, reported over DDS"

# 3 and 4. Real time against the plant; the harness stops the firmware with SIGTERM. Without
# DDS: under qemu's TCG the telemetry traffic alone would slow the plant below real time.
"$bin/bin/ep-hil" --design "$src/models/designs/trained_single_neuron.json" --weights "$weights" \
  --can "$iface" --scenario "$src/hil/scenarios/realtime.json" --realtime --no-dds \
  --out "$work/realtime" --json > "$work/realtime.json" \
  || fail "realtime run: $(cat "$work/realtime.json")"
jq -e '.passed and .seeds[0].firmware_exit_status == 0 and .seeds[0].final_state == "RUN"' \
  "$work/realtime.json" > /dev/null || fail "realtime run: $(cat "$work/realtime.json")"
grep -q "stopped in SAFE (cause stop_requested)" "$work/realtime/seed-1000-firmware.log" \
  || fail "SIGTERM: not stopped through SAFE"
ok "real time: RUN for $(jq '.seeds[0].control_steps' "$work/realtime.json") steps (commands measured at $(jq '.seeds[0].command_rate_hz | floor' "$work/realtime.json") Hz, plant at $(jq '.seeds[0].real_time_factor * 100 | floor' "$work/realtime.json")% of real time), walked $(jq '.distance_m * 1000 | floor / 1000' "$work/realtime.json") m; SIGTERM: SAFE stop_requested, exit 0"
