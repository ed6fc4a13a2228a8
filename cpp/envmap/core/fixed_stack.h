#pragma once
/// A stack of at most N trivially copyable values in storage that is NOT initialised: a
/// std::array<T, N> of a type with member initialisers writes all N elements on construction,
/// which for the ray tracer's path stack (kMaxRaytraceDepth + 2 frames of 80 bytes) cost more
/// per path than the frames it used. Elements are written by push() only; no heap, no checks
/// beyond a debug assert (callers bound the depth).

#include <cassert>
#include <cstddef>
#include <cstring>
#include <type_traits>

namespace envmap {

template <typename T, std::size_t N>
class FixedStack {
  static_assert(std::is_trivially_copyable<T>::value, "FixedStack copies values bytewise");

 public:
  FixedStack() {}  // leaves m_storage uninitialised on purpose
  FixedStack(const FixedStack&) = delete;
  FixedStack& operator=(const FixedStack&) = delete;

  bool empty() const { return m_size == 0; }
  std::size_t size() const { return m_size; }
  void clear() { m_size = 0; }
  void push(const T& value) {
    assert(m_size < N);
    std::memcpy(static_cast<void*>(&m_storage[m_size * sizeof(T)]), &value, sizeof(T));
    ++m_size;
  }
  /// Removes the top element (the stack must not be empty), copied into `into`: once, straight
  /// from the storage (returning it by value copied it twice, via a default-initialised local).
  void pop(T& into) {
    assert(m_size > 0);
    --m_size;
    std::memcpy(static_cast<void*>(&into), &m_storage[m_size * sizeof(T)], sizeof(T));
  }

 private:
  alignas(T) unsigned char m_storage[N * sizeof(T)];
  std::size_t m_size = 0;
};

}  // namespace envmap
