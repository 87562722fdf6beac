#!/usr/bin/env bash
# Builds a libFuzzer target of tests/fuzz/ with clang (plus AddressSanitizer and
# UndefinedBehaviorSanitizer) and runs it for a bounded time on its seed corpus.
# Usage: run_fuzz.sh TARGET SOURCE_DIR EP_PROGRAM WORK_DIR [SECONDS]
#   weights_reader  the weights-file reader; seeds: exports of the shipped trained design
#   firmware_core   the firmware core's CAN path; seeds: an arming-and-running event stream
#   calibration_plan  the calibration plan parser; seeds: the plan ep calibration-plan writes
# Fails on any crash, sanitizer report or broken property; a finding is left in WORK_DIR as
# crash-* / leak-* for `WORK_DIR/TARGET_fuzz FILE` to replay.
set -euo pipefail
target=$1
source_dir=$2
ep=$3
work=$4
seconds=${5:-30}

if ! command -v clang++ >/dev/null; then
  echo "clang++ not found: run toolchains/install-dependencies.sh (clang libclang-rt-14-dev)" >&2
  exit 1
fi
mkdir -p "$work"
fuzzer="$work/${target}_fuzz"
corpus="$work/${target}_corpus"
mkdir -p "$corpus"
case "$target" in
  weights_reader)
    sources=("$source_dir/tests/fuzz/weights_reader_fuzz.cpp")
    max_len=40000
    # Seeds: a physical, an emulated-and-signed export of the shipped trained design.
    exports=$(mktemp -d)
    trap 'rm -rf "$exports"' EXIT
    design="$source_dir/models/designs/trained_single_neuron.json"
    "$ep" export "$design" --tolerance-robots 0 --linear-fit-postures 1 \
      --out "$exports/physical" >/dev/null
    "$ep" keygen --out "$exports/keys" >/dev/null
    "$ep" export "$design" --mode emulated --key "$exports/keys/signing.key" \
      --out "$exports/emulated" >/dev/null
    cp "$exports/physical/controller.epw" "$corpus/physical.epw"
    cp "$exports/emulated/controller.epw" "$corpus/emulated_signed.epw"
    ;;
  firmware_core)
    sources=("$source_dir/tests/fuzz/firmware_core_fuzz.cpp" "$source_dir/firmware/core/firmware_core.cpp")
    max_len=4096
    # Seed: a physical controller; a tick, all six motors answer, then 40 ticks of replies and
    # ticks (ARMING -> RUN -> the controller), once with 6-byte and once with 8-byte replies.
    for setup in 00 10; do
      {
        printf "\x$setup\x00"
        for _ in $(seq 40); do printf '\x03\x01\x02\x03\x04\x05\x06\x00'; done
      } > "$corpus/arm_and_run_$setup"
    done
    ;;
  calibration_plan)
    sources=("$source_dir/tests/fuzz/calibration_plan_fuzz.cpp")
    max_len=65536
    # Seed: the shipped trained design's plan as ep calibration-plan writes it.
    "$ep" calibration-plan "$source_dir/models/designs/trained_single_neuron.json" --robots 0 \
      --out "$corpus/trained_plan.json" >/dev/null
    ;;
  *) echo "unknown fuzz target '$target'" >&2; exit 2 ;;
esac
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -I "$source_dir" "${sources[@]}" -o "$fuzzer"

cd "$work"
if ! "$fuzzer" -max_total_time="$seconds" -max_len="$max_len" -rss_limit_mb=2048 \
    -print_final_stats=1 "$corpus" >"$work/${target}_fuzz.log" 2>&1; then
  cat "$work/${target}_fuzz.log"
  exit 1
fi
grep -E "^Done|^stat::(number_of_executed_units|new_units_added)" "$work/${target}_fuzz.log"
