#pragma once
// The mesher's parallel stages run on oneTBB, in an arena of Parameters::threads workers.
// Their results never depend on the number of threads: work is cut into chunks of a fixed
// size (not of the thread count), each chunk writes only its own slots, and whatever is
// combined (counts, histograms, new nodes) is combined in chunk order afterwards.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <utility>

namespace dfn::mesher {

/// Runs f() inside a task arena of `threads` workers (0: all cores), so that every TBB
/// algorithm f starts uses at most that many.
template <class F>
decltype(auto) in_thread_arena(int threads, F&& f) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  return arena.execute(std::forward<F>(f));
}

/// Calls chunk(k, begin, end) for every chunk k of [0, n) cut into pieces of `size` items
/// (the last one shorter), possibly in parallel and in any order; the caller makes each
/// chunk's effects independent and combines them by k. n / size + 1 calls.
template <class F>
void for_each_chunk(std::size_t n, std::size_t size, F&& chunk) {
  const std::size_t chunks = (n + size - 1) / size;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) chunk(k, k * size, std::min(n, (k + 1) * size));
  });
}

/// The number of chunks for_each_chunk cuts n items into.
inline std::size_t chunk_count(std::size_t n, std::size_t size) { return (n + size - 1) / size; }

}  // namespace dfn::mesher
