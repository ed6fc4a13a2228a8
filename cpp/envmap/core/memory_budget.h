#pragma once
/// A memory budget for the large buffers envmap allocates (images, cube faces, render
/// targets), so an absurd resolution is refused up front with the figure instead of ending in
/// std::bad_alloc or the kernel's OOM killer.
///
/// The budget is the environment variable ENVMAP_MEMORY_BUDGET if set — bytes, optionally with
/// a binary suffix K, M, G or T (also KiB, MiB, GiB, TiB; case-insensitive; fractions allowed,
/// e.g. "1.5G"), or "0" / "none" / "unlimited" for no budget — and otherwise half of the
/// machine's physical memory. It is read on every check, so it may be changed at run time.
/// The check is per buffer, not a running total: it stops one impossible allocation, it is
/// not an accountant.

#include <cstddef>
#include <string>

namespace envmap {

/// The budget in bytes (0 = unlimited). Throws InvalidArgument naming ENVMAP_MEMORY_BUDGET if
/// its value does not parse.
std::size_t memory_budget();

/// Throws InvalidArgument "<what> would need 37.2 GiB, over the budget of 11.7 GiB (set
/// ENVMAP_MEMORY_BUDGET)" if `bytes` exceeds memory_budget(). `what` names the buffer, e.g.
/// "a 100000x50000x3 float image".
void check_allocation(double bytes, const std::string& what);

/// `bytes` in the unit a person reads: "512 B", "3.0 KiB", "37.2 GiB".
std::string format_bytes(double bytes);

}  // namespace envmap
