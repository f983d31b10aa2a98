# engine/: scene loading, pipeline, rasterizer, threading, textures, probes, profiling.
file(GLOB WETCLOTH_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(wetcloth_engine STATIC ${WETCLOTH_ENGINE_SOURCES})
target_link_libraries(wetcloth_engine
  PUBLIC wetcloth_material wetcloth_options glm::glm
  PRIVATE TinyGLTF::TinyGLTF PkgConfig::OIIO TBB::tbb embree hwy::hwy)
