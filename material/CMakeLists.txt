# material/: the porting unit. Depends on GLM-level maths only (and, for the SIMD kernels,
# Highway). Installed as the CMake package `wetcloth` (target wetcloth::material) with its
# headers under include/wetcloth/material/, where they include each other by that path.

set(WETCLOTH_MATERIAL_HEADERS
  wet_params.h noise.h wet_mask.h brdf.h colour.h shade.h reference_shade.h probe.h unit_vectors.h
  simd_target.h noise_simd.h shade_simd.h probe_simd.h)
set(WETCLOTH_MATERIAL_SOURCES
  # scalar references: the readable spec
  wet_params.cpp noise.cpp wet_mask.cpp brdf.cpp colour.cpp shade.cpp reference_shade.cpp probe.cpp
  # SIMD twins (Highway, dynamic dispatch), each tested against its reference on every target
  simd_target.cpp noise_simd.cpp shade_simd.cpp probe_simd.cpp)

add_library(wetcloth_material STATIC ${WETCLOTH_MATERIAL_SOURCES})
add_library(wetcloth::material ALIAS wetcloth_material)
set_target_properties(wetcloth_material PROPERTIES EXPORT_NAME material)

# In the tree, wetcloth/material/ is a link to this folder (made by the top CMakeLists), so the
# sources and every consumer include the headers by their installed path.
target_include_directories(wetcloth_material PUBLIC
  $<BUILD_INTERFACE:${WETCLOTH_INCLUDE_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wetcloth_material PUBLIC glm::glm PRIVATE $<BUILD_INTERFACE:wetcloth_options>)
# The public headers carry no Highway types: consumers need only its link dependency.
target_link_libraries(wetcloth_material PRIVATE hwy::hwy)

# (The include directory reaches consumers through the INSTALL_INTERFACE above.)
install(TARGETS wetcloth_material EXPORT wetclothTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${WETCLOTH_MATERIAL_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wetcloth/material)
install(EXPORT wetclothTargets NAMESPACE wetcloth:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wetcloth)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wetclothConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wetclothConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wetcloth)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wetclothConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wetclothConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/wetclothConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wetcloth)
