#!/usr/bin/env bash
# make-target-sysroot.sh ARCH DIR      ARCH: arm64 | armhf
#
# A target sysroot for a DDS-enabled cross build of the firmware. The default cross build uses
# the target's libraries through multiarch (toolchains/install-dependencies.sh installs
# libsodium-dev:arm64 and libgtest-dev:arm64 beside the host's), but Debian's libfastrtps-dev is
# not Multi-Arch co-installable with its amd64 twin (docs/dependencies.md section 4), so DDS
# needs the target's own tree. This downloads Debian's packages for ARCH, with their
# dependencies, and unpacks them into DIR; nothing is installed on the host. Then:
#
#   cmake -S . -B build/arm64-dds -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake \
#         -DEP_SYSROOT=DIR && cmake --build build/arm64-dds
#
# DIR/var/lib/dpkg is a dpkg database of the unpacked packages (status, file lists naming the
# files by their path under DIR, symbols and shlibs files), so that dpkg-shlibdeps, pointed at it
# with DPKG_ADMINDIR, computes the package's Depends from the target's own libraries.
#
# Needs apt with the target architecture added (dpkg --add-architecture ARCH; the installer adds
# arm64) and a network path to the Debian archive. Made in DIR.partial and renamed at the end, so
# a failed run leaves no half-made sysroot. Idempotent: an existing DIR is kept as it is.
set -euo pipefail

arch=${1:?usage: make-target-sysroot.sh arm64|armhf DIR}
dir=${2:?usage: make-target-sysroot.sh arm64|armhf DIR}
case $arch in
  arm64) triple=aarch64-linux-gnu ;;
  armhf) triple=arm-linux-gnueabihf ;;
  *) echo "make-target-sysroot.sh: ARCH must be arm64 or armhf, not '$arch'" >&2; exit 2 ;;
esac
dir=$(realpath -m "$dir")
if [ -d "$dir" ]; then
  echo "make-target-sysroot.sh: $dir exists; remove it to make it again" >&2
  exit 0
fi
if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
  echo "make-target-sysroot.sh: apt does not know $arch packages; run: dpkg --add-architecture $arch && apt-get update" >&2
  exit 2
fi

# What the firmware and its tests build with, for the target: the C and C++ runtimes, Fast DDS,
# libsodium, nlohmann-json (the actuators file), GoogleTest.
packages=(libc6-dev libstdc++-12-dev libgcc-12-dev libfastrtps-dev libfastcdr-dev libsodium-dev
          nlohmann-json3-dev libgtest-dev libssl-dev libtinyxml2-dev libfoonathan-memory-dev
          libasio-dev)

partial=$dir.partial
rm -rf "$partial"
mkdir -p "$partial/debs"
# Every dependency of them, for ARCH (architecture-independent ones come as they are).
# Architecture-independent packages (headers only, like nlohmann-json) have no :ARCH name.
# The record is read whole before it is searched: with pipefail, `apt-cache show | grep -q`
# fails when grep stops reading early and apt-cache dies of SIGPIPE, which made a header-only
# package look architecture-dependent and left it out of the sysroot.
requested=()
for package in "${packages[@]}"; do
  record=$(apt-cache show --no-all-versions "$package" 2>/dev/null) || record=""
  if grep -qx 'Architecture: all' <<< "$record"; then
    requested+=("$package")
  else
    requested+=("$package:$arch")
  fi
done
mapfile -t needed < <(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts \
    --no-breaks --no-replaces --no-enhances "${requested[@]}" 2>/dev/null |
  awk '/^[a-z0-9]/ { print $1 }' | sort -u)
echo "make-target-sysroot.sh: downloading ${#needed[@]} packages for $arch"
(cd "$partial/debs" && apt-get download -q "${needed[@]}" > /dev/null)
admindir=$partial/var/lib/dpkg
mkdir -p "$admindir/info" "$admindir/updates" "$admindir/triggers"
echo 1 > "$admindir/info/format"  # the multiarch database layout
: > "$admindir/status"
for deb in "$partial"/debs/*.deb; do
  # Only the target's own packages and architecture-independent ones belong in the sysroot.
  deb_arch=$(dpkg-deb -f "$deb" Architecture)
  [ "$deb_arch" = "$arch" ] || [ "$deb_arch" = all ] || continue
  dpkg-deb -x "$deb" "$partial"
  # Its database entry: dpkg names a Multi-Arch: same package's files PACKAGE:ARCH.*.
  name=$(dpkg-deb -f "$deb" Package)
  [ "$(dpkg-deb -f "$deb" Multi-Arch)" = same ] && name=$name:$deb_arch
  dpkg-deb -f "$deb" | sed '1a Status: install ok installed' >> "$admindir/status"
  echo >> "$admindir/status"
  dpkg-deb -c "$deb" | awk -v root="$dir" '{ path = substr($6, 2); sub(/\/$/, "", path);
                                             print (path == "" ? "/." : root path) }' \
    > "$admindir/info/$name.list"
  control=$partial/control.tmp
  rm -rf "$control" && dpkg-deb -e "$deb" "$control"
  for file in symbols shlibs; do
    [ -f "$control/$file" ] && cp "$control/$file" "$admindir/info/$name.$file"
  done
  rm -rf "$control"
done
rm -rf "$partial/debs"
# Absolute symlinks (e.g. usr/lib/TRIPLE/libfoo.so -> /lib/TRIPLE/libfoo.so.1) would point into
# the host: make them point into the sysroot.
find "$partial" -type l -lname '/*' | while read -r link; do
  target=$(readlink "$link")
  ln -sfn "$partial$target" "$link"
done
# Debian's CMake package files name their libraries by absolute /usr paths: make those
# relative to the sysroot the toolchain sets (CMAKE_SYSROOT), wherever it is.
find "$partial/usr/lib/$triple/cmake" "$partial/usr/share" -name '*.cmake' -type f -print0 2>/dev/null |
  xargs -0 -r grep -lZ '"/usr/' | xargs -0 -r sed -i 's#"/usr/#"${CMAKE_SYSROOT}/usr/#g'
# Debian 12 is merged-/usr: /lib and /bin are links into usr.
for top in lib bin sbin; do
  [ -e "$partial/$top" ] || ln -s "usr/$top" "$partial/$top"
done
for package in "${packages[@]}"; do
  grep -qx "Package: $package" "$admindir/status" || {
    echo "make-target-sysroot.sh: $package is missing from the unpacked packages" >&2
    exit 1
  }
done
DPKG_ADMINDIR=$admindir dpkg-query -S "$dir/usr/lib/$triple/libfastrtps.so.2.9" > /dev/null || {
  echo "make-target-sysroot.sh: the sysroot's dpkg database does not know libfastrtps.so.2.9" >&2
  exit 1
}
[ -f "$partial/usr/lib/$triple/libfastrtps.so" ] || {
  echo "make-target-sysroot.sh: libfastrtps.so for $arch is missing from the unpacked packages" >&2
  exit 1
}
mv "$partial" "$dir"
# The absolute links were made for the partial name; point them at the final one.
find "$dir" -type l -lname "$partial/*" | while read -r link; do
  target=$(readlink "$link")
  ln -sfn "$dir${target#"$partial"}" "$link"
done
echo "make-target-sysroot.sh: $arch sysroot in $dir ($(du -sh "$dir" | cut -f1)); use -DEP_SYSROOT=$dir"
