#pragma once
// A point of the scene tracked as a dot with ViSP's vpDot2: a dark blob on a
// lighter surface, its centre of gravity the measured image point (x, y).

#include <memory>

#include <visp3/core/vpCameraParameters.h>

#include "Task.h"
#include "Tracking.h"

namespace primservo {

std::unique_ptr<PrimitiveTracker> makeDotTracker(const TrackerSpec &settings, const vpCameraParameters &cam);

}  // namespace primservo
