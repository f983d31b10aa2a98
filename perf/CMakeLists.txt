# perf/: benchmarks and reports live here; they are never run as timed unit tests.

# wetcloth_perf: the kernel and machine benchmarks behind `wetcloth bench-noise` and
# `wetcloth bench-cores` (apps/ links it; it depends on material/ only).
add_library(wetcloth_perf STATIC noise_bench.cpp core_scaling.cpp)
target_include_directories(wetcloth_perf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wetcloth_perf PUBLIC wetcloth_material PRIVATE wetcloth_options hwy::hwy)

# Standalone runner of run_bench_noise (the same output as `wetcloth bench-noise`).
add_executable(wetcloth_bench_noise bench_noise_main.cpp)
target_link_libraries(wetcloth_bench_noise PRIVATE wetcloth_perf wetcloth_options)

# wetcloth_embree_pose: a new pose per frame given to Embree by rebuilding against refitting
# (perf/README "Skinning and walking characters"); links the engine and Embree.
add_executable(wetcloth_embree_pose embree_pose.cpp)
target_link_libraries(wetcloth_embree_pose PRIVATE wetcloth_engine wetcloth_options embree)
