#pragma once
/// A float vector whose new elements are left uninitialised (resize(n), FloatBuffer(n)) for
/// buffers that are written in full next: a conversion's output, a mip level. std::vector<float>
/// would first zero every value on one thread, and for a fresh allocation that is also where its
/// pages are faulted in; left to the writer, the parallel loop that fills the buffer touches the
/// pages in parallel. FloatBuffer(n, value) and assign() still fill.

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace envmap {

/// std::allocator whose construct() without arguments default-initialises (for float: nothing).
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

using FloatBuffer = std::vector<float, DefaultInitAllocator<float>>;

}  // namespace envmap
