#include "envmap/geometry/teapot.h"

#include <cmath>
#include <cstddef>
#include <unordered_map>
#include <utility>

#include "envmap/core/error.h"

namespace envmap {
namespace {

// Newell's data as published (1-based in the original; zero-based here), z up.
// Four points (205, 206, 216, 223 one-based) are in the data but used by no patch.
// clang-format off
const std::array<Vec3, kTeapotControlPointCount> kControlPoints = {{
    Vec3{1.4f, 0.0f, 2.4f}, Vec3{1.4f, -0.784f, 2.4f}, Vec3{0.784f, -1.4f, 2.4f}, Vec3{0.0f, -1.4f, 2.4f},
    Vec3{1.3375f, 0.0f, 2.53125f}, Vec3{1.3375f, -0.749f, 2.53125f}, Vec3{0.749f, -1.3375f, 2.53125f}, Vec3{0.0f, -1.3375f, 2.53125f},
    Vec3{1.4375f, 0.0f, 2.53125f}, Vec3{1.4375f, -0.805f, 2.53125f}, Vec3{0.805f, -1.4375f, 2.53125f}, Vec3{0.0f, -1.4375f, 2.53125f},
    Vec3{1.5f, 0.0f, 2.4f}, Vec3{1.5f, -0.84f, 2.4f}, Vec3{0.84f, -1.5f, 2.4f}, Vec3{0.0f, -1.5f, 2.4f},
    Vec3{-0.784f, -1.4f, 2.4f}, Vec3{-1.4f, -0.784f, 2.4f}, Vec3{-1.4f, 0.0f, 2.4f}, Vec3{-0.749f, -1.3375f, 2.53125f},
    Vec3{-1.3375f, -0.749f, 2.53125f}, Vec3{-1.3375f, 0.0f, 2.53125f}, Vec3{-0.805f, -1.4375f, 2.53125f}, Vec3{-1.4375f, -0.805f, 2.53125f},
    Vec3{-1.4375f, 0.0f, 2.53125f}, Vec3{-0.84f, -1.5f, 2.4f}, Vec3{-1.5f, -0.84f, 2.4f}, Vec3{-1.5f, 0.0f, 2.4f},
    Vec3{-1.4f, 0.784f, 2.4f}, Vec3{-0.784f, 1.4f, 2.4f}, Vec3{0.0f, 1.4f, 2.4f}, Vec3{-1.3375f, 0.749f, 2.53125f},
    Vec3{-0.749f, 1.3375f, 2.53125f}, Vec3{0.0f, 1.3375f, 2.53125f}, Vec3{-1.4375f, 0.805f, 2.53125f}, Vec3{-0.805f, 1.4375f, 2.53125f},
    Vec3{0.0f, 1.4375f, 2.53125f}, Vec3{-1.5f, 0.84f, 2.4f}, Vec3{-0.84f, 1.5f, 2.4f}, Vec3{0.0f, 1.5f, 2.4f},
    Vec3{0.784f, 1.4f, 2.4f}, Vec3{1.4f, 0.784f, 2.4f}, Vec3{0.749f, 1.3375f, 2.53125f}, Vec3{1.3375f, 0.749f, 2.53125f},
    Vec3{0.805f, 1.4375f, 2.53125f}, Vec3{1.4375f, 0.805f, 2.53125f}, Vec3{0.84f, 1.5f, 2.4f}, Vec3{1.5f, 0.84f, 2.4f},
    Vec3{1.75f, 0.0f, 1.875f}, Vec3{1.75f, -0.98f, 1.875f}, Vec3{0.98f, -1.75f, 1.875f}, Vec3{0.0f, -1.75f, 1.875f},
    Vec3{2.0f, 0.0f, 1.35f}, Vec3{2.0f, -1.12f, 1.35f}, Vec3{1.12f, -2.0f, 1.35f}, Vec3{0.0f, -2.0f, 1.35f},
    Vec3{2.0f, 0.0f, 0.9f}, Vec3{2.0f, -1.12f, 0.9f}, Vec3{1.12f, -2.0f, 0.9f}, Vec3{0.0f, -2.0f, 0.9f},
    Vec3{-0.98f, -1.75f, 1.875f}, Vec3{-1.75f, -0.98f, 1.875f}, Vec3{-1.75f, 0.0f, 1.875f}, Vec3{-1.12f, -2.0f, 1.35f},
    Vec3{-2.0f, -1.12f, 1.35f}, Vec3{-2.0f, 0.0f, 1.35f}, Vec3{-1.12f, -2.0f, 0.9f}, Vec3{-2.0f, -1.12f, 0.9f},
    Vec3{-2.0f, 0.0f, 0.9f}, Vec3{-1.75f, 0.98f, 1.875f}, Vec3{-0.98f, 1.75f, 1.875f}, Vec3{0.0f, 1.75f, 1.875f},
    Vec3{-2.0f, 1.12f, 1.35f}, Vec3{-1.12f, 2.0f, 1.35f}, Vec3{0.0f, 2.0f, 1.35f}, Vec3{-2.0f, 1.12f, 0.9f},
    Vec3{-1.12f, 2.0f, 0.9f}, Vec3{0.0f, 2.0f, 0.9f}, Vec3{0.98f, 1.75f, 1.875f}, Vec3{1.75f, 0.98f, 1.875f},
    Vec3{1.12f, 2.0f, 1.35f}, Vec3{2.0f, 1.12f, 1.35f}, Vec3{1.12f, 2.0f, 0.9f}, Vec3{2.0f, 1.12f, 0.9f},
    Vec3{2.0f, 0.0f, 0.45f}, Vec3{2.0f, -1.12f, 0.45f}, Vec3{1.12f, -2.0f, 0.45f}, Vec3{0.0f, -2.0f, 0.45f},
    Vec3{1.5f, 0.0f, 0.225f}, Vec3{1.5f, -0.84f, 0.225f}, Vec3{0.84f, -1.5f, 0.225f}, Vec3{0.0f, -1.5f, 0.225f},
    Vec3{1.5f, 0.0f, 0.15f}, Vec3{1.5f, -0.84f, 0.15f}, Vec3{0.84f, -1.5f, 0.15f}, Vec3{0.0f, -1.5f, 0.15f},
    Vec3{-1.12f, -2.0f, 0.45f}, Vec3{-2.0f, -1.12f, 0.45f}, Vec3{-2.0f, 0.0f, 0.45f}, Vec3{-0.84f, -1.5f, 0.225f},
    Vec3{-1.5f, -0.84f, 0.225f}, Vec3{-1.5f, 0.0f, 0.225f}, Vec3{-0.84f, -1.5f, 0.15f}, Vec3{-1.5f, -0.84f, 0.15f},
    Vec3{-1.5f, 0.0f, 0.15f}, Vec3{-2.0f, 1.12f, 0.45f}, Vec3{-1.12f, 2.0f, 0.45f}, Vec3{0.0f, 2.0f, 0.45f},
    Vec3{-1.5f, 0.84f, 0.225f}, Vec3{-0.84f, 1.5f, 0.225f}, Vec3{0.0f, 1.5f, 0.225f}, Vec3{-1.5f, 0.84f, 0.15f},
    Vec3{-0.84f, 1.5f, 0.15f}, Vec3{0.0f, 1.5f, 0.15f}, Vec3{1.12f, 2.0f, 0.45f}, Vec3{2.0f, 1.12f, 0.45f},
    Vec3{0.84f, 1.5f, 0.225f}, Vec3{1.5f, 0.84f, 0.225f}, Vec3{0.84f, 1.5f, 0.15f}, Vec3{1.5f, 0.84f, 0.15f},
    Vec3{-1.6f, 0.0f, 2.025f}, Vec3{-1.6f, -0.3f, 2.025f}, Vec3{-1.5f, -0.3f, 2.25f}, Vec3{-1.5f, 0.0f, 2.25f},
    Vec3{-2.3f, 0.0f, 2.025f}, Vec3{-2.3f, -0.3f, 2.025f}, Vec3{-2.5f, -0.3f, 2.25f}, Vec3{-2.5f, 0.0f, 2.25f},
    Vec3{-2.7f, 0.0f, 2.025f}, Vec3{-2.7f, -0.3f, 2.025f}, Vec3{-3.0f, -0.3f, 2.25f}, Vec3{-3.0f, 0.0f, 2.25f},
    Vec3{-2.7f, 0.0f, 1.8f}, Vec3{-2.7f, -0.3f, 1.8f}, Vec3{-3.0f, -0.3f, 1.8f}, Vec3{-3.0f, 0.0f, 1.8f},
    Vec3{-1.5f, 0.3f, 2.25f}, Vec3{-1.6f, 0.3f, 2.025f}, Vec3{-2.5f, 0.3f, 2.25f}, Vec3{-2.3f, 0.3f, 2.025f},
    Vec3{-3.0f, 0.3f, 2.25f}, Vec3{-2.7f, 0.3f, 2.025f}, Vec3{-3.0f, 0.3f, 1.8f}, Vec3{-2.7f, 0.3f, 1.8f},
    Vec3{-2.7f, 0.0f, 1.575f}, Vec3{-2.7f, -0.3f, 1.575f}, Vec3{-3.0f, -0.3f, 1.35f}, Vec3{-3.0f, 0.0f, 1.35f},
    Vec3{-2.5f, 0.0f, 1.125f}, Vec3{-2.5f, -0.3f, 1.125f}, Vec3{-2.65f, -0.3f, 0.9375f}, Vec3{-2.65f, 0.0f, 0.9375f},
    Vec3{-2.0f, -0.3f, 0.9f}, Vec3{-1.9f, -0.3f, 0.6f}, Vec3{-1.9f, 0.0f, 0.6f}, Vec3{-3.0f, 0.3f, 1.35f},
    Vec3{-2.7f, 0.3f, 1.575f}, Vec3{-2.65f, 0.3f, 0.9375f}, Vec3{-2.5f, 0.3f, 1.125f}, Vec3{-1.9f, 0.3f, 0.6f},
    Vec3{-2.0f, 0.3f, 0.9f}, Vec3{1.7f, 0.0f, 1.425f}, Vec3{1.7f, -0.66f, 1.425f}, Vec3{1.7f, -0.66f, 0.6f},
    Vec3{1.7f, 0.0f, 0.6f}, Vec3{2.6f, 0.0f, 1.425f}, Vec3{2.6f, -0.66f, 1.425f}, Vec3{3.1f, -0.66f, 0.825f},
    Vec3{3.1f, 0.0f, 0.825f}, Vec3{2.3f, 0.0f, 2.1f}, Vec3{2.3f, -0.25f, 2.1f}, Vec3{2.4f, -0.25f, 2.025f},
    Vec3{2.4f, 0.0f, 2.025f}, Vec3{2.7f, 0.0f, 2.4f}, Vec3{2.7f, -0.25f, 2.4f}, Vec3{3.3f, -0.25f, 2.4f},
    Vec3{3.3f, 0.0f, 2.4f}, Vec3{1.7f, 0.66f, 0.6f}, Vec3{1.7f, 0.66f, 1.425f}, Vec3{3.1f, 0.66f, 0.825f},
    Vec3{2.6f, 0.66f, 1.425f}, Vec3{2.4f, 0.25f, 2.025f}, Vec3{2.3f, 0.25f, 2.1f}, Vec3{3.3f, 0.25f, 2.4f},
    Vec3{2.7f, 0.25f, 2.4f}, Vec3{2.8f, 0.0f, 2.475f}, Vec3{2.8f, -0.25f, 2.475f}, Vec3{3.525f, -0.25f, 2.49375f},
    Vec3{3.525f, 0.0f, 2.49375f}, Vec3{2.9f, 0.0f, 2.475f}, Vec3{2.9f, -0.15f, 2.475f}, Vec3{3.45f, -0.15f, 2.5125f},
    Vec3{3.45f, 0.0f, 2.5125f}, Vec3{2.8f, 0.0f, 2.4f}, Vec3{2.8f, -0.15f, 2.4f}, Vec3{3.2f, -0.15f, 2.4f},
    Vec3{3.2f, 0.0f, 2.4f}, Vec3{3.525f, 0.25f, 2.49375f}, Vec3{2.8f, 0.25f, 2.475f}, Vec3{3.45f, 0.15f, 2.5125f},
    Vec3{2.9f, 0.15f, 2.475f}, Vec3{3.2f, 0.15f, 2.4f}, Vec3{2.8f, 0.15f, 2.4f}, Vec3{0.0f, 0.0f, 3.15f},
    Vec3{0.0f, -0.002f, 3.15f}, Vec3{0.002f, 0.0f, 3.15f}, Vec3{0.8f, 0.0f, 3.15f}, Vec3{0.8f, -0.45f, 3.15f},
    Vec3{0.45f, -0.8f, 3.15f}, Vec3{0.0f, -0.8f, 3.15f}, Vec3{0.0f, 0.0f, 2.85f}, Vec3{0.2f, 0.0f, 2.7f},
    Vec3{0.2f, -0.112f, 2.7f}, Vec3{0.112f, -0.2f, 2.7f}, Vec3{0.0f, -0.2f, 2.7f}, Vec3{0.002f, 0.0f, 3.15f},
    Vec3{-0.45f, -0.8f, 3.15f}, Vec3{-0.8f, -0.45f, 3.15f}, Vec3{-0.8f, 0.0f, 3.15f}, Vec3{-0.112f, -0.2f, 2.7f},
    Vec3{-0.2f, -0.112f, 2.7f}, Vec3{-0.2f, 0.0f, 2.7f}, Vec3{0.0f, 0.002f, 3.15f}, Vec3{-0.8f, 0.45f, 3.15f},
    Vec3{-0.45f, 0.8f, 3.15f}, Vec3{0.0f, 0.8f, 3.15f}, Vec3{-0.2f, 0.112f, 2.7f}, Vec3{-0.112f, 0.2f, 2.7f},
    Vec3{0.0f, 0.2f, 2.7f}, Vec3{0.45f, 0.8f, 3.15f}, Vec3{0.8f, 0.45f, 3.15f}, Vec3{0.112f, 0.2f, 2.7f},
    Vec3{0.2f, 0.112f, 2.7f}, Vec3{0.4f, 0.0f, 2.55f}, Vec3{0.4f, -0.224f, 2.55f}, Vec3{0.224f, -0.4f, 2.55f},
    Vec3{0.0f, -0.4f, 2.55f}, Vec3{1.3f, 0.0f, 2.55f}, Vec3{1.3f, -0.728f, 2.55f}, Vec3{0.728f, -1.3f, 2.55f},
    Vec3{0.0f, -1.3f, 2.55f}, Vec3{1.3f, 0.0f, 2.4f}, Vec3{1.3f, -0.728f, 2.4f}, Vec3{0.728f, -1.3f, 2.4f},
    Vec3{0.0f, -1.3f, 2.4f}, Vec3{-0.224f, -0.4f, 2.55f}, Vec3{-0.4f, -0.224f, 2.55f}, Vec3{-0.4f, 0.0f, 2.55f},
    Vec3{-0.728f, -1.3f, 2.55f}, Vec3{-1.3f, -0.728f, 2.55f}, Vec3{-1.3f, 0.0f, 2.55f}, Vec3{-0.728f, -1.3f, 2.4f},
    Vec3{-1.3f, -0.728f, 2.4f}, Vec3{-1.3f, 0.0f, 2.4f}, Vec3{-0.4f, 0.224f, 2.55f}, Vec3{-0.224f, 0.4f, 2.55f},
    Vec3{0.0f, 0.4f, 2.55f}, Vec3{-1.3f, 0.728f, 2.55f}, Vec3{-0.728f, 1.3f, 2.55f}, Vec3{0.0f, 1.3f, 2.55f},
    Vec3{-1.3f, 0.728f, 2.4f}, Vec3{-0.728f, 1.3f, 2.4f}, Vec3{0.0f, 1.3f, 2.4f}, Vec3{0.224f, 0.4f, 2.55f},
    Vec3{0.4f, 0.224f, 2.55f}, Vec3{0.728f, 1.3f, 2.55f}, Vec3{1.3f, 0.728f, 2.55f}, Vec3{0.728f, 1.3f, 2.4f},
    Vec3{1.3f, 0.728f, 2.4f}, Vec3{0.0f, 0.0f, 0.0f}, Vec3{1.5f, 0.0f, 0.15f}, Vec3{1.5f, 0.84f, 0.15f},
    Vec3{0.84f, 1.5f, 0.15f}, Vec3{0.0f, 1.5f, 0.15f}, Vec3{1.5f, 0.0f, 0.075f}, Vec3{1.5f, 0.84f, 0.075f},
    Vec3{0.84f, 1.5f, 0.075f}, Vec3{0.0f, 1.5f, 0.075f}, Vec3{1.425f, 0.0f, 0.0f}, Vec3{1.425f, 0.798f, 0.0f},
    Vec3{0.798f, 1.425f, 0.0f}, Vec3{0.0f, 1.425f, 0.0f}, Vec3{-0.84f, 1.5f, 0.15f}, Vec3{-1.5f, 0.84f, 0.15f},
    Vec3{-1.5f, 0.0f, 0.15f}, Vec3{-0.84f, 1.5f, 0.075f}, Vec3{-1.5f, 0.84f, 0.075f}, Vec3{-1.5f, 0.0f, 0.075f},
    Vec3{-0.798f, 1.425f, 0.0f}, Vec3{-1.425f, 0.798f, 0.0f}, Vec3{-1.425f, 0.0f, 0.0f}, Vec3{-1.5f, -0.84f, 0.15f},
    Vec3{-0.84f, -1.5f, 0.15f}, Vec3{0.0f, -1.5f, 0.15f}, Vec3{-1.5f, -0.84f, 0.075f}, Vec3{-0.84f, -1.5f, 0.075f},
    Vec3{0.0f, -1.5f, 0.075f}, Vec3{-1.425f, -0.798f, 0.0f}, Vec3{-0.798f, -1.425f, 0.0f}, Vec3{0.0f, -1.425f, 0.0f},
    Vec3{0.84f, -1.5f, 0.15f}, Vec3{1.5f, -0.84f, 0.15f}, Vec3{0.84f, -1.5f, 0.075f}, Vec3{1.5f, -0.84f, 0.075f},
    Vec3{0.798f, -1.425f, 0.0f}, Vec3{1.425f, -0.798f, 0.0f},
}};

const std::array<std::array<int, 16>, kTeapotPatchCount> kPatches = {{
    {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}},  // 0 rim
    {{3, 16, 17, 18, 7, 19, 20, 21, 11, 22, 23, 24, 15, 25, 26, 27}},  // 1 rim
    {{18, 28, 29, 30, 21, 31, 32, 33, 24, 34, 35, 36, 27, 37, 38, 39}},  // 2 rim
    {{30, 40, 41, 0, 33, 42, 43, 4, 36, 44, 45, 8, 39, 46, 47, 12}},  // 3 rim
    {{12, 13, 14, 15, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59}},  // 4 body
    {{15, 25, 26, 27, 51, 60, 61, 62, 55, 63, 64, 65, 59, 66, 67, 68}},  // 5 body
    {{27, 37, 38, 39, 62, 69, 70, 71, 65, 72, 73, 74, 68, 75, 76, 77}},  // 6 body
    {{39, 46, 47, 12, 71, 78, 79, 48, 74, 80, 81, 52, 77, 82, 83, 56}},  // 7 body
    {{56, 57, 58, 59, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95}},  // 8 body
    {{59, 66, 67, 68, 87, 96, 97, 98, 91, 99, 100, 101, 95, 102, 103, 104}},  // 9 body
    {{68, 75, 76, 77, 98, 105, 106, 107, 101, 108, 109, 110, 104, 111, 112, 113}},  // 10 body
    {{77, 82, 83, 56, 107, 114, 115, 84, 110, 116, 117, 88, 113, 118, 119, 92}},  // 11 body
    {{120, 121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135}},  // 12 handle
    {{123, 136, 137, 120, 127, 138, 139, 124, 131, 140, 141, 128, 135, 142, 143, 132}},  // 13 handle
    {{132, 133, 134, 135, 144, 145, 146, 147, 148, 149, 150, 151, 68, 152, 153, 154}},  // 14 handle
    {{135, 142, 143, 132, 147, 155, 156, 144, 151, 157, 158, 148, 154, 159, 160, 68}},  // 15 handle
    {{161, 162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176}},  // 16 spout
    {{164, 177, 178, 161, 168, 179, 180, 165, 172, 181, 182, 169, 176, 183, 184, 173}},  // 17 spout
    {{173, 174, 175, 176, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196}},  // 18 spout
    {{176, 183, 184, 173, 188, 197, 198, 185, 192, 199, 200, 189, 196, 201, 202, 193}},  // 19 spout
    {{203, 203, 203, 203, 206, 207, 208, 209, 210, 210, 210, 210, 211, 212, 213, 214}},  // 20 lid
    {{203, 203, 203, 203, 209, 216, 217, 218, 210, 210, 210, 210, 214, 219, 220, 221}},  // 21 lid
    {{203, 203, 203, 203, 218, 223, 224, 225, 210, 210, 210, 210, 221, 226, 227, 228}},  // 22 lid
    {{203, 203, 203, 203, 225, 229, 230, 206, 210, 210, 210, 210, 228, 231, 232, 211}},  // 23 lid
    {{211, 212, 213, 214, 233, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244}},  // 24 lid
    {{214, 219, 220, 221, 236, 245, 246, 247, 240, 248, 249, 250, 244, 251, 252, 253}},  // 25 lid
    {{221, 226, 227, 228, 247, 254, 255, 256, 250, 257, 258, 259, 253, 260, 261, 262}},  // 26 lid
    {{228, 231, 232, 211, 256, 263, 264, 233, 259, 265, 266, 237, 262, 267, 268, 241}},  // 27 lid
    {{269, 269, 269, 269, 278, 279, 280, 281, 274, 275, 276, 277, 270, 271, 272, 273}},  // 28 bottom
    {{269, 269, 269, 269, 281, 288, 289, 290, 277, 285, 286, 287, 273, 282, 283, 284}},  // 29 bottom
    {{269, 269, 269, 269, 290, 297, 298, 299, 287, 294, 295, 296, 284, 291, 292, 293}},  // 30 bottom
    {{269, 269, 269, 269, 299, 304, 305, 278, 296, 302, 303, 274, 293, 300, 301, 270}},  // 31 bottom
}};
// clang-format on

// Cubic Bernstein basis and its derivative at t.
void bernstein(double t, double b[4], double db[4]) {
  const double s = 1.0 - t;
  b[0] = s * s * s, b[1] = 3.0 * t * s * s, b[2] = 3.0 * t * t * s, b[3] = t * t * t;
  db[0] = -3.0 * s * s, db[1] = 3.0 * s * s - 6.0 * t * s, db[2] = 6.0 * t * s - 3.0 * t * t,
  db[3] = 3.0 * t * t;
}

// Joins positions that adjoining patches evaluate to within kWeldDistance of each other (they
// share control points, so they differ only by rounding) onto one representative, so the mesh
// has no cracks; vertices with the same representative and the same uv become one vertex.
class Welder {
 public:
  int add(const DVec3& p, const Vec2& uv, const DVec3& normal) {
    const int group = group_of(p);
    for (int v : m_group_vertices[group]) {
      if (m_mesh.uvs[v] == uv) {
        m_normal_sum[v] += normal;
        return v;
      }
    }
    const int v = int(m_mesh.positions.size());
    m_mesh.positions.push_back(Vec3(m_group_position[group]));
    m_mesh.uvs.push_back(uv);
    m_normal_sum.push_back(normal);
    m_vertex_group.push_back(group);
    m_group_vertices[group].push_back(v);
    return v;
  }

  // Normals of coincident vertices (a patch seam) are averaged where they agree within 60°, so
  // shading is continuous across seams but a crease, if the data had one, would stay sharp.
  Mesh finish() {
    m_mesh.normals.resize(m_mesh.positions.size());
    for (std::size_t v = 0; v < m_mesh.positions.size(); ++v) {
      const DVec3 own = glm::normalize(m_normal_sum[v]);
      DVec3 sum(0.0);
      for (int w : m_group_vertices[m_vertex_group[v]]) {
        const DVec3 other = glm::normalize(m_normal_sum[w]);
        if (glm::dot(own, other) > 0.5) sum += other;
      }
      m_mesh.normals[v] = Vec3(glm::normalize(sum));
    }
    remove_unused_vertices(m_mesh);  // e.g. the pole corner of each collapsed cell
    return std::move(m_mesh);
  }

  Mesh& mesh() { return m_mesh; }

 private:
  static constexpr double kWeldDistance = 1e-6;
  static constexpr double kCell = 1e-5;  // > kWeldDistance, so a match is in a neighbouring cell

  static std::int64_t cell_key(std::int64_t x, std::int64_t y, std::int64_t z) {
    constexpr std::int64_t kOffset = 1 << 20;  // 21 bits per axis: |coordinate| < 10 units
    return ((x + kOffset) << 42) | ((y + kOffset) << 21) | (z + kOffset);
  }

  int group_of(const DVec3& p) {
    const glm::i64vec3 c(glm::floor(p / kCell));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = m_cells.find(cell_key(c.x + dx, c.y + dy, c.z + dz));
          if (it == m_cells.end()) continue;
          for (int g : it->second) {
            if (glm::length(m_group_position[g] - p) < kWeldDistance) return g;
          }
        }
    const int g = int(m_group_position.size());
    m_group_position.push_back(p);
    m_group_vertices.emplace_back();
    m_cells[cell_key(c.x, c.y, c.z)].push_back(g);
    return g;
  }

  Mesh m_mesh;
  std::vector<DVec3> m_normal_sum;
  std::vector<int> m_vertex_group;
  std::vector<DVec3> m_group_position;
  std::vector<std::vector<int>> m_group_vertices;
  std::unordered_map<std::int64_t, std::vector<int>> m_cells;
};

}  // namespace

const std::array<Vec3, kTeapotControlPointCount>& teapot_control_points() { return kControlPoints; }

const std::array<std::array<int, 16>, kTeapotPatchCount>& teapot_patches() { return kPatches; }

TeapotPart teapot_part(int patch) {
  if (patch < 0 || patch >= kTeapotPatchCount) {
    throw InvalidArgument(concat("teapot_part: patch must be in [0, ", kTeapotPatchCount, "), got ", patch));
  }
  if (patch < 4) return TeapotPart::Rim;
  if (patch < 12) return TeapotPart::Body;
  if (patch < 16) return TeapotPart::Handle;
  if (patch < 20) return TeapotPart::Spout;
  if (patch < 28) return TeapotPart::Lid;
  return TeapotPart::Bottom;
}

Mesh make_teapot(int level, std::vector<std::uint8_t>* triangle_patch) {
  if (level < 1 || level > 512)
    throw InvalidArgument(concat("make_teapot: level must be in [1, 512], got ", level));
  Welder welder;
  if (triangle_patch) triangle_patch->clear();
  std::vector<double> b(4 * (level + 1)), db(4 * (level + 1));
  for (int k = 0; k <= level; ++k) bernstein(double(k) / level, &b[4 * k], &db[4 * k]);
  std::vector<int> grid((level + 1) * (level + 1));

  for (int patch = 0; patch < kTeapotPatchCount; ++patch) {
    DVec3 c[16];
    for (int k = 0; k < 16; ++k) {
      const Vec3 p = kControlPoints[kPatches[patch][k]];
      c[k] = DVec3(p.x, p.z, -p.y);  // z up -> y up (a rotation: orientation is preserved)
    }
    for (int i = 0; i <= level; ++i) {
      for (int j = 0; j <= level; ++j) {
        const double *bu = &b[4 * i], *dbu = &db[4 * i], *bv = &b[4 * j], *dbv = &db[4 * j];
        DVec3 p(0.0), pu(0.0), pv(0.0), puv(0.0);
        for (int r = 0; r < 4; ++r)
          for (int s = 0; s < 4; ++s) {
            const DVec3& q = c[4 * r + s];
            p += bu[r] * bv[s] * q, pu += dbu[r] * bv[s] * q, pv += bu[r] * dbv[s] * q,
                puv += dbu[r] * dbv[s] * q;
          }
        // In Newell's data ∂P/∂u × ∂P/∂v points into the teapot on every patch; outward is ∂v × ∂u.
        // Poles (a row of control points collapsed to one point): there ∂P/∂v vanishes (up to
        // rounding) like u·∂²P/∂u∂v, so the limit normal is ∂²P/∂u∂v × ∂P/∂u; likewise for columns.
        const double lu = glm::length(pu), lv = glm::length(pv);
        const DVec3 n = lv <= 1e-7 * lu   ? glm::cross(puv, pu)
                        : lu <= 1e-7 * lv ? glm::cross(pv, puv)
                                          : glm::cross(pv, pu);
        grid[i * (level + 1) + j] =
            welder.add(p, Vec2(float(double(i) / level), float(double(j) / level)), glm::normalize(n));
      }
    }
    Mesh& mesh = welder.mesh();
    const auto at = [&](int i, int j) { return grid[i * (level + 1) + j]; };
    for (int i = 0; i < level; ++i) {
      for (int j = 0; j < level; ++j) {
        // Counter-clockwise around ∂v × ∂u: (a, c, b) and (a, d, c) for the cell a b c d.
        const int a = at(i, j), bb = at(i + 1, j), cc = at(i + 1, j + 1), d = at(i, j + 1);
        for (const IVec3 tri : {IVec3(a, cc, bb), IVec3(a, d, cc)}) {
          const Vec3 p0 = mesh.positions[tri.x];
          // Exactly zero area only where welding collapsed a pole edge: those are dropped.
          if (glm::length(glm::cross(mesh.positions[tri.y] - p0, mesh.positions[tri.z] - p0)) == 0.0f)
            continue;
          mesh.triangles.push_back(tri);
          if (triangle_patch) triangle_patch->push_back(std::uint8_t(patch));
        }
      }
    }
  }
  return welder.finish();
}

}  // namespace envmap
