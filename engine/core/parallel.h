#pragma once
// The engine's parallel loops, arenas and per-thread scratch behind one seam with two back ends:
// - oneTBB (the default): work stealing over TBB's pool;
// - std::thread (CMake WETCLOTH_THREADS=std; the tsan preset): each loop runs on a fixed set of
//   plain threads pulling chunks from an atomic counter. Debian's oneTBB is not built with
//   ThreadSanitizer, so TSan cannot see the happens-before edges of TBB's scheduler and reports
//   races inside TBB's own partitioner; with this back end every hand-off is a thread start, an
//   atomic or a join, all of which TSan sees, so a report is a race in the project's code.
// Both back ends run every index exactly once and the callers write disjoint outputs, so the
// frame does not depend on the back end or on the thread count (the determinism tests).
#include <cstddef>
#include <utility>

#if defined(WETCLOTH_THREADS_STD)
#include <algorithm>
#include <atomic>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <thread>
#include <vector>
#else
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <memory>
#endif

namespace wc {

// The number of threads a loop gets by default: the cores this process may use.
int default_concurrency();

#if defined(WETCLOTH_THREADS_STD)

namespace parallel_detail {
// The thread count of the arena the calling thread runs in (0: none, use default_concurrency),
// and whether it is a loop's worker (a nested loop then runs inline, as a TBB worker would run
// it on itself when no other thread steals).
int& arena_threads();
bool& in_worker();

// Runs chunk(c) for every c in [0, chunks) on `threads` threads (the caller is one of them);
// the first exception thrown by any chunk is rethrown on the caller after every thread joined.
template <class Chunk>
void run_chunks(size_t chunks, int threads, Chunk&& chunk) {
    std::atomic<size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto work = [&] {
        for (size_t c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;) try {
                chunk(c);
            } catch (...) {
                const std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
            }
    };
    std::vector<std::thread> helpers;
    const size_t extra = std::min(size_t(threads), chunks) - 1;
    helpers.reserve(extra);
    const int arena = arena_threads();
    for (size_t i = 0; i < extra; ++i)
        helpers.emplace_back([&, arena] {
            arena_threads() = arena;
            in_worker() = true;
            work();
        });
    const bool was_worker = in_worker();
    in_worker() = true;
    work();
    in_worker() = was_worker;
    for (std::thread& t : helpers) t.join();
    if (error) std::rethrow_exception(error);
}

inline int loop_threads() {
    if (in_worker()) return 1;
    return arena_threads() > 0 ? arena_threads() : default_concurrency();
}
}  // namespace parallel_detail

// A fixed number of threads for the loops run inside execute().
class ThreadArena {
public:
    explicit ThreadArena(int threads) : threads_(threads > 0 ? threads : default_concurrency()) {}
    int threads() const { return threads_; }
    template <class F>
    void execute(F&& f) {
        int& current = parallel_detail::arena_threads();
        const int outer = current;
        current = threads_;
        struct Restore {
            int& slot;
            int value;
            ~Restore() { slot = value; }
        } restore{current, outer};
        std::forward<F>(f)();
    }

private:
    int threads_;
};

// body(begin, end) over consecutive ranges of at most `grain` indices covering [begin, end).
template <class F>
void parallel_for_ranges(size_t begin, size_t end, size_t grain, F&& body) {
    if (end <= begin) return;
    grain = grain > 0 ? grain : 1;
    const size_t chunks = (end - begin + grain - 1) / grain;
    parallel_detail::run_chunks(chunks, parallel_detail::loop_threads(), [&](size_t c) {
        const size_t b = begin + c * grain;
        body(b, std::min(end, b + grain));
    });
}

// body(i) for every i in [begin, end).
template <class Index, class F>
void parallel_for(Index begin, Index end, F&& body) {
    if (end <= begin) return;
    parallel_detail::run_chunks(size_t(end - begin), parallel_detail::loop_threads(),
                                [&](size_t c) { body(Index(begin + Index(c))); });
}

// One T per thread that asks for it (default-constructed on first use), all visited afterwards
// by range-for; a lock per local() call, paid once per tile or loop body, not per pixel.
template <class T>
class PerThread {
public:
    T& local() {
        const std::lock_guard<std::mutex> lock(mutex_);
        auto [it, fresh] = index_.try_emplace(std::this_thread::get_id(), items_.size());
        if (fresh) items_.emplace_back();
        return items_[it->second];
    }
    auto begin() { return items_.begin(); }
    auto end() { return items_.end(); }
    auto begin() const { return items_.begin(); }
    auto end() const { return items_.end(); }

private:
    std::mutex mutex_;
    std::map<std::thread::id, size_t> index_;
    std::deque<T> items_;  // stable addresses while other threads add theirs
};

#else  // oneTBB

// A fixed number of threads for the loops run inside execute(). TBB caps its workers at the
// core count unless told otherwise; an arena asking for more (oversubscription, the
// determinism tests) raises the cap for its own life.
class ThreadArena {
public:
    explicit ThreadArena(int threads)
        : threads_(threads > 0 ? threads : default_concurrency()),
          allow_(threads_ > default_concurrency() ? std::make_unique<tbb::global_control>(
                                                        tbb::global_control::max_allowed_parallelism, size_t(threads_))
                                                  : nullptr),
          arena_(threads_) {}
    int threads() const { return threads_; }
    template <class F>
    void execute(F&& f) {
        arena_.execute(std::forward<F>(f));
    }

private:
    int threads_;
    std::unique_ptr<tbb::global_control> allow_;
    tbb::task_arena arena_;
};

// body(begin, end) over consecutive ranges of at most `grain` indices covering [begin, end).
template <class F>
void parallel_for_ranges(size_t begin, size_t end, size_t grain, F&& body) {
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, grain > 0 ? grain : 1),
                      [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
}

// body(i) for every i in [begin, end).
template <class Index, class F>
void parallel_for(Index begin, Index end, F&& body) {
    tbb::parallel_for(begin, end, std::forward<F>(body));
}

// One T per thread that asks for it (default-constructed on first use), all visited afterwards
// by range-for.
template <class T>
using PerThread = tbb::enumerable_thread_specific<T>;

#endif

}  // namespace wc
