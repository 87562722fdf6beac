#!/usr/bin/env bash
# hil/main_job.sh BUILD_DIR [DESIGN.json]
#
# The whole chain on this machine, as the README's first command runs it: the shipped,
# reproducibly trained single-neuron design (ep train --seed 2 --iterations 100; or DESIGN.json)
# -> ep export (fixed-point weights, muscle and pulley spec) -> ep-firmware, unmodified, against
# the simulated robot on SocketCAN (ep hil, lockstep, the nominal scenario: five 5000-step walks)
# -> the distance walked beside the host's own run of the same design and seeds, the checks,
# and where the artifacts are. The bus is a vcan natively where the kernel has one, otherwise
# the firmware's vcan in the VM of hil/vm/run, reached through the tunnel, the plant here
# (hil/can_environment.sh decides).
set -euo pipefail
build=${1:?usage: hil/main_job.sh BUILD_DIR [DESIGN.json]}
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "$build" && pwd)
design=$(realpath "${2:-$source_dir/models/designs/trained_single_neuron.json}")
out=$build/main-job
for program in ep ep-hil ep-firmware ep-hil-guest; do
  [ -x "$build/bin/$program" ] || { echo "main_job: $build/bin/$program is missing: build first" >&2; exit 2; }
done
rm -rf "$out"
mkdir -p "$out"

echo "== ep export $(basename "$design")"
# Without the muscles' tolerance analysis (minutes of walks on drawn robots; ep export does it
# by default, docs/robustness.md): the weights and the spec's parts are what the HIL needs.
"$build/bin/ep" export "$design" --tolerance-robots 0 --out "$out/export" | sed 's/^/   /'

echo "== ep hil: ep-firmware against the simulated robot on CAN (nominal scenario, lockstep)"
status=0
"$source_dir/hil/can_environment.sh" --share "$source_dir" --share "$build" \
  --tunnel "$build/bin/ep-hil-guest" -- \
  "$build/bin/ep-hil" --design "$design" --weights "$out/export/controller.epw" --can vcan0 \
  --scenario "$source_dir/hil/scenarios/nominal.json" --firmware "$build/bin/ep-firmware" \
  --out "$out/hil" | sed 's/^/   /' || status=$?
echo "== artifacts in $out"
echo "   export/controller.epw     the weights the firmware ran (ep inspect shows them)"
echo "   export/muscles.{md,csv,json,svg}  the springs and pulleys to build"
echo "   hil/report.json            the run, judged (ep hil --json prints the same)"
echo "   hil/seed-*.log             the bus, candump -L format (canplayer -I replays it)"
echo "   hil/seed-*-firmware.log    what ep-firmware printed"
exit $status
