#!/usr/bin/env bash
# tests/benchmarks/identification_loop_on_vcan.sh BUILD_DIR OUT_DIR INDEX [INDEX...]
#
# The identification benchmark's hidden robots (docs/identification.md) through the whole loop
# with the unmodified firmware on CAN: for robot INDEX (drawn from models/variations/default.toml
# for episode seed 9100000 + INDEX, as identification_benchmark draws it), the HIL plant puts it
# on the stand and ep-firmware --calibrate plays hil/plans/stand_plan.json, twice (the second
# time with 0.5 kg at each foot); ep identify reads those two candump recordings; ep retune
# re-tunes the shipped design to the identified robot; ep export writes its weights; and the
# firmware walks them on the same hidden robot (ep-hil, lockstep, 10 postures of 5000 steps).
# The robot passes when the HIL's mean distance is at least 90% of the host's on that robot and
# past 15 m. The bus is a vcan natively where the kernel has one, else the VM (hil/
# can_environment.sh). Resumable: each step's outputs in OUT_DIR/robot-INDEX are kept.
#
# Prints a line per robot and writes OUT_DIR/robot-INDEX/loop.json. Exit status 0 when every
# robot passed, 1 when one did not, 2 for bad usage.
set -euo pipefail
usage="usage: identification_loop_on_vcan.sh BUILD_DIR OUT_DIR INDEX [INDEX...]"
[ $# -ge 3 ] || { echo "$usage" >&2; exit 2; }
build=$(cd "$1" && pwd)
mkdir -p "$2"
out=$(cd "$2" && pwd)
shift 2
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
design=$source_dir/models/designs/trained_single_neuron.json
variations=$source_dir/models/variations/default.toml
plan=$source_dir/hil/plans/stand_plan.json
for program in ep ep-hil ep-firmware; do
  [ -x "$build/bin/$program" ] || { echo "$build/bin/$program is missing: build first" >&2; exit 2; }
done
for index in "$@"; do
  case $index in ''|*[!0-9]*) echo "INDEX must be a whole number, got '$index'" >&2; exit 2 ;; esac
done

# scenario NAME ROBOT_SEED STEPS SEEDS EXTRA: a scenario file for the hidden robot.
scenario() {
  local file=$1 name=$2 seed=$3 steps=$4 seeds=$5 extra=$6
  cat > "$file.tmp" <<EOF
{
  "format": "ep-hil-scenario",
  "version": 1,
  "name": "$name",
  "description": "Hidden robot $seed of the identification benchmark.",
  "control_steps": $steps,
  "seeds": $seeds,
  "variations": "$variations",
  "robot_seed": $seed$extra
}
EOF
  mv "$file.tmp" "$file"
}

# hil RUN_DIR SCENARIO DESIGN WEIGHTS: ep-hil against the firmware on the bus.
hil() {
  "$source_dir/hil/can_environment.sh" --share "$source_dir" --share "$build" --share "$out" -- \
    "$build/bin/ep-hil" --design "$3" --weights "$4" --can vcan0 --scenario "$2" \
    --firmware "$build/bin/ep-firmware" --out "$1" > "$1.out" 2> "$1.log"
}

all_passed=1
weights=$build/hil-runs/weights/controller.epw
if [ ! -f "$weights" ]; then
  mkdir -p "$out/shipped"
  "$build/bin/ep" export "$design" --tolerance-robots 0 --out "$out/shipped" > /dev/null
  weights=$out/shipped/controller.epw
fi
for index in "$@"; do
  seed=$((9100000 + index))
  folder=$out/robot-$index
  mkdir -p "$folder"
  started=$(date +%s)
  # 1. The two stand recordings.
  calibration=$(printf ',\n  "calibration_plan": "%s",\n  "expect": {"safe_cause": "plan_complete", "safe_within_ticks": 1}' "$plan")
  scenario "$folder/stand.scenario.json" stand "$seed" 18050 "[1000]" "$calibration"
  scenario "$folder/stand_loaded.scenario.json" stand_loaded "$seed" 18050 "[1000]" "$calibration,
  \"foot_load_kg\": 0.5"
  for name in stand stand_loaded; do
    [ -f "$folder/$name/seed-1000.log" ] && [ -f "$folder/$name/report.json" ] && continue
    rm -rf "${folder:?}/$name"
    hil "$folder/$name" "$folder/$name.scenario.json" "$design" "$weights" ||
      { echo "robot $index: the $name run failed: $folder/$name.log" >&2; exit 1; }
  done
  stand_s=$(($(date +%s) - started))
  # 2. Identify from the recordings alone.
  identify_started=$(date +%s)
  if [ ! -f "$folder/identified/identify.json" ]; then
    "$build/bin/ep" identify "$folder/stand/seed-1000.log" --design "$design" --plan "$plan" \
      --loaded "$folder/stand_loaded/seed-1000.log" --load-kg 0.5 --weights "$weights" \
      --actuators "$folder/stand/actuators.json" --out "$folder/identified" \
      > "$folder/identify.out" 2>&1 || { echo "robot $index: ep identify failed: $folder/identify.out" >&2; exit 1; }
  fi
  identify_s=$(($(date +%s) - identify_started))
  # 3. Re-tune to the identified robot and export.
  retune_started=$(date +%s)
  if [ ! -f "$folder/retuned/best_design.json" ]; then
    "$build/bin/ep" retune "$design" --variations "$folder/identified/robot.toml" \
      --out "$folder/retuned" --iterations 40 > "$folder/retune.out" 2>&1 ||
      { echo "robot $index: ep retune failed: $folder/retune.out" >&2; exit 1; }
  fi
  retune_s=$(($(date +%s) - retune_started))
  if [ ! -f "$folder/export/controller.epw" ]; then
    "$build/bin/ep" export "$folder/retuned/best_design.json" --tolerance-robots 0 \
      --out "$folder/export" > "$folder/export.out" 2>&1 ||
      { echo "robot $index: ep export failed: $folder/export.out" >&2; exit 1; }
  fi
  # 4. The firmware walks the re-tuned weights on the same hidden robot.
  scenario "$folder/walk.scenario.json" walk "$seed" 5000 "[1000, 1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009]" \
    ',
  "expect": {"safe_cause": null, "min_distance_ratio": 0.9}'
  if [ ! -f "$folder/walk/report.json" ]; then
    rm -rf "${folder:?}/walk"
    hil "$folder/walk" "$folder/walk.scenario.json" "$folder/retuned/best_design.json" \
      "$folder/export/controller.epw" || true
  fi
  report=$folder/walk/report.json
  [ -f "$report" ] || { echo "robot $index: the walk wrote no report: $folder/walk.log" >&2; exit 1; }
  passed=$(jq '.passed and .distance_m > 15 and .distance_m >= 0.9 * .host_distance_m' "$report")
  [ "$passed" = true ] || all_passed=0
  jq -n --argjson index "$index" --argjson seed "$seed" --argjson stand_s "$stand_s" \
    --argjson identify_s "$identify_s" --argjson retune_s "$retune_s" \
    --argjson passed "$passed" --slurpfile report "$report" \
    --slurpfile identify "$folder/identified/identify.json" \
    '{robot: $index, robot_seed: $seed, stand_s: $stand_s, identify_s: $identify_s,
      retune_s: $retune_s, converged: $identify[0].converged,
      hil_distance_m: $report[0].distance_m, host_distance_m: $report[0].host_distance_m,
      hil_passed: $report[0].passed, passed: $passed}' > "$folder/loop.json.tmp"
  mv "$folder/loop.json.tmp" "$folder/loop.json"
  jq -r '"robot \(.robot) (seed \(.robot_seed)): identify \(.identify_s) s, retune \(.retune_s) s; HIL \(.hil_distance_m * 1000 | round / 1000) m, host \(.host_distance_m * 1000 | round / 1000) m: \(if .passed then "passed" else "FAILED" end)"' "$folder/loop.json"
done
[ $all_passed = 1 ]
