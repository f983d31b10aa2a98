# Project-wide compile settings, applied through this interface target, which every target of
# the project links PRIVATE (through $<BUILD_INTERFACE:...> where the target is installed): the
# warnings and -ffp-contract=off are the project's own and do not reach a consumer of the
# installed material package.
add_library(wetcloth_options INTERFACE)
target_compile_options(wetcloth_options INTERFACE
  -Wall -Wextra -Wpedantic -Wno-unused-parameter
  # No contraction of a*b+c into FMA: the scalar reference must give the same bits whatever
  # the compiler decides, so the SIMD kernels can be tested against it bit for bit.
  -ffp-contract=off)
option(WETCLOTH_WERROR "Treat warnings as errors (./run test turns it on)" OFF)
if(WETCLOTH_WERROR)
  target_compile_options(wetcloth_options INTERFACE -Werror)
endif()
# Every SIMD module (material/*_simd.cpp, simd_target.cpp, engine/raster/tile_kernels.cpp) is
# compiled for the same target list; Highway 1.0.3 adds AVX3_DL (VBMI byte permutes) only on
# request.
target_compile_definitions(wetcloth_options INTERFACE HWY_WANT_AVX3_DL=1)
# On Arm, Highway 1.0.3 otherwise drops every target below the NEON baseline, SCALAR included:
# the kernels' scalar fallback and the tests that force it need it compiled (as on x86).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  target_compile_definitions(wetcloth_options INTERFACE HWY_COMPILE_ALL_ATTAINABLE)
endif()
target_include_directories(wetcloth_options INTERFACE ${PROJECT_SOURCE_DIR})
