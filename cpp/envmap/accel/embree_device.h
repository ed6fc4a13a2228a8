#pragma once
/// RAII owner of an RTCDevice (internal to accel/; Embree types do not leave this module).
///
/// Embree reports errors through a C callback. Throwing through C is undefined, so the callback
/// only records the first error (thread-safe); callers invoke check() after each Embree call that
/// can fail, which throws envmap::Error carrying Embree's code and message.

#include <memory>
#include <mutex>
#include <string>

#include "envmap/accel/embree_compat.h"

namespace envmap {

class EmbreeDevice {
 public:
  /// Creates a device with Embree's default configuration; throws envmap::Error on failure.
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return m_device; }

  /// Throws envmap::Error ("<what>: Embree error <code>: <message>") if an error was recorded
  /// since the last check, clearing it. Thread-safe.
  void check(const char* what) const;

 private:
  struct ErrorLog {
    std::mutex mutex;
    std::string message;  // empty = no error pending
  };
  static void record_error(void* user, RTCError code, const char* message) noexcept;

  std::unique_ptr<ErrorLog> m_errors;  // stable address for the callback's user pointer
  RTCDevice m_device = nullptr;
};

}  // namespace envmap
