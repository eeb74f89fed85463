#!/usr/bin/env bash
# Installs what the aarch64 cross build needs (toolchain/cross-test.sh), idempotently.
# Called as `scripts/deps.sh cross`. Nothing is downloaded when everything is there.
#
#  - Debian's cross compiler and qemu-user, and GoogleTest for arm64 through multiarch
#    (libgtest-dev is Multi-Arch: same, so the arm64 copy sits beside the host one).
#  - yaml-cpp and ALGLIB for arm64: their -dev packages are NOT co-installable with the
#    host ones (installing libyaml-cpp-dev:arm64 removes libyaml-cpp-dev:amd64 and breaks
#    the host build), so their .debs are fetched with `apt-get download` and unpacked
#    (dpkg -x, no maintainer scripts) into a private target root, $WBC_CROSS_DEPS_DIR
#    (default /opt/wbc-cross/aarch64-linux-gnu), which the toolchain file searches.
set -euo pipefail
root=${WBC_CROSS_DEPS_DIR:-/opt/wbc-cross/aarch64-linux-gnu}
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo

updated=0
apt_update() { if [ $updated = 0 ]; then $SUDO apt-get update -qq; updated=1; fi; }

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "cross-deps: adding dpkg architecture arm64"
  $SUDO dpkg --add-architecture arm64
  apt_update
fi

pkgs=(crossbuild-essential-arm64 qemu-user file libgtest-dev:arm64)
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "cross-deps: installing ${missing[*]}"
  apt_update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Unpacked into the private root: -dev package + the runtime library it depends on.
debs=(libyaml-cpp-dev:arm64 libyaml-cpp0.7:arm64 libalglib-dev:arm64 libalglib3.19:arm64)
stamp="$root/.wbc-cross-deps"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "${debs[*]}" ]; then
  echo "cross-deps: unpacking ${debs[*]} into $root"
  apt_update
  tmp=$(mktemp -d)
  chmod 777 "$tmp"  # apt's _apt user downloads into it
  (cd "$tmp" && apt-get download -qq "${debs[@]}")
  $SUDO mkdir -p "$root"
  for d in "$tmp"/*.deb; do $SUDO dpkg -x "$d" "$root"; done
  rm -rf "$tmp"
  echo "${debs[*]}" | $SUDO tee "$stamp" >/dev/null
fi
