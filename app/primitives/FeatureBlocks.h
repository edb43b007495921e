#pragma once
// One block of visual features per primitive of the scene: the ViSP (or
// visp_ext) features s and s_d, their names, and how they are obtained —
// s_d from the desired pose or from the image, s from the trackers' image
// measurements, and the ground truth from the geometry at any pose.

#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp3/core/vpColVector.h>

#include "ImageMeasurement.h"
#include "Scene.h"
#include "visp_ext/TaskFunction.h"

namespace primservo {

class FeatureBlock {
 public:
  virtual ~FeatureBlock() = default;

  /// Feature names without the primitive prefix ("rho1", "theta1", ...).
  virtual std::vector<std::string> names() const = 0;
  size_t size() const { return names().size(); }

  /// s_d from the geometry seen from the desired pose cdMo.
  virtual void setDesiredFromPose(const vpHomogeneousMatrix &cdMo) = 0;
  /// s_d given as image features (in the order of names()), with the depth
  /// `desired_depth` (m) standing for the unknown geometry in L at s_d.
  virtual void setDesiredFromImage(const std::vector<double> &values, double desired_depth) = 0;

  /// The features the geometry gives at cMo, in the convention of s_d (ground truth).
  virtual std::vector<double> fromGeometry(const vpHomogeneousMatrix &cMo) = 0;
  /// What the image of the primitive is at cMo (tracker initialisation in simulate).
  virtual ImageMeasurement projectGeometry(const vpHomogeneousMatrix &cMo) = 0;

  /// s from the trackers' measurement, aligned with s_d; the depth terms of
  /// the current interaction matrix come from the image and the known sizes.
  virtual void setCurrentFromImage(const ImageMeasurement &measurement) = 0;
  /// Whether setCurrentFromImage() also recovers the depth terms of the current
  /// interaction matrix (cylinder, sphere: from the image and the radius). Off
  /// when only L at s_d is used. Default on.
  void setCurrentDepthNeeded(bool needed) { current_depth_needed_ = needed; }
  /// The next measurement comes from trackers started in an unknown order
  /// (image points, detection): match its lines to the desired ones once.
  virtual void matchOnNextUpdate() {}
  /// How fast the trackers' measurement m (the last one given to
  /// setCurrentFromImage(), in the trackers' own order and representation)
  /// changes under the camera velocity v (paper eq. 3, ṡ = L v, at the
  /// current features with the depth from the image), flattened as
  /// flattenMeasurement() does. Empty when the primitive gives no depth.
  virtual std::vector<double> measurementRate(const ImageMeasurement &m, const vpColVector &v) {
    (void)m, (void)v;
    return {};
  }
  /// s set from the geometry at cMo (for tests and for the linkage at s_d).
  virtual void setCurrentFromPose(const vpHomogeneousMatrix &cMo) = 0;

  virtual std::vector<double> current() const = 0;
  virtual std::vector<double> desired() const = 0;

  /// Adds every (s, s_d) pair to the task; the block must outlive the task.
  virtual void addTo(TaskFunction &task) = 0;

 protected:
  bool current_depth_needed_ = true;
};

/// The feature block of a primitive. Throws std::invalid_argument for a
/// primitive without geometry when `needs_geometry` (simulate, pose.desired).
std::unique_ptr<FeatureBlock> makeFeatureBlock(const Primitive &primitive);

/// The whole scene's blocks and the prefixed names ("0:rho1", ...) when the
/// scene holds more than one primitive.
struct FeatureStack {
  std::vector<std::unique_ptr<FeatureBlock>> blocks;
  std::vector<std::string> names() const;
  size_t size() const;
  /// Splits a stacked vector of values into one slice per block.
  std::vector<std::vector<double>> split(const std::vector<double> &stacked) const;
  std::vector<double> current() const;
  std::vector<double> desired() const;
  std::vector<double> fromGeometry(const vpHomogeneousMatrix &cMo);
  void addTo(TaskFunction &task);
};

FeatureStack makeFeatureStack(const std::vector<Primitive> &scene);

}  // namespace primservo
