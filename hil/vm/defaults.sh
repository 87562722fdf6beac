# The VM's defaults, stated once: hil/vm/run takes them (each overridable by its environment
# variable and its option), and hil/can_environment.sh passes its own options through to it.
# Sourced, not run.
# shellcheck shell=bash disable=SC2034  # the variables are read by the scripts that source this
vm_default_vcan=2            # vcan interfaces, vcan0..vcan{N-1}        EP_VM_VCAN    --vcan
vm_default_memory_mib=1024   # guest memory                             EP_VM_MEMORY  --memory
vm_default_cpus=2            # virtual CPUs (TCG: one host thread each) EP_VM_CPUS    --cpus
# Two, or one on a one-core host: the firmware's DDS threads publish beside its loop instead of
# between its ticks (the main job's walks: 3.0x real time with two, 1.4x with one, under TCG).
[ "$(nproc)" -ge 2 ] || vm_default_cpus=1
vm_default_timeout_s=1200    # boot and command together                EP_VM_TIMEOUT --timeout
vm_default_boot_limit_tcg_s=300  # to reach the command under TCG       EP_VM_BOOT_TIMEOUT
vm_default_boot_limit_kvm_s=60   # ... and under KVM
