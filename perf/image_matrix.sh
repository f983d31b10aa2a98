#!/usr/bin/env bash
# perf/image_matrix.sh BIN DIR: renders a matrix of scenes and options with the wetcloth binary
# BIN into DIR (PNG and EXR each), for same-bytes checks of a change that must not alter images:
#   perf/image_matrix.sh /tmp/before /tmp/a; perf/image_matrix.sh build/release/apps/wetcloth /tmp/b
#   for f in /tmp/a/*; do cmp -s "$f" "/tmp/b/${f##*/}" || echo "differs: ${f##*/}"; done
# The bench scene and CesiumMan come from ../shared (or $WETCLOTH_SHARED_DIR).
set -uo pipefail
bin=$1 dir=$2
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${WETCLOTH_SHARED_DIR:-$root/../shared}"
bench="$shared/bench/drape.gltf"
mkdir -p "$dir"
status=0
r() {
    local name=$1; shift
    "$bin" render "$@" --size 640x360 --out "$dir/$name.png" --linear-out "$dir/$name.exr" >/dev/null ||
        { echo "image_matrix: $name failed" >&2; status=1; }
}
r builtin
r builtin_ref --kernels reference
r bench "$bench"
r bench_ref "$bench" --kernels reference
r bench_wetmask "$bench" --mode wetmask
r bench_probe "$bench" --mode probe
r bench_probe_ref "$bench" --mode probe --kernels reference
r bench_7threads "$bench" --threads 7 --time 0.7
r bench_1thread "$bench" --threads 1
r grid32 --grid 32
r grid256 --grid 256
r grid256_ref --grid 256 --kernels reference
r mask_filter "$bench" --mask-filter
r wet_rate2 "$bench" --wet-rate 2
r static_per_vertex "$bench" --static-per-vertex
r cesium "$shared/assets/CesiumMan/CesiumMan.glb" --wet all
r bench_rain "$bench" --rain 400
exit $status
