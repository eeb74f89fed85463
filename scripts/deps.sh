#!/usr/bin/env bash
# Installs the Debian 12 packages a command needs, idempotently: packages that
# are already installed are skipped, apt-get runs only when something is missing.
# Usage: scripts/deps.sh main|test|cross
set -euo pipefail
what=${1:-test}
if [ "$what" = cross ]; then
  exec "$(dirname "$0")/../toolchain/cross-deps.sh"
fi
pkgs=(build-essential cmake ninja-build pkg-config libeigen3-dev liburdfdom-dev
      libyaml-cpp-dev libmujoco-dev gnuplot-nox)
if [ "$what" = test ]; then
  pkgs+=(libgtest-dev libgmock-dev libbenchmark-dev libdart-dev libdart-utils-urdf-dev
         libalglib-dev valgrind file
         qemu-system-x86 busybox-static cpio can-utils iproute2 clang libclang-rt-14-dev)
fi
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
