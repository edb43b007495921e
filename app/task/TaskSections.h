#pragma once
// The sections of a task file, each read by one function from its Reader
// (TaskReader.h): every key known, every number finite and in its range
// (README, "Task files"), angles converted from degrees once, here.

#include <optional>
#include <string>
#include <vector>

#include "Task.h"
#include "TaskReader.h"

namespace primservo {

constexpr double kDegree = M_PI / 180.0;
constexpr size_t kMaxPrimitives = 64;  ///< scene: at most this many primitives

Primitive readPrimitive(const Reader &r);
CameraSpec readCamera(const Reader &r, const std::string &base_dir);
/// pose.desired / pose.initial: [tx, ty, tz] in metres, θu in degrees.
vpHomogeneousMatrix readPose(const Reader &r, const std::string &key);
ControlSpec readControl(const Reader &r);
std::optional<TargetMotion> readTarget(const Reader &r);
/// Velocities on rotation axes are deg/s in the file and rad/s in the result;
/// each must be within `limits` (control.max_velocity).
std::vector<TrajectorySegment> readSecondary(const Reader &r, const std::string &source, const VelocityLimits &limits);
TrackerSpec readTracker(const Reader &r);
RenderSpec readRender(const Reader &r);

}  // namespace primservo
