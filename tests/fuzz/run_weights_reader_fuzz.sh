#!/usr/bin/env bash
# Builds the weights-reader fuzz target with clang's libFuzzer (plus AddressSanitizer and
# UndefinedBehaviorSanitizer) and runs it for a bounded time on a seed corpus of real exports.
# Usage: run_weights_reader_fuzz.sh SOURCE_DIR EP_PROGRAM WORK_DIR [SECONDS]
# Fails on any crash, sanitizer report or broken property; a finding is left in WORK_DIR as
# crash-* / leak-* for `weights_reader_fuzz FILE` to replay.
set -euo pipefail
source_dir=$1
ep=$2
work=$3
seconds=${4:-30}

if ! command -v clang++ >/dev/null; then
  echo "clang++ not found: run toolchains/install-dependencies.sh (clang libclang-rt-14-dev)" >&2
  exit 1
fi
mkdir -p "$work"
fuzzer="$work/weights_reader_fuzz"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -I "$source_dir" "$source_dir/tests/fuzz/weights_reader_fuzz.cpp" -o "$fuzzer"

# Seeds: a physical, an emulated-and-signed export of the shipped trained design.
corpus="$work/weights_corpus"
exports=$(mktemp -d)
trap 'rm -rf "$exports"' EXIT
mkdir -p "$corpus"
design="$source_dir/models/designs/trained_single_neuron.json"
"$ep" export "$design" --out "$exports/physical" >/dev/null
"$ep" keygen --out "$exports/keys" >/dev/null
"$ep" export "$design" --mode emulated --key "$exports/keys/signing.key" \
  --out "$exports/emulated" >/dev/null
cp "$exports/physical/controller.epw" "$corpus/physical.epw"
cp "$exports/emulated/controller.epw" "$corpus/emulated_signed.epw"

cd "$work"
if ! "$fuzzer" -max_total_time="$seconds" -max_len=40000 -rss_limit_mb=2048 \
    -print_final_stats=1 "$corpus" >"$work/fuzz.log" 2>&1; then
  cat "$work/fuzz.log"
  exit 1
fi
grep -E "^Done|^stat::(number_of_executed_units|new_units_added)" "$work/fuzz.log"
