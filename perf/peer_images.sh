#!/usr/bin/env bash
# Builds the llvmpipe peer (../shared/peers/llvmpipe) out of tree into build/glpeer and renders
# the bench scene's reference images into tests/data/peer/, which the cross-check test
# ("bench frame matches the llvmpipe peer") compares against. ../shared is read-only, so
# nothing is built there.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${WETCLOTH_SHARED_DIR:-$root/../shared}"
peer_src="$shared/peers/llvmpipe"
build="$root/build/glpeer"
need=(libegl-dev libgl-dev libgl1-mesa-dri libegl-mesa0 libtinygltf-dev nlohmann-json3-dev libstb-dev libglm-dev)
missing=()
for p in "${need[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
    sudo=(); [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    "${sudo[@]}" apt-get update -q && DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q "${missing[@]}"
fi
cmake -S "$peer_src" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null
mkdir -p "$root/tests/data/peer"
for t in 0 0.3 0.6; do
    "$build/glpeer" --scene "$shared/bench/drape.gltf" --time "$t" --frames 1 --warmup 0 \
        --out "$root/tests/data/peer/analytic_t$t.png" | grep -E "GL_RENDERER|wrote"
done
