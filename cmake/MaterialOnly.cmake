# The material library (material/) and its tests alone, with only their own dependencies:
# GLM, Highway and (for the tests) Catch2 v2. For a port or a cross build where the engine's
# dependencies (Embree, oneTBB, OpenImageIO, tinygltf, CLI11) are not installed for the
# target: tests/arm64/ builds the aarch64 material tests through it.
#
# Included by a top-level CMakeLists after project(): either wetcloth's own, as
#   if(WETCLOTH_MATERIAL_ONLY)  # before include(cmake/Dependencies.cmake)
#     include(cmake/MaterialOnly.cmake)
#     return()
#   endif()
# or tests/arm64/CMakeLists.txt, which sets WETCLOTH_ROOT to the source tree's root.
# The test list is tests/CMakeLists.txt's WETCLOTH_MATERIAL_TESTS, read from that file, so
# both builds run the same tests.

if(NOT DEFINED WETCLOTH_ROOT)
  set(WETCLOTH_ROOT ${PROJECT_SOURCE_DIR})
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(WETCLOTH_BUILD_TESTS "Build the Catch2 test suite" ON)
include(GNUInstallDirs)

macro(wetcloth_material_require found pkg what)
  if(NOT ${found})
    message(FATAL_ERROR "wetcloth (material only): ${what} not found. Install it with:\n  sudo apt-get install -y ${pkg}")
  endif()
endmacro()
if(CMAKE_CROSSCOMPILING)
  set(_wc_arch ":${CMAKE_SYSTEM_PROCESSOR}")
  string(REPLACE ":aarch64" ":arm64" _wc_arch "${_wc_arch}")
else()
  set(_wc_arch "")
endif()
find_package(glm CONFIG QUIET)
wetcloth_material_require(glm_FOUND libglm-dev "GLM")
find_package(hwy CONFIG QUIET)
wetcloth_material_require(hwy_FOUND "libhwy-dev${_wc_arch}" "Highway")
if(WETCLOTH_BUILD_TESTS)
  find_package(Catch2 2 CONFIG QUIET)
  wetcloth_material_require(Catch2_FOUND catch2 "Catch2 (v2)")
endif()

# The project's compile settings (warnings, -ffp-contract=off, HWY_WANT_AVX3_DL), from the same
# file as the full build. It names the tree's root as PROJECT_SOURCE_DIR.
set(_wc_project_source_dir ${PROJECT_SOURCE_DIR})
set(PROJECT_SOURCE_DIR ${WETCLOTH_ROOT})
include(${WETCLOTH_ROOT}/cmake/Warnings.cmake)

set(WETCLOTH_INCLUDE_ROOT ${WETCLOTH_ROOT}/include)
add_subdirectory(${WETCLOTH_ROOT}/material ${CMAKE_BINARY_DIR}/material)
set(PROJECT_SOURCE_DIR ${_wc_project_source_dir})

if(WETCLOTH_BUILD_TESTS)
  enable_testing()
  include(Catch)
  file(READ ${WETCLOTH_ROOT}/tests/CMakeLists.txt _wc_tests_cmake)
  if(NOT _wc_tests_cmake MATCHES "set\\(WETCLOTH_MATERIAL_TESTS([^)]*)\\)")
    message(FATAL_ERROR "wetcloth (material only): no set(WETCLOTH_MATERIAL_TESTS ...) in tests/CMakeLists.txt")
  endif()
  string(REGEX REPLACE "#[^\n]*" "" _wc_list "${CMAKE_MATCH_1}")
  string(REGEX REPLACE "[ \t\r\n]+" ";" _wc_list "${_wc_list}")
  set(WETCLOTH_MATERIAL_TESTS "")
  foreach(_wc_file IN LISTS _wc_list)
    if(NOT _wc_file STREQUAL "")
      list(APPEND WETCLOTH_MATERIAL_TESTS ${WETCLOTH_ROOT}/tests/${_wc_file})
    endif()
  endforeach()
  add_executable(wetcloth_material_tests ${WETCLOTH_ROOT}/tests/main.cpp ${WETCLOTH_MATERIAL_TESTS})
  target_link_libraries(wetcloth_material_tests PRIVATE wetcloth_material wetcloth_options Catch2::Catch2)
  # In a cross build, discovery (after the link) and each test run go through
  # CMAKE_CROSSCOMPILING_EMULATOR.
  catch_discover_tests(wetcloth_material_tests TEST_PREFIX "material: ")
endif()
