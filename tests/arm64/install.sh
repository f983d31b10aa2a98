#!/usr/bin/env bash
# Installs what the aarch64 cross build needs, from Debian 12's own packages: the cross
# compiler, qemu-user (qemu-aarch64), the arm64 builds of Highway, Embree, oneTBB, OpenImageIO,
# tinygltf and stb (dpkg --add-architecture arm64), and the host's architecture-independent or
# header-only GLM, Catch2 (v2), CLI11 and nlohmann-json. Idempotent: installs only what is
# missing, and runs apt-get update only when it has something to install. Needs root or sudo.
#
# By default it installs what material/ and its tests need (cross compiler, qemu, Highway,
# GLM, Catch2: test-arm64.sh's material-only build); WETCLOTH_ARM64_ENGINE=1 adds the engine's
# and the app's dependencies, for a cross build of the whole project (docs/porting.md), which
# test-arm64.sh also builds unless WETCLOTH_ARM64_ENGINE=0. The arm64 libraries of a
# "Multi-Arch: same" package must have the host's version, so apt-get may upgrade a host
# package to the newest Debian 12 update while installing its arm64 twin (libc6, libpq5...);
# it never removes one (see below).
#
# One part cannot be installed beside the host's packages: OpenImageIO's arm64 build depends
# (through OpenCV's image codecs) on GDAL, whose library packages are "Multi-Arch: none", so
# dpkg would remove the host's OpenImageIO (and the x86 build with it) to install them (apt-get
# -s install libopenimageio-dev:arm64 lists the removals: the packages of $private below).
# Those are downloaded instead and unpacked with dpkg-deb into a private sysroot,
# $WETCLOTH_ARM64_SYSROOT (default build/arm64-sysroot), which cmake/aarch64-linux-gnu.cmake
# searches and the executables' run path names; their dependencies, which can be installed
# beside the host's, are installed through apt-get as usual. The install refuses to go on if
# apt-get would remove any host package.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
sysroot=${WETCLOTH_ARM64_SYSROOT:-$root/build/arm64-sysroot}
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "[arm64] adding the arm64 dpkg architecture"
  $SUDO dpkg --add-architecture arm64
fi
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
updated=0
update_once() { [[ $updated == 1 ]] || $SUDO apt-get update -qq; updated=1; }

base=(crossbuild-essential-arm64 qemu-user libhwy-dev:arm64 libglm-dev catch2 pkg-config cmake)
engine=(libembree-dev:arm64 libtbb-dev:arm64 libtinygltf-dev:arm64 libstb-dev:arm64
        libcli11-dev nlohmann-json3-dev)
private=(libopenimageio-dev libopenimageio2.4 libopencv-videoio406 libopencv-imgcodecs406 libgdal32
         gdal-plugins libarmadillo11 libhdf4-0-alt libogdi4.1)
material_only=1
[[ ${WETCLOTH_ARM64_ENGINE:-0} == 1 ]] && material_only=0
want=("${base[@]}")
[[ $material_only == 1 ]] || want+=("${engine[@]}")

need=()
for pkg in "${want[@]}"; do
  have "$pkg" || need+=("$pkg")
done
need_private=0
[[ $material_only == 1 || -f $sysroot/.complete ]] || need_private=1
if [[ ${#need[@]} -eq 0 && $need_private == 0 ]]; then
  echo "[arm64] everything is installed"
  exit 0
fi
update_once

# apt-get install, refusing anything that would remove a host package.
install_keeping_host() {
  local removals
  removals=$(apt-get install -s --no-install-recommends "$@" | awk '$1 == "Remv" {print $2}')
  if [[ -n $removals ]]; then
    echo "[arm64] installing $* would remove: $removals; not installing" >&2
    return 1
  fi
  $SUDO apt-get install -y -qq --no-install-recommends "$@"
}

if [[ ${#need[@]} -gt 0 ]]; then
  echo "[arm64] installing: ${need[*]}"
  install_keeping_host "${need[@]}"
fi

if [[ $need_private == 1 ]]; then
  echo "[arm64] unpacking into $sysroot (not installable beside the host's): ${private[*]}"
  pinned=()
  for pkg in "${private[@]}"; do
    version=$(apt-cache show "$pkg:arm64" | sed -n 's/^Version: //p' | head -1)
    [[ -n $version ]] || { echo "[arm64] no arm64 package $pkg in the apt lists" >&2; exit 1; }
    pinned+=("$pkg:arm64=$version")
  done
  # Their dependencies outside the private set (shared libraries that are Multi-Arch: same).
  mapfile -t deps < <(apt-cache depends --no-recommends --no-suggests --no-conflicts --no-breaks \
      --no-replaces --no-enhances "${pinned[@]}" |
    awk '$1 ~ /Depends:$/ && $2 !~ /^</ {print $2}' | sort -u)
  missing=()
  for dep in "${deps[@]}"; do
    skip=0
    for pkg in "${private[@]}"; do [[ $dep == "$pkg:arm64" ]] && skip=1; done
    [[ $skip == 1 ]] || have "$dep" || missing+=("$dep")
  done
  if [[ ${#missing[@]} -gt 0 ]]; then
    install_keeping_host "${missing[@]}"
    $SUDO apt-mark auto "${missing[@]}" >/dev/null
  fi
  debs=$(mktemp -d)
  trap 'rm -rf "$debs"' EXIT
  (cd "$debs" && apt-get download -qq "${pinned[@]}" 2>/dev/null) ||
    { echo "[arm64] cannot download ${pinned[*]}" >&2; exit 1; }
  rm -rf "$sysroot"
  mkdir -p "$sysroot"
  for deb in "$debs"/*.deb; do dpkg-deb -x "$deb" "$sysroot"; done
  touch "$sysroot/.complete"
fi
command -v qemu-aarch64 >/dev/null || { echo "[arm64] qemu-aarch64 missing after install" >&2; exit 1; }
command -v aarch64-linux-gnu-g++ >/dev/null || { echo "[arm64] aarch64-linux-gnu-g++ missing" >&2; exit 1; }
