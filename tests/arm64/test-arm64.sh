#!/usr/bin/env bash
# The material library (material/) and its tests on aarch64, under emulation: installs the
# cross toolchain and qemu-user (install.sh), cross-builds tests/arm64 (the material library,
# its Catch2 tests, the digest program) into build/arm64 with cmake/aarch64-linux-gnu.cmake,
# and runs them under qemu-aarch64 once per emulated SVE vector length, so that every Highway
# target for Arm runs the per-target bit-exactness tests:
#   default (qemu -cpu max: 512-bit SVE)        SVE2, SVE, NEON, SCALAR
#   sve-default-vector-length=32 (256 bits)     SVE_256, SVE2, SVE, NEON, SCALAR
#   sve-default-vector-length=16 (128 bits)     SVE2_128, SVE2, SVE, NEON, SCALAR
# and the digest (not the suite, to save time) also at
#   sve-default-vector-length=256 (2048 bits, SVE's widest: 64 float lanes)
#                                               SVE2, SVE, NEON, SCALAR
# Then the whole project (WETCLOTH_ARM64_ENGINE=1, the default; install.sh's engine packages
# and private OpenImageIO sysroot), cross-built into build/arm64-full, and under emulation:
#   at the first of WETCLOTH_ARM64_ENGINE_VLS the whole engine suite but for three hard-corpus
#   cases that bound wall time; at the others the engine tests that compare a SIMD kernel with
#   its reference on every target (skinning, batch setup, visibility and gather, the float and
#   8-bit tile resolves, the SIMD pipeline against the reference pipeline);
#   wetcloth bench-noise (the targets; its timings are the emulator's);
#   render of the bench scene at 160x90, t = 0.5, --kernels reference, and --kernels simd on
#   SVE2, SVE_256, SVE2_128, SVE (-cpu a64fx) and NEON (-cpu max,sve=off), each compared with
#   x86-64's decoded pixels (tests/arm64/render-x86_64.txt, tests/arm64/render_digests.sh).
# Prints the targets of each run and exits non-zero on any failure. On a loaded 2-core
# machine: build 3-5 min (less with ccache), each vector length's tests 1.5-4 min; the whole
# project's cross build about 15 min uncached, then its tests and renders 2.5 min.
#
# Options (environment): WETCLOTH_ARM64_BUILD (build folder, default build/arm64),
# WETCLOTH_ARM64_VLS (vector lengths in bytes, space-separated; "default" is qemu's own;
# default "default 32 16"; the first one runs every material test, the others the tests
# that loop over the targets; add 256 for the suite at 2048 bits too), WETCLOTH_ARM64_DIGEST_VLS
# (lengths that run the digest only, default 256), WETCLOTH_ARM64_ENGINE (1: the whole project
# too, default; 0: material/ alone), WETCLOTH_ARM64_FULL_BUILD (its folder, default
# build/arm64-full), WETCLOTH_ARM64_ENGINE_VLS (the engine tests' vector lengths, default
# "default 16 32"), WETCLOTH_ARM64_NO_INSTALL=1 (skip install.sh), JOBS (parallel compiles,
# default nproc).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${WETCLOTH_ARM64_BUILD:-$root/build/arm64}
vls=${WETCLOTH_ARM64_VLS:-default 32 16}
digest_vls=${WETCLOTH_ARM64_DIGEST_VLS:-256}
jobs=${JOBS:-$(nproc)}
start=$SECONDS
stamp() { echo "[arm64 +$((SECONDS - start))s] $*"; }

engine=${WETCLOTH_ARM64_ENGINE:-1}
full=${WETCLOTH_ARM64_FULL_BUILD:-$root/build/arm64-full}
engine_vls=${WETCLOTH_ARM64_ENGINE_VLS:-default 16 32}
if [[ ${WETCLOTH_ARM64_NO_INSTALL:-0} != 1 ]]; then
  stamp "install"
  WETCLOTH_ARM64_ENGINE=$engine "$root/tests/arm64/install.sh"
fi

mkdir -p "$build"
stamp "configure $build"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
fi
cmake -S "$root/tests/arm64" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/aarch64-linux-gnu.cmake" \
  -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }

stamp "build (aarch64-linux-gnu-g++, -j$jobs)"
cmake --build "$build" -j"$jobs" --target wetcloth_material_tests wetcloth_material_digest

qemu=(qemu-aarch64 -L /)
readelf -h "$build/wetcloth_material_tests" 2>/dev/null | grep -q "AArch64" ||
  { echo "[arm64] $build/wetcloth_material_tests is not an aarch64 executable" >&2; exit 1; }

# The hidden "probe lighting timing" case is a benchmark (tag [.probe_bench]), never run here.
excluded='~"probe lighting timing*"'
# The other vector lengths run the tests that loop over the targets (the per-target
# bit-exactness tests), not the scalar-only ones again.
per_target=""
for alt in '[noise_simd]' '[shade_simd]' '[wet_simd]' '"*every target*"' '"*SIMD*"'; do
  per_target+="${per_target:+,}$alt $excluded"
done

failed=0
first_run=1
for vl in $vls; do
  cpu=max
  [[ $vl != default ]] && cpu="max,sve-default-vector-length=$vl"
  t0=$SECONDS
  # The digest prints the targets this emulated CPU offers and checks the kernels once more.
  if ! "${qemu[@]}" -cpu "$cpu" "$build/wetcloth_material_digest" >"$build/digest-$vl.txt" 2>&1; then
    echo "[arm64] digest under -cpu $cpu FAILED:"; cat "$build/digest-$vl.txt"; failed=1
  fi
  stamp "-cpu $cpu: $(head -1 "$build/digest-$vl.txt")"
  if [[ $first_run == 1 ]]; then spec=$excluded; what="all material tests"
  else spec=$per_target; what="per-target tests"; fi
  first_run=0
  if "${qemu[@]}" -cpu "$cpu" "$build/wetcloth_material_tests" "$spec" >"$build/tests-$vl.log" 2>&1; then
    stamp "-cpu $cpu: $what: $(grep -E 'passed|failed' "$build/tests-$vl.log" | tail -1) ($((SECONDS - t0))s)"
  else
    cat "$build/tests-$vl.log"
    stamp "-cpu $cpu: $what FAILED ($((SECONDS - t0))s)"
    failed=1
  fi
done

for vl in $digest_vls; do
  cpu="max,sve-default-vector-length=$vl"
  if ! "${qemu[@]}" -cpu "$cpu" "$build/wetcloth_material_digest" >"$build/digest-$vl.txt" 2>&1; then
    echo "[arm64] digest under -cpu $cpu FAILED:"; cat "$build/digest-$vl.txt"; failed=1
  fi
  stamp "-cpu $cpu: $(head -1 "$build/digest-$vl.txt"), digest: $(grep -c '= reference' "$build/digest-$vl.txt") targets = reference"
done
vls="$vls $digest_vls"

# The reference lines (the scalar spec) must not depend on the SVE vector length.
first=""
for vl in $vls; do
  grep '^ref ' "$build/digest-$vl.txt" >"$build/digest-$vl.ref" || true
  if [[ -z $first ]]; then first=$vl; continue; fi
  cmp -s "$build/digest-$first.ref" "$build/digest-$vl.ref" ||
    { echo "[arm64] reference values differ between vector lengths $first and $vl"; failed=1; }
done

# ... nor on the architecture: tests/arm64/reference-x86_64.txt holds the x86-64 build's lines
# (regenerate it with an x86 build of tests/arm64 when the material's numbers change on purpose:
# build/x86/wetcloth_material_digest | grep '^ref ' > tests/arm64/reference-x86_64.txt).
if [[ -n $first ]]; then
  if diff "$root/tests/arm64/reference-x86_64.txt" "$build/digest-$first.ref"; then
    stamp "reference values and bit hashes equal to x86-64's ($(wc -l <"$build/digest-$first.ref") lines)"
  else
    echo "[arm64] reference values differ from x86-64's (tests/arm64/reference-x86_64.txt; diff above)"
    failed=1
  fi
fi

# The whole project (engine, app) cross-built into $full and run under emulation: the engine
# tests that compare each SIMD kernel with its reference on every target, and the determinism
# tests; the app's bench-noise and renders of the bench scene, compared with x86-64's pixels.
if [[ $engine == 1 ]]; then
  mkdir -p "$full"
  stamp "configure $full (the whole project, -DWETCLOTH_VIEW=OFF)"
  cmake -S "$root" -B "$full" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/aarch64-linux-gnu.cmake" \
    -DCMAKE_BUILD_TYPE=Release -DWETCLOTH_VIEW=OFF -DWETCLOTH_WERROR=ON "${launcher[@]}" >"$full/configure.log" 2>&1 ||
    { cat "$full/configure.log"; exit 1; }
  stamp "build wetcloth, wetcloth_engine_tests, wetcloth_image_digest (-j$jobs)"
  cmake --build "$full" -j"$jobs" --target wetcloth wetcloth_engine_tests wetcloth_image_digest

  # Engine tests: at the first vector length (512 bits by default: SVE2, SVE, NEON, SCALAR) the
  # whole suite less the three hard-corpus cases that bound each scene's wall time to 5 s,
  # which emulation multiplies (a stress scene took 5.4 s under qemu on a loaded host); at the
  # others the cases that loop over the SIMD targets (tests/simd_targets.h), at 128-bit SVE
  # (SVE2_128, and SVE2 and SVE at 128 bits) and 256-bit (SVE_256).
  engine_excluded='~"corpus: every hostile scene is one wc::Error line*" ~"corpus: through the app hostile scenes*" ~"corpus: the valid seeds and the stress cases*"'
  per_target_engine='"*on every target*","SIMD tile resolve writes the tile*","SIMD and reference pipelines give identical frames"'
  first_engine=1
  for vl in $engine_vls; do
    cpu=max
    [[ $vl != default ]] && cpu="max,sve-default-vector-length=$vl"
    if [[ $first_engine == 1 ]]; then spec=$engine_excluded what="all engine tests less the 3 timed corpus cases"
    else spec=$per_target_engine what="per-target engine tests"; fi
    first_engine=0
    t0=$SECONDS
    log="$full/engine-tests-$vl.log"
    if (cd "$full/tests" && "${qemu[@]}" -cpu "$cpu" "$full/tests/wetcloth_engine_tests" "$spec") >"$log" 2>&1; then
      stamp "-cpu $cpu: $what: $(grep -E 'passed|failed' "$log" | tail -1) ($((SECONDS - t0))s)"
    else
      cat "$log"
      stamp "-cpu $cpu: $what FAILED ($((SECONDS - t0))s)"
      failed=1
    fi
  done

  # bench-noise: the targets the emulated CPU offers; its timings are the emulator's.
  if "${qemu[@]}" -cpu max "$full/apps/wetcloth" bench-noise --points 4096 >"$full/bench-noise.txt" 2>&1; then
    stamp "-cpu max: wetcloth bench-noise (timings under emulation mean nothing: qemu's, not a core's):"
    sed 's/^/    /' "$full/bench-noise.txt"
  else
    cat "$full/bench-noise.txt"; stamp "wetcloth bench-noise FAILED"; failed=1
  fi

  # Same pictures on both architectures: the bench scene at 160x90, t = 0.5, with the scalar
  # reference kernels and with the SIMD kernels on each Arm target (qemu's CPU picks the one
  # Highway dispatches to), against x86-64's digests of the decoded pixels (EXR: the linear
  # radiance; PNG: the 8-bit codes).
  expected="$root/tests/arm64/render-x86_64.txt"
  declare -A render_cpus=([SVE2]=max [SVE_256]=max,sve-default-vector-length=32
                          [SVE2_128]=max,sve-default-vector-length=16 [SVE]=a64fx [NEON]=max,sve=off)
  t0=$SECONDS
  if KERNELS=reference "$root/tests/arm64/render_digests.sh" "$full" "$full/render-reference" \
      "${qemu[@]}" -cpu max >"$full/render-reference.txt" 2>&1 &&
     diff <(grep -- '-reference\.' "$expected") "$full/render-reference.txt"; then
    stamp "render --kernels reference: the same pixels as x86-64 (EXR and PNG) ($((SECONDS - t0))s)"
  else
    cat "$full/render-reference.txt"
    echo "[arm64] render --kernels reference differs from x86-64's ($expected; diff above)"
    failed=1
  fi
  for target in SVE2 SVE_256 SVE2_128 SVE NEON; do
    cpu=${render_cpus[$target]}
    t0=$SECONDS
    got="$full/render-simd-$target.txt"
    # The SIMD kernels equal the reference bit for bit on x86-64 (the same digests): so here.
    if KERNELS=simd "$root/tests/arm64/render_digests.sh" "$full" "$full/render-simd-$target" \
        "${qemu[@]}" -cpu "$cpu" >"$got" 2>&1 &&
       diff <(grep -- '-simd\.' "$expected") "$got"; then
      stamp "-cpu $cpu: render --kernels simd ($target): the same pixels as x86-64 ($((SECONDS - t0))s)"
    else
      cat "$got"
      echo "[arm64] -cpu $cpu: render --kernels simd ($target) differs from x86-64's ($expected; diff above)"
      failed=1
    fi
  done
fi

if [[ $failed -ne 0 ]]; then
  stamp "FAILED"
  exit 1
fi
what="material tests"
[[ $engine == 1 ]] && what="material and engine tests, app renders"
stamp "aarch64 $what passed on every target (total $((SECONDS - start))s)"
