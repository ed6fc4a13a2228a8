// EmbreeDevice: Embree's error callback records, check() throws envmap::Error once and clears.
#include "envmap/accel/embree_device.h"

#include <gtest/gtest.h>

#include <string>

#include "envmap/core/error.h"

namespace envmap {
namespace {

TEST(EmbreeDeviceTest, CheckThrowsTheRecordedEmbreeErrorOnceThenClears) {
  EmbreeDevice device;
  EXPECT_NO_THROW(device.check("fresh device"));
  RTCGeometry geometry = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree rejects a vertex stride that is not a multiple of 4 bytes: reported via the callback.
  rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 13, 3);
  try {
    device.check("setting a bad buffer");
    ADD_FAILURE() << "expected envmap::Error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("setting a bad buffer"), std::string::npos) << message;
    EXPECT_NE(message.find("Embree error"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(device.check("after the error was reported"));
  rtcReleaseGeometry(geometry);
}

}  // namespace
}  // namespace envmap
