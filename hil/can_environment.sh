#!/usr/bin/env bash
# hil/can_environment.sh - the wrapper every HIL test and the main job run through: it gives COMMAND a
# SocketCAN bus with virtual interfaces vcan0..vcan{N-1}, natively when this host can, else inside
# a small VM (hil/vm/run), and passes COMMAND's output and exit status through.
#
#   hil/can_environment.sh [--share DIR]... [--vcan N] [--timeout S] [--memory MiB] [--cpus N] \
#                          [--tunnel AGENT] [--] COMMAND [ARGS...]
#
#   --share DIR   a directory COMMAND needs (its binary, inputs, outputs). Used only in the VM,
#                 where it appears read-write at the same absolute path; pass the source and the
#                 build tree. EP_SOURCE_DIR and EP_BINARY_DIR, when set, are shared as well.
#                 The host's /usr and /etc are always there (read-only), so host-built programs
#                 and their shared libraries run unchanged.
#   --vcan N      number of vcan interfaces (default: hil/vm/defaults.sh)
#   --timeout S, --memory MiB, --cpus N   passed to hil/vm/run (VM only; defaults there)
#   --tunnel AGENT  COMMAND is ep-hil (or runs it): in the VM only the firmware and its bus run.
#                 The VM boots with a tunnel (an ivshmem device, hil/tunnel/) and runs AGENT
#                 (ep-hil-guest) there, which relays its vcan and starts the firmware; COMMAND
#                 runs on this host at native speed and finds the tunnel in EP_HIL_TUNNEL.
#
# Which environment (stderr says which one was used):
#   native  vcan0..vcan{N-1} exist and are up, or this host can make them (root: modprobe vcan,
#           ip link add vcanI type vcan, ip link set vcanI up; they are left in place).
#   tunnel  otherwise, with --tunnel and qemu-system-x86_64: COMMAND here, the firmware in the VM.
#   vm      otherwise, if qemu-system-x86_64 is installed: hil/vm/run boots Debian's kernel under
#           qemu (TCG when there is no usable KVM) and runs COMMAND there, with the cwd kept when
#           it lies inside a share. CPU-bound code runs about 30x slower there than natively.
#   skip    neither: prints "SKIPPED: <reason>" and exits 77 (CMake: SKIP_RETURN_CODE 77).
#           With CI=true this is a failure (exit 1) instead: CI installs qemu and must not skip.
# EP_CAN_ENVIRONMENT=native|tunnel|vm forces one (vm: the whole COMMAND in the VM even with
# --tunnel; for comparing the paths); COMMAND sees EP_CAN_ENVIRONMENT=native, tunnel or vm, so a
# test can widen its timing tolerances in the VM.
# Exit status: COMMAND's, or 77 (skipped), 125 (the VM failed: hil/vm/run says why), 2 (usage).
#
# CMake:
#   add_test(NAME hil_x COMMAND ${PROJECT_SOURCE_DIR}/hil/can_environment.sh
#            --share ${PROJECT_SOURCE_DIR} --share ${PROJECT_BINARY_DIR} -- $<TARGET_FILE:x>)
#   set_tests_properties(hil_x PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500 PROCESSORS 1)
set -euo pipefail

readonly SKIP=77
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
vm_run=$here/vm/run
# shellcheck source=SCRIPTDIR/vm/defaults.sh
. "$here/vm/defaults.sh"
say() { echo "can_environment: $*" >&2; }

shares=()
vm_options=()
vcan=$vm_default_vcan
agent=
while [ $# -gt 0 ]; do
  case $1 in
    --share) shares+=("${2:?--share needs a directory}"); shift 2 ;;
    --vcan) vcan=${2:?--vcan needs a number}; shift 2 ;;
    --timeout|--memory|--cpus) vm_options+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    --tunnel) agent=${2:?--tunnel needs the agent program (ep-hil-guest)}; shift 2 ;;
    --) shift; break ;;
    -*) echo "can_environment: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: can_environment.sh [--share DIR]... [--vcan N] [--] COMMAND [ARGS...]" >&2; exit 2; }
case $vcan in ''|*[!0-9]*) echo "can_environment: --vcan wants a number" >&2; exit 2 ;; esac
[ -n "${EP_SOURCE_DIR:-}" ] && shares+=("$EP_SOURCE_DIR")
[ -n "${EP_BINARY_DIR:-}" ] && shares+=("$EP_BINARY_DIR")

IP=$(command -v ip || ls /usr/sbin/ip /sbin/ip 2>/dev/null | head -1 || true)
MODPROBE=$(command -v modprobe || ls /usr/sbin/modprobe /sbin/modprobe 2>/dev/null | head -1 || true)

is_vcan_up() {  # interface: exists, is of type vcan, and is up
  "$IP" -details link show dev "$1" 2>/dev/null | grep -qw vcan &&
    "$IP" link show dev "$1" up 2>/dev/null | grep -q .
}
native_reason=
native_ready() {  # vcan0..vcan{N-1} usable on this host, making them if need be
  [ -n "$IP" ] || { native_reason="no ip command (iproute2)"; return 1; }
  local i
  for ((i = 0; i < vcan; i++)); do
    is_vcan_up "vcan$i" && continue
    if [ ! -d /sys/module/vcan ]; then
      if [ -z "$MODPROBE" ] || ! "$MODPROBE" vcan 2>/dev/null; then
        native_reason="this kernel has no vcan module ($(uname -r))"; return 1
      fi
    fi
    if ! { "$IP" link show dev "vcan$i" > /dev/null 2>&1 || "$IP" link add dev "vcan$i" type vcan 2>/dev/null; } ||
       ! "$IP" link set "vcan$i" up 2>/dev/null || ! is_vcan_up "vcan$i"; then
      native_reason="cannot create and bring up vcan$i (needs root)"; return 1
    fi
  done
}

want=${EP_CAN_ENVIRONMENT:-auto}
case $want in auto|native|tunnel|vm) ;; *) echo "can_environment: EP_CAN_ENVIRONMENT must be native, tunnel or vm" >&2; exit 2 ;; esac
if [ "$want" = tunnel ] && [ -z "$agent" ]; then
  echo "can_environment: EP_CAN_ENVIRONMENT=tunnel needs --tunnel AGENT" >&2; exit 2
fi

if [ "$want" != vm ] && [ "$want" != tunnel ] && native_ready; then
  say "native SocketCAN on this host (vcan0..vcan$((vcan - 1)))"
  export EP_CAN_ENVIRONMENT=native
  exec "$@"
fi
if [ "$want" = native ]; then
  say "EP_CAN_ENVIRONMENT=native, but $native_reason"; exit 1
fi
[ "$want" = vm ] && native_reason="EP_CAN_ENVIRONMENT=vm"
[ "$want" = tunnel ] && native_reason="EP_CAN_ENVIRONMENT=tunnel"

if ! command -v qemu-system-x86_64 > /dev/null; then
  reason="no native vcan ($native_reason) and no qemu-system-x86_64 for a VM (install qemu-system-x86, see toolchains/install-dependencies.sh)"
  if [ "${CI:-}" = true ]; then echo "FAILED: $reason; CI must not skip HIL tests" >&2; exit 1; fi
  echo "SKIPPED: $reason"
  exit $SKIP
fi

share_args=()
for s in ${shares[@]+"${shares[@]}"}; do share_args+=(--share "$s"); done
if [ -z "$agent" ] || [ "$want" = vm ]; then
  say "no native vcan ($native_reason): running in a VM (hil/vm/run)"
  export EP_CAN_ENVIRONMENT=vm
  exec "$vm_run" --vcan "$vcan" ${share_args[@]+"${share_args[@]}"} ${vm_options[@]+"${vm_options[@]}"} -- "$@"
fi

# The tunnel: the VM runs the agent; COMMAND runs here and reaches the VM's vcan through the
# memory they share. The agent exits when COMMAND's ep-hil ends its tunnel (or goes away).
[ -x "$agent" ] || { echo "can_environment: --tunnel $agent is not an executable program" >&2; exit 2; }
say "no native vcan ($native_reason): the firmware in a VM, this command here (the tunnel)"
shm_root=/dev/shm; [ -d "$shm_root" ] && [ -w "$shm_root" ] || shm_root=${TMPDIR:-/tmp}
tunnel_dir=$(mktemp -d "$shm_root/ep-tunnel.XXXXXX")
vm_pid=''
finish_tunnel() {
  if [ -n "$vm_pid" ]; then
    # the agent leaves once ep-hil has; a VM still up after that is stopped
    for _ in $(seq 1 100); do kill -0 "$vm_pid" 2> /dev/null || break; sleep 0.2; done
    kill "$vm_pid" 2> /dev/null || true
    wait "$vm_pid" 2> /dev/null || true
    grep -v '^$' "$tunnel_dir/vm.err" >&2 || true
  fi
  rm -rf "$tunnel_dir"
}
trap finish_tunnel EXIT
truncate -s 1M "$tunnel_dir/memory"
"$vm_run" --vcan "$vcan" ${share_args[@]+"${share_args[@]}"} ${vm_options[@]+"${vm_options[@]}"} \
  --shared-memory "$tunnel_dir/memory" -- "$agent" > "$tunnel_dir/vm.out" 2> "$tunnel_dir/vm.err" &
vm_pid=$!
export EP_CAN_ENVIRONMENT=tunnel EP_HIL_TUNNEL=$tunnel_dir/memory
status=0
"$@" || status=$?
exit $status
