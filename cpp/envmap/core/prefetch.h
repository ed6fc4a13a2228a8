#pragma once
/// A software prefetch: code that knows the addresses of its coming reads some way ahead (batched
/// map lookups, batched environment samples) requests their cache lines first, so that the
/// misses overlap instead of coming one after the other.

namespace envmap {

/// Asks the caches for the line holding *p (no value changes; nothing without GCC or Clang).
template <typename T>
inline void prefetch_address(const T* p) {
#if defined(__GNUC__)
  // The empty asm keeps GCC 12 from deleting the prefetch together with its address arithmetic
  // (it does so when the address comes from a float-to-int conversion).
  asm volatile("" : : "r"(p));
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

}  // namespace envmap
