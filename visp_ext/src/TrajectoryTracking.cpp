#include "visp_ext/TrajectoryTracking.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace primservo {
namespace {
const char *const kAxisNames[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};

bool inSegment(const TrajectorySegment &segment, int iteration) {
  return iteration >= segment.from && iteration < segment.to;
}
}  // namespace

int cameraAxisIndex(const std::string &name) {
  for (int i = 0; i < 6; ++i)
    if (name == kAxisNames[i]) return i;
  return -1;
}

std::string cameraAxisName(int index) {
  if (index < 0 || index > 5) throw std::out_of_range("camera axis index must be in 0..5");
  return kAxisNames[index];
}

double trajectoryWeight(const vpMatrix &free_motion_projector, int axis) {
  const double p_aa = free_motion_projector[axis][axis];
  // P is an orthogonal projector: P_aa = |P 1_a|² lies in [0, 1].
  if (p_aa < 1e-9) {
    throw std::invalid_argument("axis " + cameraAxisName(axis) +
                                " is fully constrained by the vision task: no free motion along it");
  }
  return 1.0 / p_aa;
}

TrajectorySchedule::TrajectorySchedule(std::vector<TrajectorySegment> segments)
    : segments_(std::move(segments)),
      weights_(segments_.size(), 1.0),
      displacement_(segments_.size(), 0.0) {}

void TrajectorySchedule::setWeights(const vpMatrix &free_motion_projector) {
  for (size_t k = 0; k < segments_.size(); ++k) {
    try {
      weights_[k] = trajectoryWeight(free_motion_projector, segments_[k].axis);
    } catch (const std::invalid_argument &error) {
      throw ConstrainedAxis(k, error.what());
    }
  }
}

bool TrajectorySchedule::active(int iteration) const {
  for (const auto &segment : segments_)
    if (inSegment(segment, iteration)) return true;
  return false;
}

std::string TrajectorySchedule::phase(int iteration) const {
  std::string phase;
  for (const auto &segment : segments_) {
    if (!inSegment(segment, iteration)) continue;
    char text[64];
    std::snprintf(text, sizeof text, "%s%s=%+g", phase.empty() ? "" : ",",
                  kAxisNames[segment.axis], segment.velocity);
    phase += text;
  }
  return phase.empty() ? "vision" : phase;
}

SecondaryTerms TrajectorySchedule::terms(int iteration, double dt) const {
  SecondaryTerms terms;
  for (size_t k = 0; k < segments_.size(); ++k) {
    const auto &segment = segments_[k];
    if (!inSegment(segment, iteration)) continue;
    const double t = (iteration - segment.from) * dt;
    const double beta = weights_[k];
    terms.g_s[segment.axis] += beta * (displacement_[k] - segment.velocity * t);  // eq. (20)
    terms.dg_s_dt[segment.axis] += -beta * segment.velocity;
  }
  return terms;
}

void TrajectorySchedule::advance(int iteration, const vpColVector &v, double dt) {
  for (size_t k = 0; k < segments_.size(); ++k)
    if (inSegment(segments_[k], iteration)) displacement_[k] += v[segments_[k].axis] * dt;
}

}  // namespace primservo
