# perf/: benchmarks and reports live here; they are never run as timed unit tests.
