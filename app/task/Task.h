#pragma once
// A task file, loaded: the immutable model of one servoing task (scene,
// camera, poses, control, secondary schedule, tracker and render settings).
// The loop's per-iteration state lives elsewhere (Pinocchio's model/data split).

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

#include "CommandSafety.h"
#include "Renderer.h"
#include "Scene.h"
#include "visp_ext/TargetMotionEstimator.h"
#include "visp_ext/TaskFunction.h"
#include "visp_ext/TrajectoryTracking.h"

namespace primservo {

/// A bad task file: `key` is the path of the offending entry ("scene[0].radius").
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string &source, const std::string &key, const std::string &message)
      : std::runtime_error(source + ": " + (key.empty() ? "" : key + ": ") + message), key_(key) {}
  const std::string &key() const { return key_; }

 private:
  std::string key_;
};

struct CameraSpec {
  vpCameraParameters cam;  ///< with distortion when the file gives kud/kdu
  unsigned width = 640;
  unsigned height = 480;
  bool distorted = false;
  /// The same camera without distortion: the model of undistorted images,
  /// which is what the trackers and features work in.
  vpCameraParameters pinhole() const {
    vpCameraParameters p;
    p.initPersProjWithoutDistortion(cam.get_px(), cam.get_py(), cam.get_u0(), cam.get_v0());
    return p;
  }
};

struct ControlSpec {
  double lambda = 0.5;
  /// control.lambda: {zero, infinity, slope}: ViSP's adaptive gain λ(‖e‖∞) instead of a constant
  std::optional<std::array<double, 3>> adaptive_lambda;
  InteractionMode interaction = InteractionMode::Desired;
  double dt = 0.04;  ///< s, the paper's 25 Hz
  int iterations = 300;
  double convergence_threshold = 1e-3;  ///< ‖s − s_d‖ under which the task has converged
  std::optional<vpMatrix> W;            ///< user W (eq. 10); default W = L
  std::optional<AlphaBetaGamma> target_motion;  ///< estimate ∂e1/∂t (eq. 12–13) with this filter
  VelocityLimits max_velocity;  ///< every command is scaled down within these (CommandSafety.h)
};

/// simulate: the object moves in the world (the object frame at iteration 0)
/// with a constant velocity from iteration `from` on.
struct TargetMotion {
  Vec3 velocity{0, 0, 0};          ///< m/s, world frame
  Vec3 angular_velocity{0, 0, 0};  ///< rad/s (degrees/s in the file), about the object's origin, world axes
  int from = 0;
  /// wMo at time t (s) after `from`.
  vpHomogeneousMatrix wMo(double t) const;
};

/// The defaults are for a hand-held 25–30 Hz camera: up to 25 px of image
/// motion a frame once the motion filter has seen two frames (README, "Tracking").
struct TrackerSpec {
  int range = 10;              ///< least search range along the normal, pixels (it widens with the prediction's uncertainty)
  int max_range = 40;          ///< widest search, pixels (a failed search is retried once at up to this)
  double threshold = 15000;    ///< likelihood threshold of a site
  int sample_step = 5;         ///< pixels between sites (lines); ellipses: degrees
  int mask_size = 5;           ///< convolution mask size
  int ellipse_sample_step = 6; ///< degrees between ellipse sites (3.5.0: an angle)
  double max_jump_px = 10;     ///< floor of the innovation gate, pixels: a measurement within this of the prediction is never refused
  double max_jump_deg = 5;     ///< the same for line angles, degrees
  double gate_sigma = 4;       ///< innovation gate: refused beyond this many standard deviations of the prediction
  double min_site_fraction = 0.3;  ///< of the sites the visible extent should hold: fewer is a loss
  double max_residual_px = 3.0;    ///< median distance of the refined sites to the fit beyond which it is a loss
  int redetect_frames = 10;        ///< run: frames to try re-detection near the prediction after a loss before exit 3
  double redetect_gate_px = 25;    ///< run: a re-detected primitive farther than this from the prediction is refused
};

struct RenderSpec {
  RenderSettings settings;
  std::optional<CameraSpec> camera;  ///< the renderer's camera when it differs from the controller's
  std::vector<Primitive> scene;      ///< the rendered (true) scene when it differs; empty: the task's scene
};

struct Task {
  std::string name;
  std::string source;  ///< path of the task file, for messages
  CameraSpec camera;
  std::vector<Primitive> scene;
  std::optional<vpHomogeneousMatrix> cdMo;  ///< pose.desired
  std::optional<vpHomogeneousMatrix> cMo;   ///< pose.initial (simulate)
  ControlSpec control;
  std::vector<TrajectorySegment> secondary;
  TrackerSpec tracker;
  RenderSpec render;
  std::optional<TargetMotion> target;                   ///< simulate: a moving target
  std::optional<std::vector<double>> desired_features;  ///< s_d given in the image
  std::optional<double> desired_depth;                  ///< depth for L at s_d then
};

/// Loads and validates a task file. Throws ConfigError naming the key.
Task loadTask(const std::string &path);
/// The same from YAML text (tests); `base_dir` resolves relative file names.
Task parseTask(const std::string &yaml_text, const std::string &source, const std::string &base_dir);

/// Pose vector [tx, ty, tz, θux, θuy, θuz] (m, degrees) → homogeneous matrix.
vpHomogeneousMatrix poseFromVector(const std::vector<double> &pose_m_deg);

}  // namespace primservo
