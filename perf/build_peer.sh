#!/usr/bin/env bash
# Builds the llvmpipe peer (../shared/peers/llvmpipe) out of tree into build/glpeer (../shared is
# read-only) after installing its Debian packages if missing. Prints the binary's path.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${WETCLOTH_SHARED_DIR:-$root/../shared}"
build="$root/build/glpeer"
need=(cmake g++ libegl-dev libgl-dev libgl1-mesa-dri libegl-mesa0 libtinygltf-dev nlohmann-json3-dev libstb-dev libglm-dev)
missing=()
for p in "${need[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
    sudo=(); [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    "${sudo[@]}" apt-get update -q >&2 && DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q "${missing[@]}" >&2
fi
cmake -S "$shared/peers/llvmpipe" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null
echo "$build/glpeer"
