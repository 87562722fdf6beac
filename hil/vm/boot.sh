# Booting the guest and saying why a boot failed. Sourced by hil/vm/run, which sets QEMU,
# KERNEL, INITRD, KVER, W, CTL, qshare, cpus, memory, timeout_s and the vm_default_* values.
# shellcheck shell=bash

# choose_accel: sets accel (kvm|tcg), retry_tcg (1: a KVM boot that never reaches the command
# is retried with TCG) and the boot limits.
choose_accel() {
  accel=${EP_VM_ACCEL:-auto}
  retry_tcg=0
  if [ "$accel" = auto ]; then
    # /dev/kvm can exist and even create VMs while being useless for a stock kernel (e.g. a
    # nested "kvm_pvm" backend): insist on a hardware backend, and fall back to TCG if it fails
    if [ -w /dev/kvm ] && { [ -d /sys/module/kvm_intel ] || [ -d /sys/module/kvm_amd ]; }; then
      accel=kvm; retry_tcg=1
    else accel=tcg; fi
  fi

  # TCG boots in 2-5 s on an idle machine; the limit leaves room for a loaded one
  boot_limit_tcg=${EP_VM_BOOT_TIMEOUT:-$vm_default_boot_limit_tcg_s}
  boot_limit_kvm=${EP_VM_BOOT_TIMEOUT:-$vm_default_boot_limit_kvm_s}
  [ "$boot_limit_tcg" -gt "$timeout_s" ] && boot_limit_tcg=$timeout_s
  [ "$boot_limit_kvm" -gt "$timeout_s" ] && boot_limit_kvm=$timeout_s
  return 0
}

boot() {  # $1 = kvm|tcg; sets qemu_rc, boot_hung, t_start, t_end
  local acc cpu=${EP_VM_CPU:-qemu64}
  if [ "$1" = kvm ]; then acc=(-accel kvm -cpu host); ACCEL_NOTE="kvm host"
  else acc=(-accel tcg -cpu "$cpu"); ACCEL_NOTE="tcg $cpu"; fi
  rm -f "$CTL"/{started,finished,status,stdout,stderr,init-error} "$W/serial.log"
  t_start=$(now)
  # mitigations=off: no page-table isolation etc., which under TCG makes every syscall slower;
  # pci=noacpi: PCI interrupts routed without the ACPI interpreter, which under TCG costs
  # ~0.15 s per interrupt link (0.5-1 s of every boot, measured)
  timeout --kill-after=10 "$timeout_s" "$QEMU" "${acc[@]}" -M pc -smp "$cpus" -m "$memory" \
    -nodefaults -no-user-config -display none -no-reboot \
    -serial "file:$W/serial.log" \
    -kernel "$KERNEL" -initrd "$INITRD" \
    -append "console=ttyS0 quiet loglevel=3 panic=-1 mitigations=off pci=noacpi ${EP_VM_APPEND:-}" \
    -device virtio-rng-pci \
    -fsdev "local,id=epctl,path=$CTL,security_model=none" -device virtio-9p-pci,fsdev=epctl,mount_tag=epctl \
    "${qshare[@]}" ${qport[@]+"${qport[@]}"} < /dev/null > "$W/qemu.log" 2>&1 &
  qemu_pid=$!
  # watchdog: a kernel that hangs early (e.g. under a nested KVM that cannot run it) is stopped
  # after the boot limit instead of the whole --timeout, and a VM that does not power off within
  # 20 s after the command's status was written is stopped too
  local limit=$boot_limit_tcg
  [ "$1" = kvm ] && limit=$boot_limit_kvm
  rm -f "$W/boot-hung"
  # (its output goes to /dev/null: a leftover sleep must not hold the caller's pipes open)
  (
    done_for=0
    while kill -0 "$qemu_pid" 2>/dev/null; do
      if [ -e "$CTL/status" ]; then
        done_for=$((done_for + 1))
        [ $done_for -gt 40 ] && { kill "$qemu_pid" 2>/dev/null; exit 0; }
      elif [ ! -e "$CTL/started" ] &&
           awk -v a="$t_start" -v b="$(now)" -v l="$limit" 'BEGIN { exit !(b - a > l) }'; then
        echo "$limit" > "$W/boot-hung"; kill "$qemu_pid" 2>/dev/null; exit 0
      fi
      sleep 0.5
    done
  ) < /dev/null > /dev/null 2>&1 &
  watch_pid=$!
  set +e; wait "$qemu_pid"; qemu_rc=$?; set -e
  qemu_pid=
  t_end=$(now)
  kill "$watch_pid" 2>/dev/null || true
  wait "$watch_pid" 2>/dev/null || true
  watch_pid=
  boot_hung=0
  if [ -s "$W/boot-hung" ]; then boot_hung=$(cat "$W/boot-hung"); fi
}

# report_vm_failure: the VM wrote no exit status; one line naming the cause (from qemu's exit,
# the watchdog, the guest's /init and the serial log), then the logs' last lines, on stderr.
report_vm_failure() {
  if [ "$boot_hung" != 0 ]; then
    cause="the VM did not reach the command within $boot_hung s (kernel hang? boot limit EP_VM_BOOT_TIMEOUT)"
  elif [ "$qemu_rc" = 124 ] || [ "$qemu_rc" = 137 ]; then
    if [ -e "$CTL/started" ]; then cause="timeout: boot + command took longer than --timeout ${timeout_s} s"
    else cause="timeout: the VM did not boot within ${timeout_s} s"; fi
  elif [ -s "$CTL/init-error" ]; then cause="guest /init failed: $(head -1 "$CTL/init-error")"
  elif [ "$qemu_rc" != 0 ]; then cause="qemu failed (exit $qemu_rc): $(grep -v '^$' "$W/qemu.log" | tail -1)"
  elif grep -q 'Kernel panic' "$W/serial.log" 2>/dev/null; then
    cause="kernel panic: $(grep -m1 'Kernel panic' "$W/serial.log")"
  elif [ -e "$CTL/started" ]; then cause="the VM stopped while the command ran (out of memory? try --memory)"
  elif [ ! -s "$W/serial.log" ]; then
    cause="the kernel never started: no serial output (too little --memory? $memory MiB given)"
  else cause="the VM stopped before the command started (kernel or initramfs problem)"; fi
  echo "vm: error: $cause [${ACCEL_NOTE}, kernel $KVER, $(secs "$t_start" "$t_end") s]" >&2
  if [ -s "$W/qemu.log" ]; then
    tail -n 5 "$W/qemu.log" | sed 's/^/vm qemu: /' >&2
  fi
  if [ -s "$W/serial.log" ]; then
    echo "vm: last lines of the serial console:" >&2
    tail -n 15 "$W/serial.log" | sed 's/^/vm serial: /' >&2
  fi
}
