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
# Prints the targets of each run and exits non-zero on any failure. On a loaded 2-core
# machine: build 3-5 min (less with ccache), each vector length's tests 3.5-4 min.
#
# Options (environment): WETCLOTH_ARM64_BUILD (build folder, default build/arm64),
# WETCLOTH_ARM64_VLS (vector lengths in bytes, space-separated; "default" is qemu's own;
# default "default 32 16"; the first one runs every material test, the others the tests
# that loop over the targets; add 256 for the suite at 2048 bits too), WETCLOTH_ARM64_DIGEST_VLS
# (lengths that run the digest only, default 256), WETCLOTH_ARM64_NO_INSTALL=1 (skip install.sh),
# JOBS (parallel compiles, default nproc).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${WETCLOTH_ARM64_BUILD:-$root/build/arm64}
vls=${WETCLOTH_ARM64_VLS:-default 32 16}
digest_vls=${WETCLOTH_ARM64_DIGEST_VLS:-256}
jobs=${JOBS:-$(nproc)}
start=$SECONDS
stamp() { echo "[arm64 +$((SECONDS - start))s] $*"; }

if [[ ${WETCLOTH_ARM64_NO_INSTALL:-0} != 1 ]]; then
  stamp "install"
  "$root/tests/arm64/install.sh"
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

qemu=(qemu-aarch64 -L /usr/aarch64-linux-gnu)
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

if [[ $failed -ne 0 ]]; then
  stamp "FAILED"
  exit 1
fi
stamp "aarch64 material tests passed on every target (total $((SECONDS - start))s)"
