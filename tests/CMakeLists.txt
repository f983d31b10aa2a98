# Three test executables, one per layer, so each links only what its layer may use.
include(Catch)

# material/: the porting unit's own tests link the material library alone.
set(WETCLOTH_MATERIAL_TESTS
  material/test_wet_params.cpp material/test_noise.cpp material/test_noise_simd.cpp
  material/test_wet.cpp material/test_wet_simd.cpp material/test_brdf.cpp material/test_shade.cpp
  material/test_shade_simd.cpp material/test_probe.cpp material/test_quality.cpp
  material/test_hard_material.cpp)
add_executable(wetcloth_material_tests main.cpp ${WETCLOTH_MATERIAL_TESTS})
target_link_libraries(wetcloth_material_tests PRIVATE wetcloth_material wetcloth_options Catch2::Catch2)
catch_discover_tests(wetcloth_material_tests TEST_PREFIX "material: ")

# What the material computes (targets, reference values, bit hashes), compared across
# architectures by tests/arm64/test-arm64.sh.
add_executable(wetcloth_material_digest arm64/material_digest.cpp)
target_link_libraries(wetcloth_material_digest PRIVATE wetcloth_material wetcloth_options)
# The bits of decoded image files (a render's EXR and PNG), compared across architectures by
# tests/arm64/test-arm64.sh with tests/arm64/render-x86_64.txt.
add_executable(wetcloth_image_digest arm64/image_digest.cpp)
target_link_libraries(wetcloth_image_digest PRIVATE wetcloth_engine wetcloth_options)

# The tests run the app as a user would; in a cross build (tests/arm64/) through the emulator,
# by a wrapper script, since the host cannot run the target's executables directly.
set(WETCLOTH_TEST_APP "$<TARGET_FILE:wetcloth>")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _wc_emulator)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/wetcloth-emulated
    CONTENT "#!/bin/sh\nexec ${_wc_emulator} '$<TARGET_FILE:wetcloth>' \"$@\"\n"
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  set(WETCLOTH_TEST_APP ${CMAKE_CURRENT_BINARY_DIR}/wetcloth-emulated)
endif()
set(WETCLOTH_TEST_DEFINITIONS
  WETCLOTH_SHARED_DIR="${WETCLOTH_SHARED_DIR}"
  WETCLOTH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WETCLOTH_APP_PATH="${WETCLOTH_TEST_APP}")

# engine/: one folder per stage, as engine/ is laid out.
set(WETCLOTH_ENGINE_TESTS
  engine/core/test_parallel.cpp
  engine/scene/test_texture.cpp
  engine/scene/test_pose.cpp
  engine/gltf/test_gltf_loader.cpp
  engine/raster/test_raster.cpp engine/raster/test_vertex_kernels.cpp engine/raster/test_setup_kernels.cpp
  engine/raster/test_tile_kernels.cpp
  engine/pipeline/test_render.cpp engine/pipeline/test_quality_render.cpp engine/pipeline/test_rain.cpp
  engine/image/test_image_compare.cpp engine/image/test_image_io.cpp
  engine/probe/test_probe.cpp
  engine/reference/test_reference.cpp
  engine/video/test_video_writer.cpp
  engine/profile/test_profile.cpp engine/profile/test_mca.cpp
  # hard cases across the stages: the malformed-scene corpus, extreme inputs, hostile frames
  engine/hard/test_hard_corpus.cpp engine/hard/test_hard_extremes.cpp engine/hard/test_hard_render.cpp)
# The hard renders apply --set overrides as the CLI does (apps/wet_options.cpp).
add_executable(wetcloth_engine_tests main.cpp support.cpp ${WETCLOTH_ENGINE_TESTS} ${PROJECT_SOURCE_DIR}/apps/wet_options.cpp)
target_link_libraries(wetcloth_engine_tests PRIVATE wetcloth_engine wetcloth_options Catch2::Catch2 PkgConfig::OIIO TBB::tbb)
target_compile_definitions(wetcloth_engine_tests PRIVATE ${WETCLOTH_TEST_DEFINITIONS})
target_link_libraries(wetcloth_engine_tests PRIVATE embree)  # test_probe.cpp provokes an Embree error
catch_discover_tests(wetcloth_engine_tests TEST_PREFIX "engine: ")

# apps/: the wetcloth command line, run as a user would.
set(WETCLOTH_APP_TESTS
  app/test_cli.cpp app/test_cli_probe.cpp app/test_cli_profile.cpp app/test_cli_reference.cpp
  app/test_cli_regressions.cpp app/test_cli_animation.cpp app/test_cli_video.cpp
  app/test_cli_showcase.cpp app/test_cli_rain.cpp)
add_executable(wetcloth_app_tests main.cpp support.cpp ${WETCLOTH_APP_TESTS})
target_link_libraries(wetcloth_app_tests PRIVATE wetcloth_engine wetcloth_options Catch2::Catch2 PkgConfig::OIIO)
target_compile_definitions(wetcloth_app_tests PRIVATE ${WETCLOTH_TEST_DEFINITIONS})
# The showcase composer's test runs examples/showcase/compose.py with python3 (./run installs
# it); not found, that test fails saying so.
find_program(WETCLOTH_PYTHON3 python3)
if(NOT WETCLOTH_PYTHON3)
  set(WETCLOTH_PYTHON3 "")
endif()
target_compile_definitions(wetcloth_app_tests PRIVATE WETCLOTH_PYTHON3="${WETCLOTH_PYTHON3}"
  WETCLOTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(wetcloth_app_tests wetcloth)
catch_discover_tests(wetcloth_app_tests TEST_PREFIX "app: ")

# The video tests read the files back through FFmpeg's libraries (tests/video_readback.cpp);
# a build without them tests that --video refuses instead.
if(WETCLOTH_HAVE_FFMPEG)
  foreach(t wetcloth_engine_tests wetcloth_app_tests)
    target_sources(${t} PRIVATE video_readback.cpp)
    target_link_libraries(${t} PRIVATE PkgConfig::FFMPEG)
    target_compile_definitions(${t} PRIVATE WETCLOTH_HAVE_FFMPEG=1)
  endforeach()
else()
  target_compile_definitions(wetcloth_engine_tests PRIVATE WETCLOTH_HAVE_FFMPEG=0)
  target_compile_definitions(wetcloth_app_tests PRIVATE WETCLOTH_HAVE_FFMPEG=0)
endif()

# wetcloth view (apps/view/): its own executable, each tag one CTest test run under xvfb-run
# with SDL's software renderer (a 24-bit screen, so the window's pixels are the frame's bytes);
# one Xvfb at a time (RESOURCE_LOCK): concurrent `xvfb-run -a` can race for a display number.
if(WETCLOTH_VIEW)
  find_program(WETCLOTH_XVFB_RUN xvfb-run)
  if(NOT WETCLOTH_XVFB_RUN)
    message(FATAL_ERROR "wetcloth: xvfb-run not found (the wetcloth view tests run under Xvfb). Install it with:\n  sudo apt-get install -y xvfb xauth\nor configure with -DWETCLOTH_VIEW=OFF")
  endif()
  add_executable(wetcloth_view_tests main.cpp support.cpp app/test_cli_view.cpp)
  target_link_libraries(wetcloth_view_tests PRIVATE wetcloth_engine wetcloth_options Catch2::Catch2 PkgConfig::OIIO)
  target_compile_definitions(wetcloth_view_tests PRIVATE ${WETCLOTH_TEST_DEFINITIONS})
  add_dependencies(wetcloth_view_tests wetcloth)
  foreach(tag screenshot script close nodisplay)
    add_test(NAME "app: view [${tag}] (under xvfb-run)"
      COMMAND ${WETCLOTH_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:wetcloth_view_tests> --warn NoTests "[${tag}]")
    set_tests_properties("app: view [${tag}] (under xvfb-run)" PROPERTIES RESOURCE_LOCK xvfb
      ENVIRONMENT "SDL_VIDEODRIVER=x11;SDL_RENDER_DRIVER=software")
  endforeach()
endif()

# Hard cases: the generated malformed-scene corpus (tests/hard/) in the engine tests,
# which also run the app on each case.
if(NOT TARGET wetcloth_hard_corpus)
  add_subdirectory(hard)
endif()
target_link_libraries(wetcloth_engine_tests PRIVATE wetcloth_hard_corpus)
add_dependencies(wetcloth_engine_tests wetcloth)

# The installed material package (tests/package/): install this build into a fresh prefix, build
# examples/material_consumer against it, and compare its output with `wetcloth eval`'s.
add_test(NAME "package: the installed material builds a consumer that prints what eval prints"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/check_installed_material.sh ${CMAKE_BINARY_DIR}
    ${PROJECT_SOURCE_DIR} $<TARGET_FILE:wetcloth> ${CMAKE_CURRENT_BINARY_DIR}/package ${CMAKE_CXX_COMPILER}
    "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
