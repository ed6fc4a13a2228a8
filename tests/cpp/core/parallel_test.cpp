#include "envmap/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "envmap/core/error.h"

namespace envmap {

// Every index is visited exactly once and chunk boundaries do not depend on the thread count.
TEST(ParallelFor, ChunksAreFixedByCountAndGrain) {
  for (int threads : {1, 2, 0}) {
    std::vector<int> chunk_of(1003, -1);
    parallel_for(chunk_of.size(), 64, threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) chunk_of[i] = int(b / 64);
    });
    for (std::size_t i = 0; i < chunk_of.size(); ++i) ASSERT_EQ(chunk_of[i], int(i / 64)) << "index " << i << " threads " << threads;
  }
}

TEST(ParallelFor, RethrowsTheBodysException) {
  EXPECT_THROW(parallel_for(100, 1, 2, [](std::size_t b, std::size_t) {
                 if (b == 57) throw std::runtime_error("boom");
               }),
               std::runtime_error);
}

TEST(ParallelFor, RejectsNegativeThreadCount) {
  EXPECT_THROW(parallel_for(10, 1, -1, [](std::size_t, std::size_t) {}), InvalidArgument);
}

}  // namespace envmap
