#pragma once
/// Parallel loops. The only user of TBB; everything else calls these.
///
/// Determinism: work is split into chunks fixed by (count, grain) alone, never by the number
/// of threads, and each chunk is processed by exactly one call of `body`. A body that writes
/// only its own chunk's outputs gives identical results for any thread count.

#include <cstddef>
#include <functional>

namespace envmap {

/// Number of hardware threads TBB would use by default.
int hardware_threads();

/// Calls body(begin, end) for the chunks [k*grain, min((k+1)*grain, count)) on at most
/// `threads` threads (0 = all hardware threads, 1 = serially on the calling thread).
/// An exception thrown by a body cancels the remaining chunks and is rethrown to the caller.
void parallel_for(std::size_t count, std::size_t grain, int threads,
                  const std::function<void(std::size_t begin, std::size_t end)>& body);

}  // namespace envmap
