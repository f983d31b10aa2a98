# perf/: benchmarks and reports live here; they are never run as timed unit tests.

# wetcloth_perf: the benchmark code (perf/*.cpp except the *_main.cpp runners), for apps/.
file(GLOB WETCLOTH_PERF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER WETCLOTH_PERF_SOURCES EXCLUDE REGEX "_main\\.cpp$")
add_library(wetcloth_perf STATIC ${WETCLOTH_PERF_SOURCES})
target_link_libraries(wetcloth_perf PUBLIC wetcloth_material wetcloth_options PRIVATE hwy::hwy)

# Standalone runner of run_bench_noise (the same output as `wetcloth bench-noise`).
add_executable(wetcloth_bench_noise bench_noise_main.cpp)
target_link_libraries(wetcloth_bench_noise PRIVATE wetcloth_perf)
