#pragma once
/*!
  \file TrajectoryTracking.h
  The paper's secondary cost (eq. 19–21): track a constant velocity V along one
  camera axis a (vx … wz) with the motions the vision task leaves free,

    h_s = ½ β (x(t) − x0 − V t)²,   g_s = β (x(t) − x0 − V t) 1_a,
    ∂g_s/∂t = −β V 1_a                                        (eq. 20)

  x(t) − x0 is the camera's displacement along the axis since the segment
  began, integrated from the commanded velocity. At e = 0 the commanded
  motion is T_c = β V (I − W⁺W) 1_a (eq. 21); its component along a equals V
  when β = 1 / [(I − W⁺W)]_aa (the paper's β_x = β/α_d² for the cylinder).
*/

#include <stdexcept>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include "visp_ext/TaskFunction.h"

namespace primservo {

/// Index 0..5 of a camera axis name "vx", "vy", "vz", "wx", "wy", "wz"; -1 if unknown.
int cameraAxisIndex(const std::string &name);
/// Name of camera axis 0..5.
std::string cameraAxisName(int index);

/// One segment of the schedule: velocity along an axis on iterations [from, to).
struct TrajectorySegment {
  int axis = 0;           ///< 0..5: vx, vy, vz, wx, wy, wz
  double velocity = 0.0;  ///< m/s or rad/s
  int from = 0;
  int to = 0;
};

/// Weight β = 1/[(I − W⁺W)]_aa that makes the free motion along `axis` equal
/// to the commanded speed at e = 0. Throws std::invalid_argument when the
/// vision task constrains that axis completely ([I − W⁺W]_aa ≈ 0).
double trajectoryWeight(const vpMatrix &free_motion_projector, int axis);

/// A segment asks for motion along an axis the vision task constrains completely.
class ConstrainedAxis : public std::invalid_argument {
 public:
  ConstrainedAxis(size_t segment, const std::string &what) : std::invalid_argument(what), segment(segment) {}
  size_t segment;  ///< index of the offending segment
};

/// A schedule of trajectory-tracking segments, as in the paper's §4.1
/// (+5 cm/s on [200, 380), −5 cm/s on [420, 630) along x).
class TrajectorySchedule {
 public:
  TrajectorySchedule() = default;
  explicit TrajectorySchedule(std::vector<TrajectorySegment> segments);

  /// Sets every segment's β from the task's free-motion projector (at s_d).
  /// Throws ConstrainedAxis naming the first segment whose axis has no free motion.
  void setWeights(const vpMatrix &free_motion_projector);

  bool empty() const { return segments_.empty(); }
  bool active(int iteration) const;
  /// "vision" outside the segments, else e.g. "vx=+0.05".
  std::string phase(int iteration) const;

  /// g_s and ∂g_s/∂t (eq. 20) at an iteration, summed over active segments.
  SecondaryTerms terms(int iteration, double dt) const;
  /// Accounts for the velocity v (camera frame) commanded at `iteration` over dt.
  void advance(int iteration, const vpColVector &v, double dt);

  const std::vector<TrajectorySegment> &segments() const { return segments_; }
  const std::vector<double> &weights() const { return weights_; }

 private:
  std::vector<TrajectorySegment> segments_;
  std::vector<double> weights_;       ///< β per segment
  std::vector<double> displacement_;  ///< x(t) − x0 per segment
};

}  // namespace primservo
