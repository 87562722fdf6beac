#!/usr/bin/env bash
# Judges a finished `ep train` run against the walking target (docs/training-targets.md), generation
# by generation: each saved best design (DIR/history/, one per checkpoint) is re-evaluated on 10
# unseen initial-angle seeds (1000..1009) at a 5x finer physics step; it passes when every episode
# walks more than 15 m without falling and every joint's RMS motor torque is within its rated
# torque. Prints one line per checkpoint and the first passing one, with the wall time the run had
# spent by then (from log.jsonl). Ten postures are a small sample (a design that fails from 15% of
# them passes ten with p = 0.20), so the run's final design is also run on 50 further unseen seeds
# (2000..2049) and its success rate there printed.
#
# usage: host/train/judge_run.sh EP_PROGRAM RUN_DIR [SEED_COUNT]
set -euo pipefail
ep=${1:?usage: judge_run.sh EP_PROGRAM RUN_DIR [SEED_COUNT]}
run=${2:?usage: judge_run.sh EP_PROGRAM RUN_DIR [SEED_COUNT]}
count=${3:-10}
command -v jq > /dev/null || { echo "judge_run.sh needs jq (toolchains/install-dependencies.sh)"; exit 2; }
step=$(jq -r '.config.episode.physics_step_s' "$run/run.json")
fine=$(awk -v s="$step" 'BEGIN { printf "%.10g", s / 5 }')
first=""
printf '%9s %8s %8s %7s %8s %8s %9s %6s %6s\n' iteration wall_s mean_m min_m success drift_m power_w rms_max pass
for design in "$run"/history/best_design_iteration_*.json; do
  iteration=$(basename "$design" .json | sed 's/.*_0*//')
  result=$("$ep" eval "$design" --episodes "$count" --seed 1000 --physics-step "$fine" --json)
  wall=$(jq -r "select(.iteration == $iteration) | .wall_s" "$run/log.jsonl")
  pass=$(jq -r '(.min_distance_m > 15 and .success_rate == 1 and .within_rated_torque) | tostring' <<< "$result")
  jq -r --arg it "$iteration" --arg wall "$wall" --arg pass "$pass" \
    '[$it, ($wall | tonumber | floor), .mean_distance_m, .min_distance_m, .success_rate,
      .mean_abs_lateral_drift_m, .mean_motor_power_w, ([.rms_motor_torque_nm[]] | max), $pass]
     | "\(.[0]|tostring|.[0:9]) \(.[1]) \(.[2]*100|round/100) \(.[3]*100|round/100) \(.[4]) \(.[5]*100|round/100) \(.[6]|round) \(.[7]*100|round/100) \(.[8])"' \
    <<< "$result" | awk '{ printf "%9s %8s %8s %7s %8s %8s %9s %6s %6s\n", $1, $2, $3, $4, $5, $6, $7, $8, $9 }'
  if [ -z "$first" ] && [ "$pass" = true ]; then first="$iteration (wall ${wall%.*} s)"; fi
done
echo "first passing checkpoint: ${first:-none}"
robustness=$("$ep" eval "$run/best_design.json" --episodes 50 --seed 2000 --physics-step "$fine" --json)
jq -r '"final design on 50 further unseen seeds (2000..2049): success \(.success_rate * 50 | round)/50, min \(.min_distance_m * 100 | round / 100) m, mean \(.mean_distance_m * 100 | round / 100) m"' <<< "$robustness"
