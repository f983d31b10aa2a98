# engine/: one folder per stage or concern, in the order the data flows (README "Layout").
# Depends on material/ (down) and never on apps/ or perf/ (up).
set(WETCLOTH_ENGINE_SOURCES
  # core: the one error type, one-line text, JSON fields, named values, guarded file reads,
  # staged (atomic) writes, the parallel-loop seam (oneTBB or std::thread)
  core/fs_guard.cpp core/staged_file.cpp core/text.cpp core/json_fields.cpp core/parallel.cpp
  # scene: the in-memory scene, textures, the built-in scene, posing (animation, skinning kernel
  # beside its reference)
  scene/scene.cpp scene/rain.cpp scene/texture.cpp scene/default_scene.cpp
  scene/animation.cpp scene/skinning.cpp scene/skinning_reference.cpp
  # gltf: the glTF 2.0 loader, one file per section in the order they run (gltf_loader.cpp)
  gltf/gltf_loader.cpp gltf/prescan.cpp gltf/tinygltf_io.cpp gltf/nodes.cpp gltf/accessors.cpp gltf/materials.cpp gltf/meshes.cpp gltf/traversal.cpp
  gltf/skins.cpp gltf/animations.cpp
  # raster: vertices, clip, setup, tile raster, gather, resolve (each kernel beside its reference)
  raster/vertex_kernels.cpp raster/vertex_kernels_reference.cpp raster/clip.cpp raster/raster.cpp raster/setup_kernels.cpp raster/setup_kernels_reference.cpp raster/tile_kernels.cpp
  raster/tile_kernels_reference.cpp
  # pipeline: the renderer, one file per stage (vertex -> triangle setup and binning -> tile stage -> shading)
  pipeline/settings.cpp pipeline/renderer.cpp pipeline/front_end.cpp pipeline/tile_stage.cpp
  pipeline/batch_shading.cpp pipeline/block_costs.cpp pipeline/rain.cpp pipeline/rain_simd.cpp
  # image: framebuffer file I/O, image metrics
  image/image_io.cpp image/image_compare.cpp
  # raytrace: the one Embree device, the one world-space scene for it
  raytrace/embree_device.cpp raytrace/world_geometry.cpp
  # probe: planning, baking and loading reflection probes
  probe/probe.cpp
  # reference: the ray-cast, double-precision yardstick
  reference/reference.cpp
  # profile: device files, the host, frame profiling, the budget model, heatmaps and the report
  profile/device.cpp profile/mca.cpp profile/host.cpp profile/profile.cpp profile/budget.cpp profile/heatmap.cpp profile/report.cpp)
add_library(wetcloth_engine STATIC ${WETCLOTH_ENGINE_SOURCES})
target_include_directories(wetcloth_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wetcloth_engine
  PUBLIC wetcloth_material glm::glm
  PRIVATE wetcloth_options TinyGLTF::TinyGLTF PkgConfig::OIIO TBB::tbb embree hwy::hwy)

# video (engine/video/): sequences encoded through FFmpeg's libraries, found by pkg-config
# (Debian: libavcodec-dev libavformat-dev libswscale-dev libavutil-dev). Without them the build
# still works and the writer refuses, saying the build has no FFmpeg (WETCLOTH_VIDEO=OFF does
# the same on purpose).
option(WETCLOTH_VIDEO "Encode animate --video through FFmpeg's libraries when pkg-config finds them" ON)
set(WETCLOTH_HAVE_FFMPEG OFF)
if(WETCLOTH_VIDEO)
  pkg_check_modules(FFMPEG QUIET IMPORTED_TARGET GLOBAL libavcodec libavformat libswscale libavutil)
  if(FFMPEG_FOUND)
    set(WETCLOTH_HAVE_FFMPEG ON)
  else()
    message(STATUS "wetcloth: FFmpeg's libraries not found, so animate --video is off. To have it:\n  sudo apt-get install -y libavcodec-dev libavformat-dev libswscale-dev libavutil-dev")
  endif()
endif()
set(WETCLOTH_HAVE_FFMPEG ${WETCLOTH_HAVE_FFMPEG} PARENT_SCOPE)
target_sources(wetcloth_engine PRIVATE video/video_settings.cpp)
if(WETCLOTH_HAVE_FFMPEG)
  target_sources(wetcloth_engine PRIVATE video/video_writer.cpp)
  target_link_libraries(wetcloth_engine PRIVATE PkgConfig::FFMPEG)
else()
  target_sources(wetcloth_engine PRIVATE video/video_writer_none.cpp)
endif()

# The parallel-loop back end (engine/core/parallel.h): oneTBB, or plain std::thread for the
# ThreadSanitizer build (Debian's oneTBB is not instrumented). The tsan preset picks std.
set(WETCLOTH_THREADS "tbb" CACHE STRING "Back end of the engine's parallel loops: tbb or std")
set_property(CACHE WETCLOTH_THREADS PROPERTY STRINGS tbb std)
if(WETCLOTH_THREADS STREQUAL "std")
  find_package(Threads REQUIRED)
  target_compile_definitions(wetcloth_engine PUBLIC WETCLOTH_THREADS_STD=1)
  target_link_libraries(wetcloth_engine PUBLIC Threads::Threads)
elseif(NOT WETCLOTH_THREADS STREQUAL "tbb")
  message(FATAL_ERROR "WETCLOTH_THREADS is '${WETCLOTH_THREADS}': it must be tbb or std")
endif()
