# Three test executables, one per layer, so each links only what its layer may use.
include(Catch)

# material/: the porting unit's own tests link the material library alone.
file(GLOB WETCLOTH_MATERIAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/material/test_*.cpp)
add_executable(wetcloth_material_tests main.cpp ${WETCLOTH_MATERIAL_TESTS})
target_link_libraries(wetcloth_material_tests PRIVATE wetcloth_material Catch2::Catch2)
catch_discover_tests(wetcloth_material_tests TEST_PREFIX "material: ")

set(WETCLOTH_TEST_DEFINITIONS
  WETCLOTH_SHARED_DIR="${WETCLOTH_SHARED_DIR}"
  WETCLOTH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WETCLOTH_APP_PATH="$<TARGET_FILE:wetcloth>")

# engine/: scenes, rasterizer, pipeline.
file(GLOB WETCLOTH_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_*.cpp)
add_executable(wetcloth_engine_tests main.cpp support.cpp ${WETCLOTH_ENGINE_TESTS})
target_link_libraries(wetcloth_engine_tests PRIVATE wetcloth_engine Catch2::Catch2 PkgConfig::OIIO TBB::tbb)
target_compile_definitions(wetcloth_engine_tests PRIVATE ${WETCLOTH_TEST_DEFINITIONS})
target_link_libraries(wetcloth_engine_tests PRIVATE embree)  # test_probe.cpp provokes an Embree error
catch_discover_tests(wetcloth_engine_tests TEST_PREFIX "engine: ")

# apps/: the wetcloth command line, run as a user would.
file(GLOB WETCLOTH_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/test_*.cpp)
add_executable(wetcloth_app_tests main.cpp support.cpp ${WETCLOTH_APP_TESTS})
target_link_libraries(wetcloth_app_tests PRIVATE wetcloth_engine Catch2::Catch2 PkgConfig::OIIO)
target_compile_definitions(wetcloth_app_tests PRIVATE ${WETCLOTH_TEST_DEFINITIONS})
add_dependencies(wetcloth_app_tests wetcloth)
catch_discover_tests(wetcloth_app_tests TEST_PREFIX "app: ")

# Hard cases (issue 7): the generated malformed-scene corpus (tests/hard/) in the engine tests,
# which also run the app on each case.
if(NOT TARGET wetcloth_hard_corpus)
  add_subdirectory(hard)
endif()
target_link_libraries(wetcloth_engine_tests PRIVATE wetcloth_hard_corpus)
add_dependencies(wetcloth_engine_tests wetcloth)
