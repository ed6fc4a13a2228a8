#include "envmap/core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "envmap/core/error.h"

namespace envmap {

int hardware_threads() { return tbb::info::default_concurrency(); }

void parallel_for(std::size_t count, std::size_t grain, int threads,
                  const std::function<void(std::size_t, std::size_t)>& body) {
  if (threads < 0) throw InvalidArgument(concat("threads must be >= 0 (0 = all cores), got ", threads));
  if (count == 0) return;
  grain = std::max<std::size_t>(grain, 1);
  const std::size_t chunks = (count + grain - 1) / grain;
  auto run_chunk = [&](std::size_t k) { body(k * grain, std::min(count, (k + 1) * grain)); };
  if (threads == 1 || chunks == 1) {
    for (std::size_t k = 0; k < chunks; ++k) run_chunk(k);
    return;
  }
  const int concurrency = threads == 0 ? hardware_threads() : threads;
  tbb::task_arena arena(concurrency);
  arena.execute([&] {
    // simple_partitioner with grain 1 over chunk indices: one task per chunk, so chunk
    // boundaries never depend on how TBB splits the range.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t k = r.begin(); k != r.end(); ++k) run_chunk(k);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace envmap
