#!/bin/sh
# ep-vm /init: the guest side of hil/vm/run. Loads the CAN modules, brings up lo and
# vcan0..vcan{N-1}, builds a chroot of the host (its /usr and /etc read-only over 9p, the run's
# shares read-write at the same paths) and runs the one command there, writing its output and
# exit status to the control share; then powers off. Per-run settings come from the control
# share's config (hil/vm/guest_run.sh writes it), so the initramfs around this file is built once
# per kernel. Runs under busybox sh: POSIX only.
export PATH=/bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
up() { cut -d' ' -f1 /proc/uptime; }
echo "ep-vm: init at $(up) s"
CTL=/ctl
fatal() {
  echo "ep-vm: FATAL: $*"
  [ -w $CTL ] && echo "$*" > $CTL/init-error
  sync; poweroff -f; sleep 5
}
while read -r ko; do
  case $ko in
    \?*) insmod "/modules/${ko#?}" 2>/dev/null || echo "ep-vm: optional module ${ko#?} not loaded" ;;
    *) insmod "/modules/$ko" || fatal "insmod $ko failed" ;;
  esac
done < /modules.list
O9="trans=virtio,version=9p2000.L,msize=512000"
mkdir -p $CTL
mount -t 9p -o $O9 epctl $CTL || fatal "cannot mount the control share (9p)"
# shellcheck source=/dev/null
. $CTL/config || fatal "bad control config"

# networking: lo (DDS uses it, also for multicast discovery), vcan0..vcan{N-1}
hostname ep-vm
ip link set lo up || fatal "lo up failed"
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo 2>/dev/null
i=0
while [ $i -lt "$EPVM_VCAN" ]; do
  { ip link add dev vcan$i type vcan && ip link set vcan$i up; } || fatal "cannot create vcan$i"
  i=$((i + 1))
done

# the chroot: host /usr and /etc read-only, the rest on tmpfs
S=/newroot
{ mkdir -p $S && mount -t tmpfs -o mode=755 newroot $S; } || fatal "tmpfs for the chroot failed"
mkdir -p $S/usr $S/etc $S/proc $S/sys $S/dev $S/tmp $S/run $S/var/tmp $S/mnt $S/root
i=0
while [ $i -lt "$EPVM_NLINK" ]; do
  eval "ln -s \"\$EPVM_LINK_${i}_TARGET\" \"$S/\$EPVM_LINK_${i}_NAME\"" || fatal "symlink $i failed"
  i=$((i + 1))
done
{ mount -t proc proc $S/proc && mount -t sysfs sys $S/sys && mount -t devtmpfs dev $S/dev; } \
  || fatal "proc/sys/dev in the chroot failed"
mkdir -p $S/dev/pts $S/dev/shm
mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts $S/dev/pts
mount -t tmpfs -o mode=1777 shm $S/dev/shm || fatal "tmpfs /dev/shm failed"
[ -e $S/dev/fd ] || ln -s /proc/self/fd $S/dev/fd
[ -e $S/dev/stdin ] || ln -s /proc/self/fd/0 $S/dev/stdin
[ -e $S/dev/stdout ] || ln -s /proc/self/fd/1 $S/dev/stdout
[ -e $S/dev/stderr ] || ln -s /proc/self/fd/2 $S/dev/stderr
{ mount -t tmpfs -o mode=1777 tmp $S/tmp && mount -t tmpfs -o mode=755 run $S/run \
  && mount -t tmpfs -o mode=1777 vartmp $S/var/tmp; } || fatal "tmpfs mounts failed"
i=0
tag='' dir='' opts='' alias=''
while [ $i -lt "$EPVM_NMOUNT" ]; do
  eval "tag=\$EPVM_MOUNT_${i}_TAG dir=\$EPVM_MOUNT_${i}_PATH opts=\$EPVM_MOUNT_${i}_OPTS alias=\$EPVM_MOUNT_${i}_ALIAS"
  mkdir -p "$S$dir" 2>/dev/null
  mount -t 9p -o "$O9,$opts" "$tag" "$S$dir" || fatal "cannot mount share $dir (9p tag $tag)"
  if [ -n "$alias" ] && [ ! -e "$S$alias" ]; then
    mkdir -p "$S${alias%/*}" 2>/dev/null; ln -s "$dir" "$S$alias" 2>/dev/null
  fi
  i=$((i + 1))
done

{ mkdir -p $S/run/ep-vm && cp $CTL/command.sh $S/run/ep-vm/command.sh; } || fatal "no command"
echo "ep-vm: command starts at $(up) s"
up > $CTL/started
env -i PATH=/usr/local/bin:/usr/bin:/bin HOME=/tmp \
  chroot $S /bin/sh /run/ep-vm/command.sh < /dev/null > $CTL/stdout 2> $CTL/stderr
rc=$?
end=$(up)
echo "ep-vm: command exited $rc at $end s"
echo "$end" > $CTL/finished
echo "$rc" > $CTL/status
sync
poweroff -f
sleep 5
