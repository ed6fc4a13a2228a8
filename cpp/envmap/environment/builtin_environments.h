#pragma once
/// Built-in procedural environments, so scene files and envmap-render need nothing downloaded.
/// The same maps as python/envmap/environments.py (a test checks they agree to 1e-5): each is
/// a lat-long image W x W/2 x 3, linear RGB, texel (i, j) looking along the direction of
/// mapping.h at u = (i + 0.5) / W, v = (j + 0.5) / H. Evaluated in double, stored as float.

#include <string>
#include <vector>

#include "envmap/core/name_table.h"
#include "envmap/core/types.h"
#include "envmap/image/image.h"

namespace envmap {

/// The widest built-in map (as environments.MAX_WIDTH).
constexpr int kMaxBuiltinWidth = 65536;

/// An outdoor sky: a zenith-to-horizon gradient, a sun disc of angular radius
/// max(1°, 1.5 texels) and radiance `sun_intensity` at its centre with a glow, and below the
/// horizon a checkered ground plane one unit down, fading to haze (environments.sky).
/// Throws InvalidArgument unless width is even in [2, kMaxBuiltinWidth], sun_direction is
/// finite, non-zero with y >= 0, and sun_intensity is finite and > 0.
Image sky_environment(int width = 1024, const DVec3& sun_direction = DVec3(0.45, 0.55, 0.7),
                      double sun_intensity = 50.0);

/// Six hues by the dominant axis of the direction (+x red, -x cyan, +y green, -y magenta,
/// +z blue, -z yellow; ties to z, then y, then x) with a 30° lat/long grid at a quarter of
/// the hue, lines 1.5 texels wide; meridians stop at ±60° latitude except the four through
/// ±x and ±z (environments.axes). Throws InvalidArgument for a bad width.
Image axes_environment(int width = 512);

enum class BuiltinEnvironment { Sky, Axes };
inline constexpr NameTable<BuiltinEnvironment, 2> kBuiltinEnvironmentNames{
    "built-in environment", {{{"sky", BuiltinEnvironment::Sky}, {"axes", BuiltinEnvironment::Axes}}}};
/// The built-in called `name` at its default parameters; throws InvalidArgument listing the
/// names for an unknown one.
Image builtin_environment(const std::string& name, int width);

}  // namespace envmap
