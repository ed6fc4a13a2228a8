#include "envmap/accel/embree_device.h"

#include "envmap/core/error.h"

namespace envmap {
namespace {

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "none";
    case RTC_ERROR_UNKNOWN:
      return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unrecognised code";
  }
}

}  // namespace

EmbreeDevice::EmbreeDevice() : m_errors(std::make_unique<ErrorLog>()) {
  m_device = rtcNewDevice(nullptr);
  if (!m_device) {
    // No device, so no callback yet: rtcGetDeviceError(nullptr) holds the creation error.
    throw Error(concat("Embree: rtcNewDevice failed: ", error_name(rtcGetDeviceError(nullptr))));
  }
  rtcSetDeviceErrorFunction(m_device, &EmbreeDevice::record_error, m_errors.get());
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(m_device); }

void EmbreeDevice::record_error(void* user, RTCError code, const char* message) noexcept {
  // Runs on whichever thread Embree hit the error on (possibly a builder thread): only record.
  try {
    auto* log = static_cast<ErrorLog*>(user);
    std::lock_guard<std::mutex> lock(log->mutex);
    if (log->message.empty()) {
      log->message = concat("Embree error (", error_name(code), "): ", message ? message : "");
    }
  } catch (...) {
    // Out of memory while formatting: nothing safe to do in a C callback.
  }
}

void EmbreeDevice::check(const char* what) const {
  std::string message;
  {
    std::lock_guard<std::mutex> lock(m_errors->mutex);
    message.swap(m_errors->message);
  }
  if (!message.empty()) throw Error(concat(what, ": ", message));
}

}  // namespace envmap
