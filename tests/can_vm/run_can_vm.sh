#!/usr/bin/env bash
# tests/can_vm — boots Debian 12's own kernel (linux-image-amd64) under
# qemu-system-x86_64 (TCG; KVM when /dev/kvm is writable and the CPU shows vmx / svm,
# WBC_VM_ACCEL=tcg|kvm to choose) with a busybox-static
# initramfs, brings up vcan0 (CAN FD, MTU 72) and vcan1 (classic, MTU 16), loads
# uinput + joydev (virtual joysticks appear as /dev/input/js*), runs
# every statically linked guest test given on the command line inside the guest
# and checks the result line each one prints through the serial console.
#
# Room: tests (host script run by CTest). Touches only --cache and --work.
#
# Usage: run_can_vm.sh --cache DIR --work DIR [--timeout S] [--host-bin PATH]... GUEST_EXE...
#   --cache DIR     kernel + CAN modules, fetched once with `apt-get download` (build tree)
#   --work DIR      scratch: initramfs tree, console log
#   --timeout S     wall-clock limit of the VM run [s] (default 180)
#   --host-bin PATH a dynamically linked host tool (e.g. candump) copied into the
#                   guest's /usr/bin with the shared libraries `ldd` names
# Exit: 0 all guest tests passed; 1 a guest test failed, the guest did not report
# (timeout, panic) or the kernel could not be fetched; 77 qemu-system-x86_64 is not
# installed (CTest SKIP_RETURN_CODE; scripts/deps.sh test installs it).
set -euo pipefail

cache="" work="" timeout_s=180
host_bins=() guests=()
while [ $# -gt 0 ]; do
  case "$1" in
    --cache) cache=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --host-bin) host_bins+=("$2"); shift 2 ;;
    --*) echo "run_can_vm: unknown option $1" >&2; exit 1 ;;
    *) guests+=("$1"); shift ;;
  esac
done
if [ -z "$cache" ] || [ -z "$work" ] || [ ${#guests[@]} -eq 0 ]; then
  echo "run_can_vm: usage: --cache DIR --work DIR GUEST_EXE..." >&2
  exit 1
fi

if ! command -v qemu-system-x86_64 >/dev/null 2>&1; then
  echo "SKIP: qemu-system-x86_64 is not installed (scripts/deps.sh test installs qemu-system-x86)"
  exit 77
fi
for tool in cpio gzip dpkg-deb apt-get; do
  command -v "$tool" >/dev/null 2>&1 || { echo "FAIL: $tool is not installed" >&2; exit 1; }
done
busybox=/bin/busybox
if ! [ -x "$busybox" ] || ! LC_ALL=C file -b "$busybox" 2>/dev/null | grep -q "statically linked"; then
  echo "FAIL: $busybox is not a static busybox (install busybox-static)" >&2
  exit 1
fi
for g in "${guests[@]}"; do
  [ -x "$g" ] || { echo "FAIL: guest test $g is not an executable" >&2; exit 1; }
  if ! LC_ALL=C file -b "$g" | grep -qE "statically linked|static-pie linked"; then
    echo "FAIL: guest test $g is not statically linked" >&2
    exit 1
  fi
done

# ---- the kernel and its CAN modules, cached in the build tree ----
mods=(drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko net/can/can.ko net/can/can-raw.ko
      drivers/input/misc/uinput.ko drivers/input/joydev.ko
      drivers/net/can/sja1000/sja1000.ko drivers/net/can/sja1000/kvaser_pci.ko)
mkdir -p "$cache"
have_kernel() {
  [ -f "$cache/vmlinuz" ] || return 1
  for m in "${mods[@]}"; do [ -f "$cache/modules/$(basename "$m")" ] || return 1; done
}
if ! have_kernel; then
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
  if [ -z "$pkg" ] && [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq >/dev/null 2>&1 || true
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
  fi
  if [ -z "$pkg" ]; then
    echo "FAIL: apt-cache cannot resolve linux-image-amd64 (run apt-get update)" >&2
    exit 1
  fi
  echo "run_can_vm: fetching $pkg (apt-get download) into $cache"
  dl="$cache/download"
  rm -rf "$dl" && mkdir -p "$dl"
  if ! (cd "$dl" && apt-get download "$pkg" >"$dl/apt.log" 2>&1); then
    # stale package lists name a kernel the mirror no longer has: refresh once, re-resolve
    if [ "$(id -u)" -eq 0 ] && apt-get update -qq >/dev/null 2>&1; then
      pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
      echo "run_can_vm: retrying with $pkg after apt-get update"
    fi
    if [ -z "$pkg" ] || ! (cd "$dl" && apt-get download "$pkg" >"$dl/apt.log" 2>&1); then
      cat "$dl/apt.log" >&2
      echo "FAIL: apt-get download ${pkg:-linux-image-amd64} failed" >&2
      exit 1
    fi
  fi
  deb=$(ls "$dl"/*.deb)
  x="$dl/x"
  mkdir -p "$x"
  patterns=('./boot/vmlinuz-*')
  for m in "${mods[@]}"; do patterns+=("./lib/modules/*/kernel/$m"); done
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$x" --wildcards "${patterns[@]}"
  rm -rf "$cache/modules" && mkdir -p "$cache/modules"
  for m in "${mods[@]}"; do
    src=$(ls "$x"/lib/modules/*/kernel/"$m" 2>/dev/null | head -n1)
    [ -n "$src" ] || { echo "FAIL: $m not in $pkg" >&2; exit 1; }
    cp "$src" "$cache/modules/"
  done
  cp "$(ls "$x"/boot/vmlinuz-* | head -n1)" "$cache/vmlinuz.tmp"
  mv "$cache/vmlinuz.tmp" "$cache/vmlinuz"  # last: a half-fetched cache is never "complete"
  echo "$pkg $(dpkg-deb -f "$deb" Version)" >"$cache/kernel.txt"
  rm -rf "$dl"
fi
echo "run_can_vm: kernel $(cat "$cache/kernel.txt" 2>/dev/null || echo '?')"

# ---- the initramfs ----
root="$work/root"
rm -rf "$root" && mkdir -p "$root"/{bin,sbin,proc,sys,dev,tmp,tests,lib/modules,usr/bin}
cp "$busybox" "$root/bin/busybox"
for a in sh mount insmod ip poweroff echo cat sleep mkdir ls basename uname dmesg; do
  ln -s busybox "$root/bin/$a"
done
cp "$cache"/modules/*.ko "$root/lib/modules/"
i=0
for g in "${guests[@]}"; do
  i=$((i + 1))
  cp "$g" "$root/tests/$(printf '%02d' $i)-$(basename "$g")"
done
# iproute2's ip (busybox's cannot configure CAN bit timing)
iproute_ip=$(command -v ip || true)
[ -n "$iproute_ip" ] && host_bins+=("$(readlink -f "$iproute_ip")")
for h in "${host_bins[@]}"; do
  cp "$h" "$root/usr/bin/"
  # the loader and libraries the tool needs, at the same paths as on the host
  for lib in $(ldd "$h" | awk '{for (i = 1; i <= NF; ++i) if ($i ~ /^\//) print $i}'); do
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done
done
cat >"$root/init" <<'INIT'
#!/bin/sh
export PATH=/bin:/usr/bin GTEST_COLOR=no
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev 2>/dev/null
echo "WBC_VM_BOOTED $(uname -r)"
ok=1
for m in can-dev vcan can can-raw uinput joydev sja1000 kvaser_pci; do
  insmod /lib/modules/$m.ko || { echo "WBC_VM_ERROR insmod $m"; ok=0; }
done
# can0, can1: two emulated Kvaser PCIcan (SJA1000) controllers on one qemu CAN bus,
# driven by the kernel's real sja1000 driver; bit rate set with iproute2's ip
if [ -x /usr/bin/ip ]; then
  for c in can0 can1; do
    /usr/bin/ip link set $c type can bitrate 1000000 && ip link set up $c || { echo "WBC_VM_ERROR $c set-up"; ok=0; }
  done
else
  echo "WBC_VM_ERROR iproute2 ip not in the guest (run_can_vm.sh copies /bin/ip)"; ok=0
fi
ip link add dev vcan0 type vcan && ip link set vcan0 mtu 72 && ip link set up vcan0 || ok=0
ip link add dev vcan1 type vcan && ip link set vcan1 mtu 16 && ip link set up vcan1 || ok=0
[ $ok = 1 ] || echo "WBC_VM_ERROR vcan set-up failed"
if [ $ok = 1 ]; then
  for t in /tests/*; do
    name=$(basename "$t")
    echo "WBC_VM_START ${name#??-}"
    "$t"
    echo "WBC_VM_RESULT ${name#??-} rc=$?"
  done
fi
echo "WBC_VM_DONE"
poweroff -f
INIT
chmod +x "$root/init"
initrd="$work/initrd.cpio.gz"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$initrd"

# ---- boot ----
log="$work/console.log"
accel=(-accel tcg)
# KVM only where the CPU shows hardware virtualisation (vmx / svm): a machine of this
# workplace had a writable /dev/kvm whose vCPU never ran (qemu spun 240 s in the kernel, no
# console output); TCG boots there. WBC_VM_ACCEL=tcg|kvm overrides the choice.
if [ -w /dev/kvm ] && grep -qwE 'vmx|svm' /proc/cpuinfo; then accel=(-accel kvm -accel tcg); fi
case "${WBC_VM_ACCEL:-}" in
  "") ;;
  tcg) accel=(-accel tcg) ;;
  kvm) accel=(-accel kvm) ;;
  *) echo "run_can_vm: WBC_VM_ACCEL must be tcg or kvm, got '${WBC_VM_ACCEL}'" >&2; exit 1 ;;
esac
echo "run_can_vm: booting (${accel[*]}), console log $log"
start=$(date +%s.%N)
set +e
timeout --kill-after=5 "$timeout_s" qemu-system-x86_64 "${accel[@]}" -m 512 -smp 1 \
  -nodefaults -no-reboot -display none -serial stdio -monitor none \
  -object can-bus,id=canbus0 -device kvaser_pci,canbus=canbus0 -device kvaser_pci,canbus=canbus0 \
  -kernel "$cache/vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 panic=-1 loglevel=3 rdinit=/init" </dev/null >"$log" 2>&1
qrc=$?
set -e
end=$(date +%s.%N)
tr -d '\r' <"$log" >"$log.txt"
cat "$log.txt"
echo "run_can_vm: VM ran $(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.1f", b - a}') s (qemu exit $qrc)"

fail=0
if [ $qrc -eq 124 ] || [ $qrc -eq 137 ]; then
  echo "FAIL: the VM did not finish within ${timeout_s} s" >&2
  fail=1
fi
if ! grep -q '^WBC_VM_DONE' "$log.txt"; then
  echo "FAIL: the guest did not report WBC_VM_DONE (boot failure, panic or hang)" >&2
  fail=1
fi
if grep -q '^WBC_VM_ERROR' "$log.txt"; then
  echo "FAIL: guest set-up error: $(grep '^WBC_VM_ERROR' "$log.txt" | tr '\n' ' ')" >&2
  fail=1
fi
for g in "${guests[@]}"; do
  n=$(basename "$g")
  line=$(grep "^WBC_VM_RESULT $n " "$log.txt" || true)
  if [ -z "$line" ]; then
    echo "FAIL: guest test $n did not report" >&2
    fail=1
  elif [ "$line" != "WBC_VM_RESULT $n rc=0" ]; then
    echo "FAIL: guest test $n: $line" >&2
    fail=1
  else
    echo "run_can_vm: guest test $n passed"
  fi
done
exit $fail
