# apps/: thin front ends over engine/. The wetcloth binary also runs the machine and kernel
# benchmarks of perf/ (bench-noise, bench-cores): apps -> perf -> material is a stated edge.
add_executable(wetcloth main.cpp command_registry.cpp commands.cpp info_command.cpp profile_command.cpp reference_command.cpp
  wet_options.cpp)
target_link_libraries(wetcloth PRIVATE wetcloth_engine wetcloth_perf wetcloth_options CLI11::CLI11)
# wetcloth profile reads the device profiles of the source tree's devices/ by default.
target_compile_definitions(wetcloth PRIVATE WETCLOTH_DEVICES_DIR="${PROJECT_SOURCE_DIR}/devices")
