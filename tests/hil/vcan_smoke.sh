#!/usr/bin/env bash
# tests/hil/vcan_smoke.sh - the smallest HIL test: the CAN environment given by
# hil/can_environment.sh works. cansend on vcan0 reaches candump on vcan0 (id, length and
# data intact, an extended id and a remote frame included), and vcan1 is a separate bus.
# Run it as:  hil/can_environment.sh -- tests/hil/vcan_smoke.sh
# Needs can-utils (candump, cansend).
set -euo pipefail
for tool in candump cansend; do
  command -v $tool > /dev/null || { echo "vcan_smoke: $tool not found (install can-utils)" >&2; exit 1; }
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# candump -n COUNT exits after COUNT frames; -T is its own timeout in ms
candump -L -n 3 -T 10000 vcan0 > "$out/vcan0.log" &
dump0=$!
candump -L -n 1 -T 10000 vcan1 > "$out/vcan1.log" &
dump1=$!
# wait until both have bound their sockets: each adds a "vcanN ... raw" receiver to rcvlist_all
listening() { grep -Eq "^ +$1 .* raw\$" /proc/net/can/rcvlist_all 2>/dev/null; }
for _ in $(seq 200); do
  listening vcan0 && listening vcan1 && break
  sleep 0.05
done
sleep 0.2
cansend vcan0 123#DEADBEEF
cansend vcan1 456#01
cansend vcan0 1ABCDEF0#0102030405060708
cansend vcan0 321#R
wait $dump0 || true
wait $dump1 || true

# candump -L lines: "(timestamp) interface id#data"
got0=$(cut -d' ' -f2- "$out/vcan0.log")
got1=$(cut -d' ' -f2- "$out/vcan1.log")
want0=$'vcan0 123#DEADBEEF\nvcan0 1ABCDEF0#0102030405060708\nvcan0 321#R'
failed=0
if [ "$got0" = "$want0" ]; then echo "PASS vcan0 carries the three frames unchanged"
else echo "FAIL vcan0: got [$got0], wanted [$want0]"; failed=1; fi
if [ "$got1" = "vcan1 456#01" ]; then echo "PASS vcan1 is a separate bus"
else echo "FAIL vcan1: got [$got1], wanted [vcan1 456#01]"; failed=1; fi
echo "environment: ${EP_CAN_ENVIRONMENT:-unknown}"
exit $failed
