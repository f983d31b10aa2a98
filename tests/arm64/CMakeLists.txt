# The material library and its tests alone (cmake/MaterialOnly.cmake), as its own project so
# that a cross build needs none of the engine's dependencies for the target. tests/arm64/
# test-arm64.sh configures it with cmake/aarch64-linux-gnu.cmake.
cmake_minimum_required(VERSION 3.25)
project(wetcloth_material VERSION 0.1.0 LANGUAGES CXX)
get_filename_component(WETCLOTH_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
include(${WETCLOTH_ROOT}/cmake/MaterialOnly.cmake)

# What the material computes here (targets, reference values, bit hashes), to compare across
# architectures.
add_executable(wetcloth_material_digest material_digest.cpp)
target_link_libraries(wetcloth_material_digest PRIVATE wetcloth_material wetcloth_options)
