cmake_minimum_required(VERSION 3.25)
project(wetcloth VERSION 0.1.0 LANGUAGES CXX)

# wetcloth: a CPU tile rasterizer for the rain-wet cloth material (Kwon, Kim, Lee).
# Dependencies point one way: apps -> engine -> material.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Where the read-only shared material (bench scene, assets, peer) lives; tests that need it
# take it from here and fail loudly (never skip) when it is missing.
set(WETCLOTH_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Folder holding bench/, assets/, peers/")
get_filename_component(WETCLOTH_SHARED_DIR "${WETCLOTH_SHARED_DIR}" ABSOLUTE)

option(WETCLOTH_BUILD_TESTS "Build the Catch2 test suite" ON)
# wetcloth view (apps/view/, README "wetcloth view") needs SDL2: on by default on native builds,
# off when cross-compiling (the aarch64 build of the engine and app needs no SDL2).
if(CMAKE_CROSSCOMPILING)
  set(WETCLOTH_VIEW_DEFAULT OFF)
else()
  set(WETCLOTH_VIEW_DEFAULT ON)
endif()
option(WETCLOTH_VIEW "Build the wetcloth view command (an SDL2 window; needs libsdl2-dev)" ${WETCLOTH_VIEW_DEFAULT})

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

# The material headers are included by their installed path, wetcloth/material/NAME.h; in the
# tree, include/wetcloth/material is a link to material/.
set(WETCLOTH_INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/include)

add_subdirectory(material)
add_subdirectory(engine)
add_subdirectory(apps)
add_subdirectory(perf)
if(WETCLOTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets (tests/fuzz/, README "Fuzzing"): clang only, off by default.
option(WETCLOTH_FUZZ "Build the libFuzzer targets (needs clang; instruments the whole build)" OFF)
if(WETCLOTH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
