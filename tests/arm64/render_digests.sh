#!/usr/bin/env bash
# Renders the bench scene small, with the scalar reference kernels and with the SIMD kernels,
# into OUT_DIR (PNG and linear EXR each), and prints wetcloth_image_digest's line for each file:
# the bits of the decoded pixels (tests/arm64/image_digest.cpp).
#   tests/arm64/render_digests.sh BUILD_DIR OUT_DIR [EMULATOR ARGS...]
# BUILD_DIR holds apps/wetcloth and tests/wetcloth_image_digest; with EMULATOR (qemu-aarch64
# -cpu ... -L /) both run under it. KERNELS (environment, default "reference simd") limits the
# renders. The x86-64 digests tests/arm64/test-arm64.sh compares against are this script's
# output on an x86 release build (regenerate when the renderer's output changes on purpose):
#   cmake --build --preset release --target wetcloth wetcloth_image_digest
#   tests/arm64/render_digests.sh build/release build/render-x86 > tests/arm64/render-x86_64.txt
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$1 out=$2
shift 2
emulator=("$@")
scene=${WETCLOTH_SHARED_DIR:-$root/../shared}/bench/drape.gltf
[[ -f $scene ]] || { echo "render_digests: $scene: no such file (the shared bench scene)" >&2; exit 1; }
mkdir -p "$out"
files=()
for kernels in ${KERNELS:-reference simd}; do
  "${emulator[@]}" "$build/apps/wetcloth" render "$scene" --size 160x90 --time 0.5 --kernels "$kernels" \
    --out "$out/drape-$kernels.png" --linear-out "$out/drape-$kernels.exr" >/dev/null
  files+=("$out/drape-$kernels.exr" "$out/drape-$kernels.png")
done
"${emulator[@]}" "$build/tests/wetcloth_image_digest" "${files[@]}"
