# material/: the porting unit. Depends on GLM-level maths only (and, for SIMD kernels, Highway).
file(GLOB WETCLOTH_MATERIAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(wetcloth_material STATIC ${WETCLOTH_MATERIAL_SOURCES})
target_link_libraries(wetcloth_material PUBLIC wetcloth_options glm::glm)
# The SIMD kernels (noise_simd.cpp, shade_simd.cpp) dispatch through Highway; their public
# headers carry no Highway types, so consumers need only its link dependency.
target_link_libraries(wetcloth_material PRIVATE hwy::hwy)
