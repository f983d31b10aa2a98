#!/usr/bin/env bash
# Installs what the aarch64 cross build of material/ and its tests needs, from Debian 12's own
# packages: the cross compiler, qemu-user (qemu-aarch64), Highway for arm64, and the header-only
# GLM and Catch2 (v2). Idempotent: installs only what is missing, and runs apt-get update only
# when it has something to install. Needs root or sudo.
set -euo pipefail

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi

# Packages and the file each one provides, to tell whether it is there already.
need=()
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "[arm64] adding the arm64 dpkg architecture"
  $SUDO dpkg --add-architecture arm64
  updated_arch=1
fi
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
for pkg in crossbuild-essential-arm64 qemu-user libhwy-dev:arm64 libglm-dev catch2 pkg-config cmake; do
  have "$pkg" || need+=("$pkg")
done

if [[ ${#need[@]} -eq 0 ]]; then
  echo "[arm64] everything is installed"
  exit 0
fi
echo "[arm64] installing: ${need[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
command -v qemu-aarch64 >/dev/null || { echo "[arm64] qemu-aarch64 missing after install" >&2; exit 1; }
command -v aarch64-linux-gnu-g++ >/dev/null || { echo "[arm64] aarch64-linux-gnu-g++ missing" >&2; exit 1; }
