#!/usr/bin/env bash
# deploy_on_vcan.sh BINARY_DIR SOURCE_DIR TREE INTERFACE DDS_DOMAIN
#
# The deployment test's run on a CAN bus (through hil/can_environment.sh: natively where vcan
# exists, else in the VM): the ep-firmware installed from its package in the Debian tree TREE,
# started as its systemd unit would start it (run_unit_in_tree.sh: the settings file, the
# ExecStart line), plays a short nominal walk against the HIL plant (ep-hil, lockstep). Passes
# when the harness passes (commands bit-exact, telemetry consistent with the bus), the
# firmware reached RUN, SIGTERM stopped it through SAFE with exit status 0, and `ep telemetry`
# heard its rt/ep/firmware_info naming the package's version.
set -euo pipefail
# chroot and mount live in sbin, which the VM's PATH (and a non-login root shell's) may lack.
export PATH=$PATH:/usr/sbin:/sbin
bin=$1 src=$2 tree=$3 iface=$4 domain=$5
work=$(mktemp -d)
mounted=()
cleanup() {
  jobs -p | xargs -r kill 2>/dev/null || true
  for ((index = ${#mounted[@]} - 1; index >= 0; index--)); do umount "${mounted[index]}" || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for log in "$work"/*.log "$work"/hil/*.log; do [ -f "$log" ] && { echo "--- $log"; tail -20 "$log"; }; done; exit 1; }

# What the program needs of the board beyond its files: /proc, /dev, and a /dev/shm shared with
# the plant and the telemetry reader outside the tree (Fast DDS's shared-memory transport).
for target in proc dev dev/shm; do
  mkdir -p "$tree/$target"
  case $target in
    proc) mount -t proc proc "$tree/proc" ;;
    *) mount --bind "/$target" "$tree/$target" ;;
  esac
  mounted+=("$tree/$target")
done

# The program's own version (the test's upgrade changed only the package's version field).
version=$(chroot "$tree" /usr/bin/ep-firmware --version | sed -n '1s/^ep-firmware //p')
# One seed, 1000 control steps: a short nominal walk.
cat > "$work/deploy.json" <<'EOF'
{
  "format": "ep-hil-scenario",
  "version": 1,
  "name": "deploy",
  "description": "The installed ep-firmware, started as its unit, walks 1000 control steps from one posture.",
  "control_steps": 1000,
  "seeds": [1000],
  "expect": {"safe_cause": null, "min_distance_ratio": 0.9}
}
EOF
# ep-hil runs "the firmware program" with its own arguments; this one ignores them and starts
# the unit's command line from the tree's settings file.
printf '#!/bin/sh\nexec %q %q "$@"\n' "$src/tests/firmware/run_unit_in_tree.sh" "$tree" \
  > "$work/ep-firmware-unit"
chmod +x "$work/ep-firmware-unit"

# The listener runs until the walk is over and is stopped then: a time limit of its own would
# fail the test on a slow or busy machine (under TCG the walk took 13 s alone here, 17 minutes
# on a CI machine beside other tests).
"$bin/bin/ep" telemetry --domain "$domain" --count 1000000 \
  > /dev/null 2> "$work/telemetry.log" & telemetry=$!
started=$(date +%s)
set +e
"$bin/bin/ep-hil" --design "$src/models/designs/trained_single_neuron.json" \
  --weights "$tree/etc/ep-firmware/controller.epw" \
  --actuators "$tree/etc/ep-firmware/actuators.json" --can "$iface" \
  --scenario "$work/deploy.json" --firmware "$work/ep-firmware-unit" --dds-domain "$domain" \
  --out "$work/hil" --json > "$work/report.json" 2> "$work/hil.log"
status=$?
set -e
kill -INT $telemetry 2>/dev/null || true
wait $telemetry || true
[ $status -eq 0 ] || fail "ep-hil exited $status: $(head -c 2000 "$work/report.json")"
jq -e '.passed and .seeds[0].final_state == "RUN" and .seeds[0].firmware_exit_status == 0' \
  "$work/report.json" > /dev/null || fail "the run: $(head -c 2000 "$work/report.json")"
firmware_log=$(jq -r '.seeds[0].firmware_log' "$work/report.json" 2>/dev/null || true)
[ -f "$firmware_log" ] || firmware_log=$(ls "$work"/hil/*firmware.log)
grep -q "run_unit_in_tree.sh: chroot $tree /usr/bin/ep-firmware --weights /etc/ep-firmware/controller.epw" \
  "$firmware_log" || fail "the firmware was not started from the unit's command line"
grep -q "stopped in SAFE (cause stop_requested)" "$firmware_log" || fail "SIGTERM: not stopped through SAFE"
grep -q "ep telemetry: from ep-firmware $version (source " "$work/telemetry.log" ||
  fail "ep telemetry heard no rt/ep/firmware_info of ep-firmware $version"
echo "ok   installed ep-firmware $version, started as its unit: RUN for $(jq '.seeds[0].control_steps' "$work/report.json") steps against the plant, walked $(jq '.distance_m * 1000 | floor / 1000' "$work/report.json") m, commands bit-exact; SIGTERM: SAFE stop_requested, exit 0 ($(($(date +%s) - started)) s)"
echo "ok   $(grep -m1 'ep telemetry: from' "$work/telemetry.log" | sed 's/^ep telemetry: //')"
