#!/usr/bin/env bash
# tests/vcan/run-in-vm.sh <command...>
#
# Run a host command where SocketCAN virtual buses vcan0..vcan3 are up, and exit with the
# command's exit code. Exit code 125 means the harness itself failed (message on stderr).
#
#  * If the host kernel can do vcan (the interfaces already exist, or we may create them), the
#    command runs directly on the host, after creating/upping any missing vcanN.
#  * Otherwise it boots a throw-away QEMU guest (TCG, 1 vCPU) with a pinned Debian kernel and a
#    busybox initramfs. The guest's root is the host's / over 9p, READ-ONLY; $PWD is shared
#    read-write at the same path; /tmp /run /var/tmp are empty tmpfs in the guest (host files
#    there are NOT visible). The environment is passed through. stdout+stderr of the command
#    arrive on this script's stdout; stdin is /dev/null.
#
# Environment (all optional):
#   VCAN_VM_MODE=auto|host|vm   auto (default): host if it can do vcan, else vm
#   VCAN_VM_IFACES              interfaces to bring up (default "vcan0 vcan1 vcan2 vcan3")
#   VCAN_VM_KPKG                Debian kernel package (default pinned below)
#   VCAN_VM_KDEB, VCAN_VM_BBDEB use these local .deb files instead of apt-get download
#   VCAN_VM_CACHE               cache dir (default ~/.cache/rmc-vcan-vm), ~10 MB per kernel
#   VCAN_VM_TIMEOUT             seconds before the guest is killed (default 1800)
#   VCAN_VM_MEM, VCAN_VM_CPUS   guest RAM in MB (default 1024) and vCPUs (default 1)
#   VCAN_VM_ACCEL               qemu accelerator (default tcg; this kind of host's kvm cannot boot it)
#   VCAN_VM_APPEND              extra kernel command line
#   VCAN_VM_LOG                 copy the guest serial console log here (always); on failure it is
#                               saved anyway, to $VCAN_VM_LOG or $VCAN_VM_CACHE/last-console.log
# Prerequisites: see tests/vcan/README.md.
set -euo pipefail
export PATH="$PATH:/usr/sbin:/sbin"

KPKG=${VCAN_VM_KPKG:-linux-image-6.1.0-58-amd64}  # Debian 12 "bookworm", 6.1.194-1
BBPKG=busybox-static
IFACES=${VCAN_VM_IFACES:-vcan0 vcan1 vcan2 vcan3}
CACHE_ROOT=${VCAN_VM_CACHE:-${HOME:-/root}/.cache/rmc-vcan-vm}
MODE=${VCAN_VM_MODE:-auto}
TIMEOUT=${VCAN_VM_TIMEOUT:-1800}
MODULES="virtio_pci virtio_console 9pnet_virtio 9p can-raw can-bcm can-gw vcan"

die() { echo "run-in-vm: $*" >&2; exit 125; }
[ $# -gt 0 ] || { echo "usage: $0 <command...>" >&2; exit 2; }

# ---------------------------------------------------------------------------------------------
# Host mode.
ip_link_exists() { ip link show dev "$1" >/dev/null 2>&1; }
host_can_vcan() {
  command -v ip >/dev/null 2>&1 || return 1
  local i missing=0
  for i in $IFACES; do ip_link_exists "$i" || missing=1; done
  if [ $missing = 1 ]; then
    ip link add dev rmcvcanprobe type vcan >/dev/null 2>&1 || return 1
    ip link del dev rmcvcanprobe >/dev/null 2>&1 || true
  fi
  return 0
}
host_setup() {
  local i
  for i in $IFACES; do
    ip_link_exists "$i" || ip link add dev "$i" type vcan || die "cannot create $i on the host"
    if ! ip link show dev "$i" | grep -q '[<,]UP[,>]'; then
      ip link set dev "$i" up || die "cannot bring $i up on the host"
    fi
  done
}
case $MODE in
  auto) if host_can_vcan; then MODE=host; else MODE=vm; fi ;;
  host|vm) ;;
  *) die "VCAN_VM_MODE must be auto, host or vm (got '$MODE')" ;;
esac
if [ "$MODE" = host ]; then
  host_setup
  echo "run-in-vm: host kernel has vcan; running on the host ($IFACES up)" >&2
  rc=0; "$@" || rc=$?
  exit $rc
fi

# ---------------------------------------------------------------------------------------------
# VM mode: prerequisites.
for c in qemu-system-x86_64 ip timeout bash; do
  command -v "$c" >/dev/null 2>&1 || die "'$c' not found; see tests/vcan/README.md (apt-get install --no-install-recommends qemu-system-x86 kmod iproute2)"
done
IP_BIN=$(command -v ip)
[ "$PWD" != / ] || die "refusing to share / read-write into the guest; cd elsewhere"
case $PWD in /tmp|/tmp/*|/run|/run/*|/var/tmp|/var/tmp/*)
  echo "run-in-vm: note: \$PWD is under a directory the guest replaces with tmpfs; only \$PWD itself is shared" >&2 ;;
esac

# Guest /init (busybox). Loads modules, mounts host / read-only as the new root, $PWD read-write,
# runs /run/vm/cmd.sh in a chroot with output to the virtio console, returns the exit code via /res/rc.
INIT='#!/bin/busybox sh
B=/bin/busybox R=/newroot; O=trans=virtio,version=9p2000.L,msize=262144
$B mount -t proc p /proc; $B mount -t sysfs s /sys; $B mount -t devtmpfs d /dev
for m in $($B cat /mods/order); do $B insmod /mods/$m || echo "vcan-vm: insmod $m failed"; done
$B mount -t 9p -o $O,ro hostroot $R && $B mount -t 9p -o $O res /res || echo "vcan-vm: 9p mount failed"
CWD=$($B cat /res/cwd)
$B mount -t proc p $R/proc; $B mount -t sysfs s $R/sys; $B mount -t devtmpfs d $R/dev
$B mkdir -p $R/dev/pts $R/dev/shm; $B mount -t devpts p $R/dev/pts; $B mount -t tmpfs t $R/dev/shm
$B ln -s /proc/self/fd $R/dev/fd; for n in 0:stdin 1:stdout 2:stderr; do $B ln -s /proc/self/fd/${n%:*} $R/dev/${n#*:}; done
for d in /tmp /run /var/tmp; do $B mount -t tmpfs t $R$d; done
$B mkdir -p $R/run/vm $R$CWD; $B mount --bind /res $R/run/vm
$B mount -t 9p -o $O cwd $R$CWD || echo "vcan-vm: cwd mount failed"
$B ip link set lo up; exec 3<>/dev/hvc0; $B stty -onlcr <&3
$B chroot $R /bin/bash /run/vm/cmd.sh </dev/null >&3 2>&3; echo $? > /res/rc
$B umount $R$CWD /res 2>/dev/null; $B sync; $B poweroff -f
'
KEY=$(printf '%s\n' "$KPKG" "$MODULES" "$INIT" "${VCAN_VM_KDEB:-}" | sha256sum | cut -c1-12)
CACHE=$CACHE_ROOT/$KPKG-$KEY

# ---------------------------------------------------------------------------------------------
# One-time setup: kernel + initramfs into $CACHE (download ~75 MB, keeps ~10 MB).
build_image() (
  set -euo pipefail
  for c in apt-get dpkg depmod modprobe gzip sha256sum; do
    command -v "$c" >/dev/null 2>&1 || die "'$c' not found (needed once to build the guest image); see tests/vcan/README.md"
  done
  T=$(mktemp -d "$CACHE_ROOT/.build.XXXXXX"); trap 'rm -rf "$T"' EXIT; cd "$T"
  echo "run-in-vm: building guest image for $KPKG in $CACHE (one-time)" >&2
  if [ -n "${VCAN_VM_KDEB:-}" ]; then cp "$VCAN_VM_KDEB" kernel.deb; fi
  if [ -n "${VCAN_VM_BBDEB:-}" ]; then cp "$VCAN_VM_BBDEB" busybox.deb; fi
  want=(); [ -e kernel.deb ] || want+=("$KPKG"); [ -e busybox.deb ] || want+=("$BBPKG")
  if [ ${#want[@]} -gt 0 ]; then
    mkdir dl
    (cd dl && apt-get download -q "${want[@]}") >apt.log 2>&1 || {
      cat apt.log >&2
      die "apt-get download ${want[*]} failed. Run 'apt-get update'; if $KPKG is no longer offered,
set VCAN_VM_KPKG to one that is (apt-cache depends linux-image-amd64), or VCAN_VM_KDEB=/path/to/linux-image-*.deb"
    }
    for f in dl/*.deb; do case $f in dl/linux-image-*) mv "$f" kernel.deb ;; *) mv "$f" busybox.deb ;; esac; done
  fi
  dpkg -x kernel.deb k; dpkg -x busybox.deb bb
  KV=$(ls k/lib/modules) || die "no modules in the kernel package"
  [ -x bb/bin/busybox ] || die "busybox-static package has no bin/busybox"
  depmod -b "$PWD/k" "$KV"
  mkdir -p i/bin i/mods i/proc i/sys i/dev i/newroot i/res; cp bb/bin/busybox i/bin/
  MODS=$(for m in $MODULES; do modprobe -d "$PWD/k" -S "$KV" --show-depends "$m" || die "module $m not in $KPKG"; done \
         | awk '$1=="insmod"{print $2}' | awk '!s[$0]++')
  for f in $MODS; do cp "$f" i/mods/; basename "$f" >> i/mods/order; done
  printf '%s' "$INIT" > i/init; chmod +x i/init
  (cd i && find . | ../bb/bin/busybox cpio -o -H newc 2>/dev/null | gzip -1) > initrd.gz
  cp k/boot/vmlinuz-* vmlinuz
  mkdir -p "$CACHE.new"; mv vmlinuz initrd.gz "$CACHE.new/"; echo "$KPKG $KV" > "$CACHE.new/kernel"
  rm -rf "$CACHE"; mv "$CACHE.new" "$CACHE"
  # Drop images of the same kernel built by older versions of this script.
  for d in "$CACHE_ROOT/$KPKG"-*; do [ "$d" = "$CACHE" ] || [ ! -s "$d/initrd.gz" ] || rm -rf "$d"; done
)
if [ ! -s "$CACHE/initrd.gz" ]; then
  mkdir -p "$CACHE_ROOT" || die "cannot create cache dir $CACHE_ROOT"
  exec 9>"$CACHE_ROOT/.lock"
  command -v flock >/dev/null 2>&1 && flock 9
  if [ ! -s "$CACHE/initrd.gz" ]; then build_image || exit 125; fi
  exec 9>&-
fi

# ---------------------------------------------------------------------------------------------
# Boot.
RES=$(mktemp -d); trap 'rm -rf "$RES"' EXIT
pwd > "$RES/cwd"
{ export -p | grep -vE '^declare -x (PWD|OLDPWD|SHLVL|_)='
  printf 'cd %q || { echo "run-in-vm: guest cannot cd to $PWD"; exit 125; }\n' "$PWD"
  # One `ip -batch` process: every process start in the guest costs 0.3-2 s.
  echo "for i in $IFACES; do echo \"link add dev \$i type vcan\"; echo \"link set dev \$i up\"; done \\"
  echo "  | $IP_BIN -batch - || { echo 'run-in-vm: guest vcan setup failed'; exit 125; }"
  printf '%q ' "$@"; echo; } > "$RES/cmd.sh"
FS=security_model=none,multidevs=remap
qrc=0
timeout -k 10 "$TIMEOUT" qemu-system-x86_64 -accel "${VCAN_VM_ACCEL:-tcg}" -cpu max -smp "${VCAN_VM_CPUS:-1}" \
  -m "${VCAN_VM_MEM:-1024}" -nodefaults -display none -no-reboot -net none -serial file:"$RES/console.log" \
  -device virtio-serial-pci -chardev stdio,id=o -device virtconsole,chardev=o \
  -kernel "$CACHE/vmlinuz" -initrd "$CACHE/initrd.gz" \
  -append "console=ttyS0 quiet loglevel=1 panic=-1 mitigations=off ${VCAN_VM_APPEND:-}" \
  -fsdev local,id=r,path=/,readonly=on,$FS -device virtio-9p-pci,fsdev=r,mount_tag=hostroot \
  -fsdev local,id=s,path="$RES",$FS -device virtio-9p-pci,fsdev=s,mount_tag=res \
  -fsdev local,id=c,path="$PWD",$FS -device virtio-9p-pci,fsdev=c,mount_tag=cwd </dev/null || qrc=$?

save_log() {
  local dst=${VCAN_VM_LOG:-$CACHE_ROOT/last-console.log}
  mkdir -p "$(dirname "$dst")" 2>/dev/null || true
  cp "$RES/console.log" "$dst" 2>/dev/null && echo "run-in-vm: guest console log saved to $dst" >&2
}
[ -z "${VCAN_VM_LOG:-}" ] || cp "$RES/console.log" "$VCAN_VM_LOG" 2>/dev/null || true
if [ ! -s "$RES/rc" ]; then
  tail -n 30 "$RES/console.log" >&2 2>/dev/null || true
  if [ $qrc = 124 ] || [ $qrc = 137 ]; then
    echo "run-in-vm: guest timed out after ${TIMEOUT}s (VCAN_VM_TIMEOUT) and was killed" >&2
  else
    echo "run-in-vm: guest gave no exit code (qemu exit $qrc: crash, panic or boot failure)" >&2
  fi
  save_log; exit 125
fi
rc=$(cat "$RES/rc")
[ "$rc" != 125 ] || save_log
exit "$rc"
