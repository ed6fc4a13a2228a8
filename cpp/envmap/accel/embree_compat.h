#pragma once
// The only place Embree 3 and Embree 4 differ for envmap. ENVMAP_EMBREE_MAJOR (3 or 4) is
// defined by third_party/dependencies.cmake. Everything else in accel/ calls these wrappers.
//
// Differences covered: the header directory; rtcIntersect1/rtcOccluded1/rtcIntersect16, which in
// Embree 3 take an RTCIntersectContext (initialised by rtcInitIntersectContext) and in Embree 4
// take optional RTCIntersectArguments (nullptr = defaults). Shared by both and used unchanged:
// devices, scenes, RTC_GEOMETRY_TYPE_TRIANGLE and RTC_GEOMETRY_TYPE_SPHERE_POINT, buffers,
// RTC_SCENE_FLAG_ROBUST, build quality, RTCRayHit / RTCRayHit16 layouts, RTC_INVALID_GEOMETRY_ID.

#if !defined(ENVMAP_EMBREE_MAJOR)
#error "ENVMAP_EMBREE_MAJOR must be defined (3 or 4) by the build"
#elif ENVMAP_EMBREE_MAJOR == 4
#include <embree4/rtcore.h>
#elif ENVMAP_EMBREE_MAJOR == 3
#include <embree3/rtcore.h>
#else
#error "ENVMAP_EMBREE_MAJOR must be 3 or 4"
#endif

namespace envmap::embree {

/// Closest hit of one ray; rayhit.hit.geomID stays RTC_INVALID_GEOMETRY_ID on a miss.
inline void intersect1(RTCScene scene, RTCRayHit& rayhit) {
#if ENVMAP_EMBREE_MAJOR == 4
  rtcIntersect1(scene, &rayhit, nullptr);
#else
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene, &context, &rayhit);
#endif
}

/// Any hit of one ray; ray.tfar becomes -inf when something is hit.
inline void occluded1(RTCScene scene, RTCRay& ray) {
#if ENVMAP_EMBREE_MAJOR == 4
  rtcOccluded1(scene, &ray, nullptr);
#else
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(scene, &context, &ray);
#endif
}

/// Closest hits of a packet of 16 rays; valid[k] = -1 marks active lanes, 0 inactive ones.
/// `valid` and `rayhits` must be 64-byte aligned.
inline void intersect16(const int* valid, RTCScene scene, RTCRayHit16& rayhits) {
#if ENVMAP_EMBREE_MAJOR == 4
  rtcIntersect16(valid, scene, &rayhits, nullptr);
#else
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, scene, &context, &rayhits);
#endif
}

}  // namespace envmap::embree
