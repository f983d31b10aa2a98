# apps/: thin front ends over engine/.
file(GLOB WETCLOTH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(wetcloth ${WETCLOTH_APP_SOURCES})
target_link_libraries(wetcloth PRIVATE wetcloth_engine wetcloth_perf CLI11::CLI11)
# wetcloth profile reads the device profiles of the source tree's devices/ by default.
target_compile_definitions(wetcloth PRIVATE WETCLOTH_DEVICES_DIR="${PROJECT_SOURCE_DIR}/devices")
