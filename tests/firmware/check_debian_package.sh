#!/usr/bin/env bash
# Builds the ep-firmware Debian packages from a configured build folder (cpack -G DEB) and checks
# what a robot gets from them: the program, the systemd unit with reload and stop, the settings
# as conffiles, the copyright file, changelog and manual page; a Depends that names the package
# of every library the program links (the target's own, from SYSROOT's dpkg database in a cross
# build); a stripped program whose debug symbols are in the -dbgsym package; no lintian error or
# warning; and the packaged program itself answering --version and reading its actuators file.
# Usage: check_debian_package.sh BUILD_DIR [SYSROOT]
#   SYSROOT: the target sysroot of a cross build (toolchains/make-target-sysroot.sh); the
#   packaged program then runs under the target's qemu user-mode emulator.
set -euo pipefail
build=$1
sysroot=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
(cd "$work" && cpack --config "$build/CPackConfig.cmake" -G DEB >cpack.log 2>&1) ||
  { cat "$work/cpack.log"; exit 1; }
package=$(ls "$work"/ep-firmware_*.deb)
debug_package=$(ls "$work"/ep-firmware-dbgsym_*.ddeb)
arch=$(dpkg-deb -f "$package" Architecture)
contents=$(dpkg-deb -c "$package")
for path in ./usr/bin/ep-firmware ./usr/lib/systemd/system/ep-firmware.service \
            ./etc/default/ep-firmware ./etc/ep-firmware/actuators.json \
            ./usr/share/doc/ep-firmware/copyright ./usr/share/doc/ep-firmware/changelog.gz \
            ./usr/share/man/man1/ep-firmware.1.gz; do
  grep -q " $path\$" <<<"$contents" || { echo "$contents"; fail "package lacks $path"; }
done
if grep -q " ./usr/bin/ep\$" <<<"$contents"; then fail "the host tools must not be packaged"; fi
dpkg-deb -e "$package" "$work/control"
grep -qx /etc/default/ep-firmware "$work/control/conffiles" || fail "settings not a conffile"
grep -qx /etc/ep-firmware/actuators.json "$work/control/conffiles" ||
  fail "actuators file not a conffile"
grep -q '^Package: ep-firmware$' "$work/control/control" || fail "control names no package"
if grep -q '^Maintainer: .*@localhost' "$work/control/control"; then fail "maintainer at localhost"; fi
dpkg-deb --fsys-tarfile "$package" | tar -xO ./usr/lib/systemd/system/ep-firmware.service \
  >"$work/unit"
grep -q '^ExecReload=/bin/kill -HUP \$MAINPID$' "$work/unit" || fail "unit: no reload by SIGHUP"
grep -q '^KillSignal=SIGTERM$' "$work/unit" || fail "unit: no stop by SIGTERM"
dpkg-deb -x "$package" "$work/root"
program=$work/root/usr/bin/ep-firmware

# Depends: the package of each library the program links, as the target's dpkg knows it.
case $arch in
  amd64) triple=x86_64-linux-gnu; emulator=() ;;
  arm64) triple=aarch64-linux-gnu; emulator=(qemu-aarch64-static -L "${sysroot:-/usr/$triple}") ;;
  armhf) triple=arm-linux-gnueabihf; emulator=(qemu-arm-static -L "${sysroot:-/usr/$triple}") ;;
  *) fail "unexpected package architecture $arch" ;;
esac
if [ -n "$sysroot" ]; then
  export DPKG_ADMINDIR=$sysroot/var/lib/dpkg
  library_directories=("$sysroot/usr/lib/$triple" "$sysroot/lib/$triple")
else
  library_directories=("/usr/lib/$triple" "/lib/$triple")
fi
depends=$(dpkg-deb -f "$package" Depends)
depends_names=$(sed 's/ ([^)]*)//g; s/, /\n/g; s/ | /\n/g' <<<"$depends")
for soname in $(readelf -d "$program" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
  library=
  for directory in "${library_directories[@]}"; do
    [ -e "$directory/$soname" ] && { library=$directory/$soname; break; }
  done
  [ -n "$library" ] || fail "$soname (linked by ep-firmware) not found in ${library_directories[*]}"
  # Merged /usr: dpkg may know the library under /lib or /usr/lib, by its link or its file.
  owner=
  for candidate in "$library" "$(realpath "$library")" "${library/\/usr\/lib\//\/lib\/}"; do
    owner=$(dpkg-query -S "$candidate" 2>/dev/null) && break
  done
  [ -n "$owner" ] || fail "no package of the target owns $library"
  owner=${owner%%:*}
  grep -qxF "$owner" <<<"$depends_names" ||
    fail "Depends ($depends) lacks $owner, which provides $soname"
done

# Stripped, and the debug symbols in the -dbgsym package under the program's build id.
if readelf -S "$program" | grep -q ' \.debug_info '; then fail "the packaged program is not stripped"; fi
build_id=$(readelf -n "$program" | sed -n 's/.*Build ID: \([0-9a-f]*\).*/\1/p')
[ -n "$build_id" ] || fail "the packaged program has no build id"
debug_contents=$(dpkg-deb -c "$debug_package")
grep -q " ./usr/lib/debug/.build-id/${build_id:0:2}/${build_id:2}.debug\$" <<<"$debug_contents" ||
  fail "$(basename "$debug_package") has no debug file for build id $build_id"

lintian_output=$(lintian --fail-on error,warning "$package" "$debug_package" 2>&1) ||
  { echo "$lintian_output"; fail "lintian reports errors or warnings"; }

# The packaged program runs: --version names the package's version; the shipped actuators file
# is one it accepts (read before the weights, so the error must be about the missing weights).
version=$(dpkg-deb -f "$package" Version)
"${emulator[@]}" "$program" --version >"$work/version" || fail "--version failed"
head -1 "$work/version" | grep -qx "ep-firmware $version" ||
  fail "--version says '$(head -1 "$work/version")', the package is $version"
set +e
message=$("${emulator[@]}" "$program" --weights /nonexistent.epw --can none \
  --actuators "$work/root/etc/ep-firmware/actuators.json" 2>&1)
set -e
grep -q "cannot read weights file" <<<"$message" || fail "$message"
echo "$(basename "$package"): $(wc -l <<<"$contents") entries, Depends: $depends"
echo "$(basename "$debug_package"): build id $build_id; lintian: no errors or warnings"
sed 's/^/  /' "$work/version"
