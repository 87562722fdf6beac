#!/usr/bin/env bash
# Builds the ep-firmware Debian package from a configured build folder (cpack -G DEB) and checks
# what a robot gets from it: the program, the systemd unit with reload and stop, the settings
# as conffiles, and a control file that names the package and its dependencies.
# Usage: check_debian_package.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && cpack --config "$build/CPackConfig.cmake" -G DEB >cpack.log 2>&1) ||
  { cat "$work/cpack.log"; exit 1; }
package=$(ls "$work"/ep-firmware_*.deb)
contents=$(dpkg-deb -c "$package")
for path in ./usr/bin/ep-firmware ./usr/lib/systemd/system/ep-firmware.service \
            ./etc/default/ep-firmware ./etc/ep-firmware/actuators.json; do
  grep -q " $path\$" <<<"$contents" || { echo "package lacks $path"; echo "$contents"; exit 1; }
done
if grep -q " ./usr/bin/ep\$" <<<"$contents"; then echo "the host tools must not be packaged"; exit 1; fi
dpkg-deb -e "$package" "$work/control"
grep -qx /etc/default/ep-firmware "$work/control/conffiles"
grep -qx /etc/ep-firmware/actuators.json "$work/control/conffiles"
grep -q '^Package: ep-firmware$' "$work/control/control"
grep -q '^Depends: .*libsodium' "$work/control/control"
dpkg-deb --fsys-tarfile "$package" | tar -xO ./usr/lib/systemd/system/ep-firmware.service \
  >"$work/unit"
grep -q '^ExecReload=/bin/kill -HUP \$MAINPID$' "$work/unit"
grep -q '^KillSignal=SIGTERM$' "$work/unit"
# The shipped actuators file is one the firmware accepts (it is read before the weights, so
# the error must be about the missing weights file).
dpkg-deb -x "$package" "$work/root"
set +e
message=$("$work/root/usr/bin/ep-firmware" --weights /nonexistent.epw --can none \
  --actuators "$work/root/etc/ep-firmware/actuators.json" 2>&1)
set -e
grep -q "cannot read weights file" <<<"$message" || { echo "$message"; exit 1; }
echo "$(basename "$package"): $(wc -l <<<"$contents") entries; unit, conffiles and control ok"
