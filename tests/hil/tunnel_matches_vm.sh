#!/usr/bin/env bash
# tests/hil/tunnel_matches_vm.sh BUILD_DIR SOURCE_DIR
#
# The tunnel changes where the plant runs, not what happens on the bus: the same design,
# scenario and seed through the tunnel (EP_CAN_ENVIRONMENT=tunnel: the plant here, the firmware
# in the VM) and as before (a native vcan where the kernel has one, else everything in the VM)
# give the same recordings, byte for byte (the plant's and the second node's, lockstep times
# included), and the same ticks, frames, SAFE cause and latency in report.json; the same
# distances, to the bit when both ran the plant on this CPU (a native vcan), and to 1e-12 of
# their size when the run of before had the plant in the VM: MuJoCo's results depend in their
# last bits on the CPU model it runs on (ep eval on qemu64 and on this host differ alike), while
# the firmware's commands do not. A walk, and a second node whose frames the firmware refuses.
set -euo pipefail
build=${1:?usage: tunnel_matches_vm.sh BUILD_DIR SOURCE_DIR}
source_dir=${2:?usage: tunnel_matches_vm.sh BUILD_DIR SOURCE_DIR}
work=$build/hil-runs/tunnel_matches_vm
rm -rf "$work"
mkdir -p "$work"
cat > "$work/walk.json" <<'JSON'
{"format": "ep-hil-scenario", "version": 1, "name": "walk",
 "description": "800 steps of the nominal walk from one posture.",
 "control_steps": 800, "seeds": [1001],
 "expect": {"safe_cause": null, "min_distance_ratio": 0.9}}
JSON
# What must agree exactly: every count and state (not wall times or rates).
facts() {
  grep -E '"(ticks|control_steps|frames_sent|frames_received|frames_lost|foreign_frames|wait_timeouts|max_command_nm|safe_cause|final_state|safe_latency_ticks|detectable_tick|ticks_matching|passed)"' "$1"
}
distances() { grep -E '"(distance_m|host_distance_m)"' "$1" | sed 's/[^0-9.e-]//g'; }
# The distances, pair by pair: exact, or within 1e-12 of their size (argument 3: "exact").
same_distances() {
  paste <(distances "$1") <(distances "$2") | awk -v exact="$3" '
    { d = $1 - $2; if (d < 0) d = -d; s = $1 < 0 ? -$1 : $1; if (s < 1) s = 1
      if ((exact == "exact" && $1 != $2) || d > 1e-12 * s) { print "distance " $1 " against " $2; bad = 1 } }
    END { exit bad }'
}
status=0
for scenario in "$work/walk.json" "$source_dir/hil/scenarios/spoofed_feedback.json"; do
  name=$(basename "$scenario" .json)
  for path in tunnel before; do
    # before: no tunnel (a native vcan where there is one, else the whole run in the VM)
    tunnel=(--tunnel "$build/bin/ep-hil-guest")
    environment=tunnel
    [ $path = before ] && { tunnel=(); environment=auto; }
    EP_CAN_ENVIRONMENT=$environment "$source_dir/hil/can_environment.sh" --share "$source_dir" \
      --share "$build" --vcan 4 ${tunnel[@]+"${tunnel[@]}"} -- \
      "$build/bin/ep-hil" --design "$source_dir/models/designs/trained_single_neuron.json" \
      --weights "$build/hil-runs/weights/controller.epw" --can vcan3 --scenario "$scenario" \
      --firmware "$build/bin/ep-firmware" --dds-domain 48 --out "$work/$name-$path" \
      > "$work/$name-$path.out" 2>&1 || { echo "$name ($path) did not pass:"; cat "$work/$name-$path.out"; status=1; }
  done
  compared=0
  for log in "$work/$name-tunnel"/seed-*.log; do
    case $log in *-firmware.log) continue ;; esac
    compared=$((compared + 1))
    other=$work/$name-before/$(basename "$log")
    if ! cmp -s "$log" "$other"; then
      echo "$name: $(basename "$log") differs between the tunnel and before"; status=1
    fi
  done
  [ $compared -gt 0 ] || { echo "$name: no recording to compare"; status=1; }
  if ! diff <(facts "$work/$name-tunnel/report.json") <(facts "$work/$name-before/report.json"); then
    echo "$name: report.json differs (< tunnel, > before)"; status=1
  fi
  precision=within
  grep -q "can_environment: native" "$work/$name-before.out" && precision=exact
  if ! same_distances "$work/$name-tunnel/report.json" "$work/$name-before/report.json" $precision; then
    echo "$name: the distances differ ($precision)"; status=1
  fi
  echo "$name: $compared recordings compared"
done
[ $status = 0 ] && echo "PASSED: the tunnel's runs are the runs of before, bit for bit"
exit $status
