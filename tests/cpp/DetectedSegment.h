#pragma once
// A detected edge given by its two ends only (the tests of what is judged on
// segments: facing, sides, distance to a picked pixel).

#include "AutoDetect.h"

namespace primservo {

inline DetectedLine segmentBetween(double u0, double v0, double u1, double v1) {
  DetectedLine l;
  l.a.set_uv(u0, v0);
  l.b.set_uv(u1, v1);
  return l;
}

}  // namespace primservo
