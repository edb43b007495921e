#pragma once
// Everything of primservo that depends on the kind of a primitive, gathered
// per kind: one file each in app/primitives (CylinderKind.cpp, SphereKind.cpp,
// SquareKind.cpp, LineKind.cpp, PointKind.cpp, EllipseKind.cpp) holding its
// features and interaction matrix, its tracker and where the tracker starts
// (from the geometry, from init points, by detection), and what simulate and
// run accept. kindOf() is the one table from a Primitive to its kind; the
// renderer (app/render/Renderer.cpp) is the one other place that looks at the
// primitive's type (how it is drawn). README "How to add a primitive".

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>

#include "FeatureBlocks.h"
#include "Scene.h"
#include "Task.h"
#include "Tracking.h"

namespace primservo {

class Detector;
struct DetectionHint;

class PrimitiveKind {
 public:
  virtual ~PrimitiveKind() = default;

  /// The type as the task file writes it ("cylinder", "sphere", ...).
  virtual std::string name() const = 0;
  /// Its visual features: s, s_d and their interaction matrix (FeatureBlocks.h).
  virtual std::unique_ptr<FeatureBlock> features(const Primitive &primitive) const = 0;

  /// Whether simulate renders and tracks it, and whether run tracks it.
  virtual bool simulated() const { return false; }
  virtual bool tracked() const { return true; }
  /// Throws ConfigError (file `source`, the primitive's `key` "scene[k]") when
  /// simulate cannot render and track this one.
  virtual void checkSimulated(const Primitive &primitive, const std::string &source, const std::string &key) const;
  /// Its tracker, with the task's settings. Throws std::invalid_argument when it has none.
  virtual std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const;
  /// Where its tracker starts when the geometry is known (simulate): the image
  /// of the primitive seen from cMo. Throws TrackingLost when it is not in the
  /// image, std::invalid_argument when this kind has no such seed.
  virtual TrackerSeed seedFromGeometry(const Primitive &primitive, const vpHomogeneousMatrix &cMo,
                                       const vpCameraParameters &cam, unsigned width, unsigned height) const;
  /// How its tracker starts in run, as the task file says (init points, auto); nothing when it has no init.
  virtual const std::optional<ImageInit> *init(const Primitive &primitive) const {
    (void)primitive;
    return nullptr;
  }
  /// The seed of the task's init points (pixels, inside the image): by default an ellipse's contour points.
  virtual TrackerSeed seedFromPoints(const std::vector<vpImagePoint> &points) const;
  /// The seed found in a frame (run, init: auto), what was found put in `record`
  /// and described in one line. Throws DetectionFailed.
  virtual TrackerSeed detect(Detector &detector, const DetectionHint &hint, std::string &description,
                             nlohmann::json &record) const;
};

/// The kind of a primitive: the table, in the order of the Primitive variant.
const PrimitiveKind &kindOf(const Primitive &primitive);

/// The names of the kinds simulate (or run) accepts, as a list in words ("cylinder, sphere or square").
std::string simulatedKindNames();
std::string trackedKindNames();

/// The kinds, one instance each (defined in their files).
const PrimitiveKind &cylinderKind();
const PrimitiveKind &sphereKind();
const PrimitiveKind &squareKind();
const PrimitiveKind &lineKind();
const PrimitiveKind &pointKind();
const PrimitiveKind &ellipseKind();

}  // namespace primservo
