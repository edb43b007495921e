#pragma once
// ViSP's moving-edge trackers for one primitive: vpMeLine per line (one for a
// line, two for a cylinder's limbs, four for a square's edges) or one
// vpMeEllipse (sphere, ellipse). They give the image measurement in
// normalised coordinates and report a loss as TrackingLost.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColor.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>

#include "ImageMeasurement.h"
#include "Task.h"

namespace primservo {

class TrackingLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a tracker starts, in pixels: two points per line, or an ellipse
/// (centre and ViSP's moments n_ij in pixels²), or five or more contour points.
struct TrackerSeed {
  std::vector<std::array<vpImagePoint, 2>> lines;
  bool has_ellipse = false;
  vpImagePoint ellipse_center;
  double n20 = 0, n11 = 0, n02 = 0;   ///< pixels²
  std::vector<vpImagePoint> ellipse_points;  ///< alternative to the moments
  std::vector<vpImagePoint> dots;            ///< a point's dot: its centre
  /// Whether the lines come in the primitive's own order (from its geometry);
  /// otherwise the features are matched to the desired lines once at the start.
  bool ordered = false;
  /// Whether it is exact (from the geometry): the first search then stays
  /// within a pixel of it; otherwise it spans the search range.
  bool exact = false;
  /// A line put where the geometry says rather than seen (a cylinder's limb
  /// placed by the lost cylinder's width beside the one detected): -1 for none.
  int placed_line = -1;
};

/// Seed lines along the four edges of a quadrilateral given by its corners
/// (pixels, in order around it), each shrunk away from the corners.
TrackerSeed seedFromCorners(const std::array<vpImagePoint, 4> &corners);

/// Where to look in the next image: the primitive's predicted measurement
/// (from its motion filter) and how far around it to search.
struct TrackGuide {
  std::optional<ImageMeasurement> predicted;  ///< nothing: where it was in the last image
  unsigned range = 10;                        ///< moving-edge search range, pixels
  unsigned retry_range = 20;                  ///< a failed search is tried once more this wide
  /// Whether the motion filter's gate takes a measurement for the tracked
  /// primitive (none: no gate). A tracker whose search was wider than the
  /// configured range may search again within it when the gate would refuse
  /// what the wide search found: a wide first search after a start reaches
  /// the next contour.
  std::function<bool(const ImageMeasurement &)> accepts;
};

class PrimitiveTracker {
 public:
  virtual ~PrimitiveTracker() = default;
  /// Initialises on the first image. Throws TrackingLost if nothing is found.
  virtual void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) = 0;
  /// Tracks into the next image: the moving edges are first placed at the
  /// prediction when it is away from where they were, a failed search is
  /// retried once wider, and the result is judged on its fit (sites for the
  /// visible extent, residual). Throws TrackingLost with the reason.
  virtual void track(const vpImage<unsigned char> &I, const TrackGuide &guide) = 0;
  virtual ImageMeasurement measurement() const = 0;
  /// Draws the tracked primitive (2 px, `color`) and its moving-edge sites.
  virtual void draw(vpImage<vpRGBa> &I, const vpColor &color) const = 0;
  /// How often the tracker was restarted from its own refined fit (ViSP's stray).
  virtual unsigned restarts() const { return 0; }
  /// Whether a candidate of re-detection looks like what this tracker followed
  /// before it lost it (a line's edge across its width, as learnt on sharp
  /// frames): a parallel bar where the line was last seen is another object.
  /// Nothing when the tracker keeps no appearance (ellipses, dots) or cannot
  /// judge the candidate (its profiles out of the image).
  virtual std::optional<bool> resembles(const vpImage<unsigned char> &I, const TrackerSeed &candidate) const {
    (void)I, (void)candidate;
    return std::nullopt;
  }
  /// Whether resembles() can judge candidates at all (the tracker learnt an appearance).
  virtual bool knowsAppearance() const { return false; }
  /// Whether what it measured in I looks like what it followed (false when it cannot say).
  virtual bool looksLikeItself(const vpImage<unsigned char> &I) const {
    (void)I;
    return false;
  }
  /// The same judgement where the tracker can make it (a single line with its
  /// learnt template, enough of it in view); nothing where it cannot.
  virtual std::optional<bool> judgeLook(const vpImage<unsigned char> &I) const {
    (void)I;
    return std::nullopt;
  }
};

/// The line x cos θ + y sin θ = ρ (normalised) as the segment between the
/// orthogonal projections of a and b on it, in pixels.
std::array<vpImagePoint, 2> projectOnLine(const vpCameraParameters &cam, const ImageLine &line, const vpImagePoint &a,
                                          const vpImagePoint &b);

/// The trackers for a primitive, with the task's settings and camera.
std::unique_ptr<PrimitiveTracker> makeTracker(const Primitive &primitive, const TrackerSpec &settings,
                                              const vpCameraParameters &cam);

/// The tracker seed of a primitive seen from cMo (simulate knows the geometry):
/// visible segments of its lines, shrunk away from their ends, or its ellipse.
/// Throws TrackingLost when the primitive is not in the image.
TrackerSeed seedFromGeometry(const Primitive &primitive, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                             unsigned width, unsigned height);

}  // namespace primservo
