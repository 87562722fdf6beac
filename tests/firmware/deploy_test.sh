#!/usr/bin/env bash
# deploy_test.sh SOURCE_DIR BINARY_DIR ARM64_BUILD_DIR
#
# The robot board's workflow (firmware/README.md, "On the robot") on fresh minimal Debian 12
# trees, as a board's image is (debootstrap --variant=minbase bookworm):
#   1. amd64 and arm64 (the arm64 tree made with debootstrap --foreign and its second stage run
#      under qemu-user through binfmt_misc): apt-get install ./ep-firmware_*.deb pulls in every
#      library the program needs from the Debian archive, and the installed ep-firmware answers
#      --version (with DDS telemetry) and --help there.
#   2. amd64: the unit passes systemd-analyze verify (systemd installed into the tree for it);
#      the edited settings and actuators file survive an upgrade of the package (conffiles).
#   3. amd64, on a CAN bus (natively or in the VM of hil/vm/run): the controller.epw put where
#      /etc/default/ep-firmware points, the installed program started as the unit starts it
#      walks a short nominal scenario against the HIL plant, publishes telemetry and stops
#      cleanly (deploy_on_vcan.sh).
# The pristine trees are cached as tarballs in ${EP_DEPLOY_CACHE:-~/.cache/ep-deploy} (made once:
# 54 s for amd64, 167 s for arm64 here); every run unpacks fresh copies under
# BINARY_DIR/deploy. Needs root (chroot, mount), debootstrap, the Debian archive
# (EP_DEBIAN_MIRROR, default http://deb.debian.org/debian) and, for arm64, qemu-user-static.
# ARM64_BUILD_DIR: the arm64 cross build with DDS (cross_build.sh --sysroot). Prints how long
# each step took.
set -euo pipefail
src=$1 bin=$2 arm64_build=$3
cache=${EP_DEPLOY_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/ep-deploy}
mirror=${EP_DEBIAN_MIRROR:-http://deb.debian.org/debian}
work=$bin/deploy
test_started=$(date +%s)
step_started=$test_started
fail() { echo "FAIL: $*"; exit 1; }
ok() {
  local now
  now=$(date +%s)
  echo "ok   $* ($((now - step_started)) s)"
  step_started=$now
}
[ "$(id -u)" -eq 0 ] || fail "the deployment test needs root (debootstrap, chroot, mount)"
command -v debootstrap > /dev/null || fail "debootstrap not found: run toolchains/install-dependencies.sh"

# Foreign programs in a chroot: qemu-user through binfmt_misc, its interpreter opened at
# registration (flag F), so it works inside a tree that does not contain it.
enable_foreign() {
  local name=$1
  local mount=/proc/sys/fs/binfmt_misc
  mountpoint -q "$mount" || mount -t binfmt_misc binfmt_misc "$mount" ||
    fail "cannot mount binfmt_misc: no foreign-architecture chroot on this kernel"
  if [ ! -e "$mount/$name" ]; then
    [ -f "/usr/lib/binfmt.d/$name.conf" ] || fail "/usr/lib/binfmt.d/$name.conf missing (qemu-user-static)"
    cat "/usr/lib/binfmt.d/$name.conf" > "$mount/register"
  fi
  grep -q '^flags: .*F' "$mount/$name" || fail "$name is registered without flag F"
}

# A fresh tree of ARCH in DIR, from the cached pristine one (made first when missing).
fresh_tree() {
  local arch=$1 dir=$2
  local tarball=$cache/bookworm-minbase-$arch-v1.tar
  [ "$arch" = amd64 ] || enable_foreign "qemu-$(sed 's/arm64/aarch64/' <<<"$arch")"
  if [ ! -f "$tarball" ]; then
    local partial=$cache/bookworm-minbase-$arch.partial
    rm -rf "$partial" && mkdir -p "$cache"
    if [ "$arch" = amd64 ]; then
      debootstrap --variant=minbase bookworm "$partial" "$mirror" > "$cache/debootstrap-$arch.log" 2>&1 ||
        { tail -20 "$cache/debootstrap-$arch.log"; fail "debootstrap $arch failed"; }
    else
      debootstrap --foreign --arch="$arch" --variant=minbase bookworm "$partial" "$mirror" \
        > "$cache/debootstrap-$arch.log" 2>&1 &&
        chroot "$partial" /debootstrap/debootstrap --second-stage >> "$cache/debootstrap-$arch.log" 2>&1 ||
        { tail -20 "$cache/debootstrap-$arch.log"; fail "debootstrap $arch failed"; }
    fi
    tar --numeric-owner -C "$partial" -cf "$tarball.partial" . && mv "$tarball.partial" "$tarball"
    rm -rf "$partial"
    ok "made the pristine bookworm minbase $arch tree, cached in $tarball"
  fi
  rm -rf "$dir" && mkdir -p "$dir"
  tar --numeric-owner -C "$dir" -xf "$tarball"
  cp /etc/resolv.conf "$dir/etc/resolv.conf"
}

# Installs DEB into TREE with apt, as on a board, and runs the installed program there.
install_and_run() {
  local tree=$1 deb=$2
  local name version
  name=$(basename "$deb")
  version=$(dpkg-deb -f "$deb" Version)
  cp "$deb" "$tree/tmp/$name"
  chroot "$tree" dpkg-query -W libfastrtps2.9 > /dev/null 2>&1 &&
    fail "the fresh tree already has libfastrtps2.9: it would not test Depends"
  chroot "$tree" sh -c "apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -q --no-install-recommends /tmp/$name" > "$tree.install.log" 2>&1 ||
    { tail -20 "$tree.install.log"; fail "apt-get install ./$name failed"; }
  chroot "$tree" ep-firmware --version > "$tree.version" 2>&1 ||
    { cat "$tree.version"; fail "the installed ep-firmware --version failed"; }
  head -1 "$tree.version" | grep -qx "ep-firmware $version" || fail "--version: $(head -1 "$tree.version")"
  grep -qx "DDS telemetry: yes" "$tree.version" || fail "$name has no DDS telemetry"
  chroot "$tree" ep-firmware --help | grep -q '^Usage: ep-firmware ' || fail "--help"
  ok "$name into a fresh minbase tree: apt pulled in $(grep -c '^Setting up lib' "$tree.install.log") libraries; installed ep-firmware --version: $(sed -n 2p "$tree.version"), $(sed -n 5p "$tree.version")"
}

rm -rf "$work" && mkdir -p "$work"
packages=$work/packages
mkdir -p "$packages"
for build in "$bin" "$arm64_build"; do
  (cd "$packages" && cpack --config "$build/CPackConfig.cmake" -G DEB > "$packages/cpack.log" 2>&1) ||
    { cat "$packages/cpack.log"; fail "cpack in $build failed"; }
done
amd64_deb=$(ls "$packages"/ep-firmware_*_amd64.deb)
arm64_deb=$(ls "$packages"/ep-firmware_*_arm64.deb)
ok "packages: $(basename "$amd64_deb") $(basename "$arm64_deb")"

fresh_tree arm64 "$work/arm64"
ok "fresh arm64 tree"
install_and_run "$work/arm64" "$arm64_deb"
rm -rf "$work/arm64"
fresh_tree amd64 "$work/amd64"
ok "fresh amd64 tree"
install_and_run "$work/amd64" "$amd64_deb"
tree=$work/amd64

# The settings a robot's owner edits, then an upgrade: dpkg keeps them (conffiles).
sed -i 's/^EP_CAN=.*/EP_CAN=vcan18/; s/^EP_OPTIONS=.*/EP_OPTIONS="--tick sync --dds-domain 58 --priority 0"/' \
  "$tree/etc/default/ep-firmware"
# The plant in lockstep sends each SYNC as soon as its step is done, not once a real-time
# period: as ep-hil tells the firmware it starts, the early-SYNC rule by time is off.
sed -i 's/"reply_bytes": 6,/"reply_bytes": 6,\n  "early_sync_fraction": 0,/' "$tree/etc/ep-firmware/actuators.json"
grep -q '"early_sync_fraction": 0,' "$tree/etc/ep-firmware/actuators.json" || fail "cannot edit actuators.json"
edited=$(cat "$tree/etc/default/ep-firmware" "$tree/etc/ep-firmware/actuators.json" | md5sum)
upgrade=$work/upgrade
dpkg-deb --raw-extract "$amd64_deb" "$upgrade"
sed -i 's/^Version: \(.*\)$/Version: \1+upgrade1/' "$upgrade/DEBIAN/control"
dpkg-deb --root-owner-group --build "$upgrade" "$tree/tmp/upgrade.deb" > /dev/null
chroot "$tree" sh -c 'DEBIAN_FRONTEND=noninteractive apt-get install -y -q /tmp/upgrade.deb' \
  > "$work/upgrade.log" 2>&1 || { tail -20 "$work/upgrade.log"; fail "the upgrade failed"; }
chroot "$tree" dpkg-query -W -f='${Version}' ep-firmware | grep -q '+upgrade1$' || fail "not upgraded"
[ "$(cat "$tree/etc/default/ep-firmware" "$tree/etc/ep-firmware/actuators.json" | md5sum)" = "$edited" ] ||
  fail "the upgrade replaced the edited settings or actuators file"
ok "upgrade to $(chroot "$tree" dpkg-query -W -f='${Version}' ep-firmware): the edited /etc/default/ep-firmware and /etc/ep-firmware/actuators.json kept"

# The unit, checked by systemd itself (a board runs systemd; minbase has none).
chroot "$tree" sh -c 'DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends systemd' \
  > "$work/systemd.log" 2>&1 || { tail -20 "$work/systemd.log"; fail "installing systemd failed"; }
chroot "$tree" systemd-analyze verify /usr/lib/systemd/system/ep-firmware.service ||
  fail "systemd-analyze verify ep-firmware.service"
ok "systemd-analyze verify ep-firmware.service (systemd $(chroot "$tree" dpkg-query -W -f='${Version}' systemd))"

# The weights where the settings point, then the run on a bus.
[ -f "$bin/hil-runs/weights/controller.epw" ] || fail "no weights: ctest runs hil.export_weights first"
cp "$bin/hil-runs/weights/controller.epw" "$tree/etc/ep-firmware/controller.epw"
"$src/hil/can_environment.sh" --share "$src" --share "$bin" --vcan 19 --cpus 2 -- \
  "$src/tests/firmware/deploy_on_vcan.sh" "$bin" "$src" "$tree" vcan18 58 ||
  fail "the installed program against the HIL plant"
ok "the installed program on the bus"
rm -rf "$work"
echo "deployment test: $(($(date +%s) - test_started)) s in all"
