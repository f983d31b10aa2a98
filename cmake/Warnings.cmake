# Project-wide compile settings, applied through this interface target.
add_library(wetcloth_options INTERFACE)
target_compile_options(wetcloth_options INTERFACE
  -Wall -Wextra -Wpedantic -Wno-unused-parameter
  # No contraction of a*b+c into FMA: the scalar reference must give the same bits whatever
  # the compiler decides, so the SIMD kernels can be tested against it bit for bit.
  -ffp-contract=off)
target_include_directories(wetcloth_options INTERFACE ${CMAKE_SOURCE_DIR})
