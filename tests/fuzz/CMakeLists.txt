# libFuzzer targets (docs/testing.md, "Fuzzing"). Configured with -DWETCLOTH_FUZZ=ON and clang
# (Debian: clang-14 + libclang-rt-14-dev); everything the targets link is built with ASan, UBSan
# (aborting on the first report) and libFuzzer's coverage instrumentation.
#   wetcloth_fuzz_scene  bytes -> a .gltf/.glb in a private folder -> load_gltf -> 16x16 frame
#   wetcloth_fuzz_eval   bytes -> `wetcloth eval` input (apps/commands.cpp run_eval), both precisions
#   wetcloth_fuzz_shade  bytes -> wet parameters, points and lights -> shade_wet_batch_reference / dry batch
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "wetcloth: WETCLOTH_FUZZ needs clang (libFuzzer), e.g.\n"
                      "  CC=clang-14 CXX=clang++-14 cmake -S . -B build/fuzz -DWETCLOTH_FUZZ=ON\n"
                      "(Debian packages clang-14 libclang-rt-14-dev)")
endif()

set(WETCLOTH_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# Every target that takes the project's options (material, engine, apps, the corpus) is
# instrumented for coverage and checked by the sanitizers.
target_compile_options(wetcloth_options INTERFACE ${WETCLOTH_FUZZ_SANITIZERS} -fsanitize=fuzzer-no-link)
target_link_options(wetcloth_options INTERFACE ${WETCLOTH_FUZZ_SANITIZERS})

# Highway's emulated EMU128 target: GCC 12.2 (the release build) never compiles it (Highway
# marks it broken there and uses SCALAR); with clang it would be the baseline, and
# material/noise_simd.cpp's x86 FloorIndex overloads do not compile for it. Build what GCC builds.
target_compile_definitions(wetcloth_options INTERFACE HWY_BROKEN_EMU128=1)

if(NOT TARGET wetcloth_hard_corpus)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/hard ${CMAKE_BINARY_DIR}/tests/hard)
endif()

function(wetcloth_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

wetcloth_fuzzer(wetcloth_fuzz_scene fuzz_scene.cpp)
target_link_libraries(wetcloth_fuzz_scene PRIVATE wetcloth_options wetcloth_engine wetcloth_hard_corpus)

wetcloth_fuzzer(wetcloth_fuzz_eval fuzz_eval.cpp ${CMAKE_SOURCE_DIR}/apps/commands.cpp
                ${CMAKE_SOURCE_DIR}/apps/wet_options.cpp)
target_link_libraries(wetcloth_fuzz_eval PRIVATE wetcloth_options wetcloth_engine CLI11::CLI11)

wetcloth_fuzzer(wetcloth_fuzz_shade fuzz_shade.cpp)
target_link_libraries(wetcloth_fuzz_shade PRIVATE wetcloth_options wetcloth_material)
