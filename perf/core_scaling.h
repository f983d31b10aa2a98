// What two threads can get from this machine's two cores, behind `wetcloth bench-cores`
// (the 2-thread speed-up goal, perf/README "Threads"): the frame's own scaling is only comparable with this.
#pragma once

#include <cstdio>

namespace wc {

// Times three kernels on one thread alone, then the same work on each of two threads at once,
// and prints one line per kernel:
//   kernel=<name> one_thread_ms=<x> two_threads_ms=<y> scaling=<2x/y>
// latency:    a dependent chain of double divisions (one divider, mostly waiting): two
//             hardware threads on one core scale it almost as well as two cores;
// throughput: six chained integer adds per iteration, about four a cycle, filling the integer
//             ports: two cores scale it ~2x, two hardware threads sharing one core's ports
//             ~1x-1.4x;
// memory:     writes over a 12 MiB buffer per thread (about a 720p float RGB framebuffer):
//             shared cache and memory bandwidth.
// Each figure is the median of `reps` runs (wall clock: the host's other load counts).
// Returns 0, or 1 (with a message on `out`) if reps is not positive.
int run_bench_cores(int reps, FILE* out);

}  // namespace wc
