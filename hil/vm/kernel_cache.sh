# The guest's kernel and initramfs, cached: Debian's kernel fetched once (apt-get download,
# unpacked with dpkg-deb, nothing installed), or a kernel cached earlier, or the host's /boot
# kernel; the modules the guest needs copied beside it; the initramfs built around
# hil/vm/guest_init.sh, rebuilt only when what goes in changes. Sourced by hil/vm/run, which
# sets CACHE, MODULES, BUSYBOX, MODPROBE, DEPMOD, CPIO, GUEST_INIT and say/fail/now/secs.
# shellcheck shell=bash

# Downloads Debian's kernel package into the cache and unpacks it; prints the unpacked root.
fetch_debian_kernel() {  # $1 = kernel version (6.1.0-NN-amd64); runs under the lock
  local kver=$1 dir=$CACHE/download-$1
  rm -rf "$dir"; mkdir -p "$dir"
  say "first use of kernel $kver: downloading linux-image-$kver (apt-get download, ~70 MB)"
  if ! ( cd "$dir" && apt-get download "linux-image-$kver" ) > "$CACHE/apt.log" 2>&1 ||
     ! dpkg-deb -x "$dir"/linux-image-*.deb "$dir/root" >> "$CACHE/apt.log" 2>&1 ||
     ! rm -f "$dir"/linux-image-*.deb ||
     # the package ships no modules.dep (its postinst runs depmod): make one for modprobe -d
     ! "$DEPMOD" -b "$dir/root" "$kver" >> "$CACHE/apt.log" 2>&1; then
    rm -rf "$dir"; return 1
  fi
  echo "$dir/root"
}

# Copies the kernel and the modules /init needs (uncompressed, dependency order) from a root
# (an unpacked package, or / for the host's /boot kernel) into $CACHE/$kver. Runs under the lock.
cache_kernel() {  # $1 = kver, $2 = root
  local kver=$1 root=$2 kdir=$CACHE/$1 tmp m opt ko name
  tmp=$(mktemp -d "$CACHE/.kernel-$kver.XXXXXX"); chmod 755 "$tmp"
  mkdir -p "$tmp/modules"
  [ -r "$root/boot/vmlinuz-$kver" ] || { rm -rf "$tmp"; return 1; }
  cp "$root/boot/vmlinuz-$kver" "$tmp/vmlinuz"
  : > "$tmp/modules.list"
  for m in $MODULES; do
    opt=; case $m in \?*) opt='?'; m=${m#?} ;; esac
    local deps
    if ! deps=$("$MODPROBE" -d "$root" -S "$kver" --show-depends "$m" 2>/dev/null); then
      [ -n "$opt" ] && continue
      say "kernel $kver has no module $m"; rm -rf "$tmp"; return 1
    fi
    # 'builtin X' lines need nothing; 'insmod /path/X.ko[.xz|.zst|.gz] [params]' lines are copied
    while read -r word ko _; do
      [ "$word" = insmod ] || continue
      name=${ko##*/}
      case $name in
        *.ko.xz) name=${name%.xz}; [ -e "$tmp/modules/$name" ] || xz -dc "$ko" > "$tmp/modules/$name" ;;
        *.ko.zst) name=${name%.zst}; [ -e "$tmp/modules/$name" ] || zstd -qdc "$ko" > "$tmp/modules/$name" ;;
        *.ko.gz) name=${name%.gz}; [ -e "$tmp/modules/$name" ] || gzip -dc "$ko" > "$tmp/modules/$name" ;;
        *) [ -e "$tmp/modules/$name" ] || cp "$ko" "$tmp/modules/$name" ;;
      esac || { rm -rf "$tmp"; return 1; }
      # an optional module's own dependencies stay optional too
      grep -qx -e "$name" -e "?$name" "$tmp/modules.list" || echo "$opt$name" >> "$tmp/modules.list"
    done <<< "$deps"
  done
  # Under TCG the bzImage's xz decompression stub alone costs ~3 s of boot, so extract the
  # uncompressed ELF vmlinux and boot it through its PVH entry point. On failure boot the bzImage.
  if command -v python3 > /dev/null; then
    python3 - "$tmp/vmlinuz" "$tmp/vmlinux" <<'PY' 2>/dev/null || rm -f "$tmp/vmlinux"
import lzma, sys
d = open(sys.argv[1], 'rb').read()
out = lzma.LZMADecompressor(format=lzma.FORMAT_XZ).decompress(d[d.find(b'\xfd7zXZ\x00'):])
assert out[:4] == b'\x7fELF'
open(sys.argv[2], 'wb').write(out)
PY
  fi
  if [ ! -s "$tmp/vmlinux" ] && command -v xz > /dev/null; then
    local off
    off=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$tmp/vmlinuz" 2>/dev/null | head -1 | cut -d: -f1 || true)
    if [ -n "$off" ]; then
      tail -c +$((off + 1)) "$tmp/vmlinuz" | xz -dcq 2>/dev/null > "$tmp/vmlinux" || true
      [ "$(head -c 4 "$tmp/vmlinux" | od -An -tx1 | tr -d ' ')" = 7f454c46 ] || rm -f "$tmp/vmlinux"
    fi
  fi
  echo "$root" > "$tmp/source"
  echo "$MODULES" > "$tmp/modules.wanted"
  rm -rf "$kdir"; mv "$tmp" "$kdir"
}

# The concrete kernel package linux-image-amd64 depends on now: prints e.g. 6.1.0-58-amd64.
resolve_debian_kernel() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    sed -n 's/^ *Depends: linux-image-\([0-9][^ ]*-amd64\)$/\1/p' | head -1
}
# A machine without package lists (or with stale ones) cannot resolve or fetch the kernel:
# refresh them once, as root only (as apt-get would need anyway).
apt_refreshed=0
refresh_apt_lists() {
  [ "$apt_refreshed" = 0 ] && [ "$(id -u)" = 0 ] && command -v apt-get > /dev/null || return 1
  apt_refreshed=1
  say "refreshing the package lists (apt-get update) to find Debian's kernel"
  apt-get update -qq > /dev/null 2>&1
}

# The initramfs of the kernel cached in $1: static busybox, the modules, modules.list and
# /init; named by a hash of what goes in. Sets INITRD. Runs under the lock.
build_initramfs() {  # $1 = the kernel's cache dir
  local kdir=$1
  # the base initramfs: named by a hash of what goes in, rebuilt only when that changes
  local hash
  hash=$( { cat "$GUEST_INIT" "$kdir/modules.list"; sha256sum < "$BUSYBOX"; } | sha256sum | cut -c1-16)
  INITRD=$kdir/initramfs-$hash.cpio.gz
  if [ ! -s "$INITRD" ]; then
    local r a
    r=$(mktemp -d "$CACHE/.initramfs.XXXXXX")
    mkdir -p "$r/bin" "$r/dev" "$r/proc" "$r/sys" "$r/modules"
    cp "$BUSYBOX" "$r/bin/busybox"
    # NB: --list contains "busybox" itself; linking that one would replace the binary by a loop
    for a in $("$BUSYBOX" --list); do
      [ "$a" = busybox ] || [ -e "$r/bin/$a" ] || ln -s busybox "$r/bin/$a"
    done
    cp "$kdir"/modules/*.ko "$r/modules/"
    cp "$kdir/modules.list" "$r/modules.list"
    cp "$GUEST_INIT" "$r/init"; chmod 755 "$r/init"
    ( cd "$r" && find . | LC_ALL=C sort | "$CPIO" -o -H newc --quiet ) | gzip -1 > "$INITRD.tmp"
    rm -rf "$r"
    find "$kdir" -maxdepth 1 -name 'initramfs-*.cpio.gz' ! -name "${INITRD##*/}" -delete
    mv "$INITRD.tmp" "$INITRD"
  fi
}

# Sets KVER, KERNEL, INITRD (and KERNEL_NOTE) from the cache, filling it first if needed.
prepare() {
  local lock=$CACHE/lock want='' k root t0
  exec 9> "$lock"
  flock 9
  t0=$(now)
  # which kernel: EP_VM_KVER, else the one linux-image-amd64 depends on right now
  if [ -n "${EP_VM_KVER:-}" ]; then want=$EP_VM_KVER
  elif [ -s "$CACHE/kernel-choice" ] && [ -n "$(find "$CACHE/kernel-choice" -mmin -1440)" ]; then
    # apt-cache costs ~2 s (Debian's container images keep no pkgcache.bin): ask once a day
    want=$(cat "$CACHE/kernel-choice")
  elif command -v apt-cache > /dev/null; then
    want=$(resolve_debian_kernel)
    if [ -z "$want" ] && refresh_apt_lists; then want=$(resolve_debian_kernel); fi
    if [ -n "$want" ]; then echo "$want" > "$CACHE/kernel-choice"; fi
  fi
  KVER=
  # A kernel cached for another module list is cached again (fetched once more).
  if [ -n "$want" ] && [ -s "$CACHE/$want/modules.list" ] &&
     [ "$(cat "$CACHE/$want/modules.wanted" 2>/dev/null)" = "$MODULES" ]; then KVER=$want
  elif [ -n "$want" ] && command -v apt-get > /dev/null && command -v dpkg-deb > /dev/null \
       && { root=$(fetch_debian_kernel "$want") ||
            { [ -z "${EP_VM_KVER:-}" ] && refresh_apt_lists && want=$(resolve_debian_kernel) &&
              [ -n "$want" ] && echo "$want" > "$CACHE/kernel-choice" &&
              root=$(fetch_debian_kernel "$want"); }; } \
       && cache_kernel "$want" "$root"; then
    KVER=$want; rm -rf "$CACHE/download-$want"
    say "kernel $KVER cached in $CACHE/$KVER ($(secs "$t0" "$(now)") s)"
    # kernels fetched earlier are superseded (a running VM keeps its open files)
    for k in "$CACHE"/*/source; do
      [ -e "$k" ] && [ "${k%/source}" != "$CACHE/$KVER" ] && grep -q "^$CACHE/download-" "$k" &&
        rm -rf "${k%/source}"
    done
  else
    [ -n "$want" ] && rm -rf "$CACHE/download-$want"
    # offline or not Debian: a kernel cached earlier, else the host's own /boot kernel
    for k in $(ls -1t "$CACHE"/*/modules.list 2>/dev/null | sed 's|/modules.list$||; s|.*/||'); do
      [ -n "${EP_VM_KVER:-}" ] && [ "$k" != "$EP_VM_KVER" ] && continue
      KVER=$k; break
    done
    if [ -z "$KVER" ]; then
      for k in $(ls -1 /boot 2>/dev/null | sed -n 's/^vmlinuz-//p' | sort -rV); do
        [ -n "${EP_VM_KVER:-}" ] && [ "$k" != "$EP_VM_KVER" ] && continue
        [ -d "/lib/modules/$k" ] && cache_kernel "$k" / 2>/dev/null && { KVER=$k; break; }
      done
    fi
    if [ -z "$KVER" ]; then
      [ -s "$CACHE/apt.log" ] && sed 's/^/vm: apt: /' "$CACHE/apt.log" | tail -n 3 >&2
      fail "no kernel: could not download linux-image-${want:-amd64} (apt-get download; try apt-get update) and none is cached in $CACHE or usable in /boot"
    fi
    [ -n "$want" ] && [ "$KVER" != "$want" ] && say "using cached kernel $KVER (could not get $want)"
  fi
  local kdir=$CACHE/$KVER
  KERNEL=$kdir/vmlinuz; KERNEL_NOTE=bzImage
  [ -s "$kdir/vmlinux" ] && { KERNEL=$kdir/vmlinux; KERNEL_NOTE=vmlinux; }

  build_initramfs "$kdir"
  flock -u 9; exec 9>&-
}

