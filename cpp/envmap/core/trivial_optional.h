#pragma once
/// An optional value of a trivially copyable type whose empty state leaves the value's storage
/// unset. std::optional's empty state is cheap on its own, but a struct holding std::optional
/// members is zeroed whole by GCC on construction: for shading's Interaction, made at every hit,
/// that zeroing of ~300 bytes was 8 of a mirror's 19 ns. Only what emplace() set may be read.

#include <new>
#include <type_traits>

namespace envmap {

template <typename T>
class TrivialOptional {
  static_assert(std::is_trivially_copyable<T>::value && std::is_trivially_destructible<T>::value,
                "TrivialOptional holds trivially copyable, trivially destructible values");

 public:
  TrivialOptional() {}  // storage deliberately unset: empty

  /// Makes the value T() (its default member initialisers) and returns it.
  T& emplace() {
    m_engaged = true;
    return *::new (static_cast<void*>(m_storage)) T();
  }
  bool has_value() const { return m_engaged; }
  explicit operator bool() const { return m_engaged; }

  /// The value; only when has_value().
  T& operator*() { return *value_ptr(); }
  const T& operator*() const { return *value_ptr(); }
  T* operator->() { return value_ptr(); }
  const T* operator->() const { return value_ptr(); }

 private:
  T* value_ptr() { return std::launder(reinterpret_cast<T*>(m_storage)); }
  const T* value_ptr() const { return std::launder(reinterpret_cast<const T*>(m_storage)); }

  alignas(T) unsigned char m_storage[sizeof(T)];
  bool m_engaged = false;
};

}  // namespace envmap
