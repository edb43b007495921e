#pragma once
// When a run has converged, judged honestly for every task (issue 12):
// every feature within its own threshold of s_d (μ and the ellipse moments
// relative to their desired value), the vision phase and each secondary
// segment judged separately with the paper's criteria (§4.1: error < 1e-3
// before the first segment, < 2e-3 during the segments, speed within 2 %),
// and, in simulate, the camera's pose error to the desired pose modulo the
// free motions of the virtual linkage (what a user of the task cares about).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

#include "visp_ext/TrajectoryTracking.h"

namespace primservo {

/// Moments (μ, n20, n11, n02) are judged relative to their desired value.
constexpr double kMomentRelativeTolerance = 0.02;
/// During a secondary segment every threshold is this many times larger (paper: 2e-3 against 1e-3).
constexpr double kSegmentThresholdFactor = 2.0;
/// During a segment, the mean speed along its axis within this fraction of the commanded one.
constexpr double kSegmentSpeedTolerance = 0.02;

/// What a run did, iteration by iteration (tracked iterations only).
struct RunHistory {
  std::vector<int> iteration;
  std::vector<std::vector<double>> error;      ///< s − s_d (angles not yet wrapped)
  std::vector<std::array<double, 6>> velocity;  ///< applied (simulate) or commanded (run), camera frame
  std::vector<vpHomogeneousMatrix> cMo;         ///< simulate only: the true pose at that iteration
};

/// Threshold of each feature: `threshold` for positions (ρ, x, y, xc, yc,
/// normalised units) and angles (θ, rad); kMomentRelativeTolerance × |s_d| for
/// μ, n20, n02, and × sqrt(|n20_d n02_d|) for n11.
std::vector<double> featureThresholds(const std::vector<std::string> &names, const std::vector<double> &s_d,
                                      double threshold);

/// s − s_d with the line angles wrapped to (−π, π].
std::vector<double> featureError(const std::vector<std::string> &names, const std::vector<double> &raw_error);

struct PoseError {
  double translation_mm = 0;
  double rotation_deg = 0;
};

/// The displacement cdMc = cdMo cMo⁻¹ with its part along the free motions
/// removed: cdMc = exp(K a) M_r with a chosen by Gauss–Newton on log M_r
/// (least squares, rotations weighted by the distance to the object), and
/// M_r reported as translation (mm) and rotation angle (deg). `kernel` is Ker L
/// at s_d (6 × m, camera frame at the desired pose; m may be 0).
PoseError poseErrorModuloFreeMotions(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo,
                                     const vpMatrix &kernel);

struct JudgeInput {
  std::vector<std::string> names;
  std::vector<double> s_d;
  double threshold = 1e-3;
  std::vector<TrajectorySegment> segments;
  int iterations_done = 0;
  bool ended_cleanly = true;  ///< no tracking loss, no error
  std::optional<vpHomogeneousMatrix> cdMo;
  vpMatrix kernel;
};

/// The summary.json keys of the criteria: `converged`, `convergence_iteration`,
/// `feature_thresholds`, `phases` (vision, then one per segment reached, with its largest
/// ‖s − s_d‖, its mean over the segment's second half `steady_err_norm`, and its speed ratio) and
/// `pose_error` ({translation_mm, rotation_deg} at the last iteration, or null).
nlohmann::json judgeRun(const RunHistory &history, const JudgeInput &input);

}  // namespace primservo
