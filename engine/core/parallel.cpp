#include "engine/core/parallel.h"

#if defined(WETCLOTH_THREADS_STD)
#include <thread>
#endif

namespace wc {

#if defined(WETCLOTH_THREADS_STD)

int default_concurrency() {
    const unsigned n = std::thread::hardware_concurrency();
    return n > 0 ? int(n) : 1;
}

namespace parallel_detail {
int& arena_threads() {
    thread_local int threads = 0;
    return threads;
}
bool& in_worker() {
    thread_local bool worker = false;
    return worker;
}
}  // namespace parallel_detail

#else

int default_concurrency() { return tbb::info::default_concurrency(); }

#endif

}  // namespace wc
