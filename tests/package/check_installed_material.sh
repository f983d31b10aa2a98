#!/usr/bin/env bash
# The installed material package, tried as a porter would (examples/material_consumer/): install
# this build into a fresh prefix, configure and build
# examples/material_consumer against it in a fresh build folder, and check that the consumer
# prints, digit for digit, what `wetcloth eval` prints for the same points (float and double,
# the hard cases in points.csv, a CRLF file, and random points), and that both refuse the
# same bad input.
#   check_installed_material.sh BUILD_DIR SOURCE_DIR WETCLOTH_APP WORK_DIR CXX [CXX_FLAGS [LINK_FLAGS]]
# CXX_FLAGS / LINK_FLAGS are the build's own CMAKE_CXX_FLAGS / CMAKE_EXE_LINKER_FLAGS (a
# sanitizer build's library needs its runtime in the consumer too); the project's warning and
# -ffp-contract flags must not reach the consumer, which is checked on its compile commands.
set -euo pipefail
build=$1 source=$2 app=$3 work=$4 cxx=$5 cxx_flags=${6:-} link_flags=${7:-}
here="$source/tests/package"
fail() { echo "check_installed_material: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log" >&2; fail "install failed"; }

# Only material installs: its library, its headers, its package files.
unexpected=$(cd "$prefix" && find . -type f | sed 's|^\./||' | sort |
    grep -v -E '^(lib|lib64)/libwetcloth_material\.a$|^include/wetcloth/material/[a-z0-9_]+\.h$|^(lib|lib64)/cmake/wetcloth/wetcloth(Config|ConfigVersion|Targets|Targets-[a-z]+)\.cmake$' || true)
[ -z "$unexpected" ] || fail "the install holds more than the material package:
$unexpected"
headers=$(ls "$prefix/include/wetcloth/material" | wc -l)
[ "$headers" -gt 0 ] || fail "no headers installed"
# Every header a header includes is installed beside it.
for h in "$prefix"/include/wetcloth/material/*.h; do
    for inc in $(sed -n 's|^#include "\(wetcloth/material/[^"]*\)"|\1|p' "$h"); do
        [ -f "$prefix/include/$inc" ] || fail "$(basename "$h") includes $inc, which is not installed"
    done
done

consumer="$work/consumer-build"
cmake -S "$source/examples/material_consumer" -B "$consumer" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DCMAKE_CXX_COMPILER="$cxx" "-DCMAKE_CXX_FLAGS=$cxx_flags" "-DCMAKE_EXE_LINKER_FLAGS=$link_flags" \
    >"$work/configure.log" 2>&1 || { cat "$work/configure.log" >&2; fail "the consumer does not configure"; }
found=$(sed -n 's/^wetcloth_DIR:PATH=//p' "$consumer/CMakeCache.txt")
case "$found" in "$prefix"/*) ;; *) fail "the consumer found wetcloth at '$found', not in $prefix";; esac
cmake --build "$consumer" >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; fail "the consumer does not build"; }
# The consumer compiles against the installed headers only, without the project's own flags.
for bad in -ffp-contract -Wpedantic -Wextra HWY_WANT_AVX3_DL "$source/include" "-I$source "; do
    ! grep -q -F -e "$bad" "$consumer/compile_commands.json" || fail "'$bad' reached the consumer's compile command"
done
bin="$consumer/material_consumer"

# Random points (fixed seed): uv around [0, 1], positions from 1e-3 to 1e7 in magnitude, t >= 0.
awk 'BEGIN { srand(20240501); print "u,v,x,y,z,t";
    for (i = 0; i < 2000; i++) {
        s = 10 ^ (int(rand() * 11) - 3);
        printf "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", rand() * 3 - 1, rand() * 3 - 1,
            (rand() * 2 - 1) * s, (rand() * 2 - 1) * s, (rand() * 2 - 1) * s, rand() * 10 ^ (int(rand() * 6) - 2) }
}' >"$work/random.csv"

compared=0
for input in "$here/points.csv" "$here/points_crlf.csv" "$work/random.csv"; do
    for precision in float double; do
        name="$(basename "$input" .csv)-$precision"
        "$app" eval --precision "$precision" <"$input" >"$work/$name.eval" || fail "wetcloth eval failed on $input"
        "$bin" --precision "$precision" <"$input" >"$work/$name.consumer" || fail "the consumer failed on $input"
        if ! cmp -s "$work/$name.eval" "$work/$name.consumer"; then
            diff "$work/$name.eval" "$work/$name.consumer" | head -20 >&2
            fail "$input ($precision): the consumer differs from wetcloth eval (see $work/$name.*)"
        fi
        rows=$(($(wc -l <"$work/$name.eval") - 1))
        [ "$rows" -gt 0 ] || fail "$input: no rows"
        compared=$((compared + rows))
    done
done
# The default parameters: `wetcloth eval` with no --set must equal the consumer's default
# WetParams (same output above); both refuse a negative time and a malformed line.
for bad in 'u,v,x,y,z,t\n0,0,0,0,0,-1\n' 'u,v,x,y,z,t\n0,0,0,0,0\n' 'u,v,x,y,z,t\n0,0,0,0,nan,0\n' 'x,y\n'; do
    ! printf "$bad" | "$app" eval >/dev/null 2>&1 || fail "eval accepted '$bad'"
    ! printf "$bad" | "$bin" >/dev/null 2>&1 || fail "the consumer accepted '$bad'"
done
echo "check_installed_material: $compared rows identical (consumer vs wetcloth eval), $headers headers installed"
