# apps/: thin front ends over engine/. The wetcloth binary also runs the machine and kernel
# benchmarks of perf/ (bench-noise, bench-cores): apps -> perf -> material is a stated edge.
add_executable(wetcloth main.cpp command_registry.cpp commands.cpp info_command.cpp profile_command.cpp reference_command.cpp
  wet_options.cpp)
target_link_libraries(wetcloth PRIVATE wetcloth_engine wetcloth_perf wetcloth_options CLI11::CLI11)
# wetcloth profile reads the device profiles of the source tree's devices/ by default.
target_compile_definitions(wetcloth PRIVATE WETCLOTH_DEVICES_DIR="${PROJECT_SOURCE_DIR}/devices")

# wetcloth view (apps/view/): SDL2 stays here, the engine never sees it.
if(WETCLOTH_VIEW)
  find_package(SDL2 CONFIG QUIET)
  if(NOT SDL2_FOUND)
    message(FATAL_ERROR "wetcloth: SDL2 not found (WETCLOTH_VIEW is ON for wetcloth view). Install it with:\n  sudo apt-get install -y libsdl2-dev\nor configure with -DWETCLOTH_VIEW=OFF to build without the view command")
  endif()
  target_sources(wetcloth PRIVATE view/view_command.cpp view/view_session.cpp view/view_camera.cpp
    view/view_script.cpp view/view_text.cpp)
  target_link_libraries(wetcloth PRIVATE SDL2::SDL2)
  target_compile_definitions(wetcloth PRIVATE WETCLOTH_VIEW=1)
endif()
