#!/usr/bin/env bash
# Renders the bench scene's reference images with the llvmpipe peer into tests/data/peer/, which
# the cross-check test ("bench frame matches the llvmpipe peer") compares against.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${WETCLOTH_SHARED_DIR:-$root/../shared}"
glpeer="$("$root/perf/build_peer.sh")"
mkdir -p "$root/tests/data/peer"
for t in 0 0.3 0.6; do
    "$glpeer" --scene "$shared/bench/drape.gltf" --time "$t" --frames 1 --warmup 0 \
        --out "$root/tests/data/peer/analytic_t$t.png" | grep -E "GL_RENDERER|wrote"
done
