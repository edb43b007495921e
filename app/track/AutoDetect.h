#pragma once
// Automatic initialisation of the trackers (`run`, `init: auto`): OpenCV finds
// the primitives in one frame and the result is a TrackerSeed for ViSP's
// moving-edge trackers, which then refine it.
//
// - line: the longest straight edge (Canny, then HoughLinesP segments merged
//   into lines by angle and distance);
// - cylinder: the two near-parallel long edges with the most support (its limbs);
// - sphere, ellipse: the closed contour best fitted by an ellipse
//   (cv::fitEllipse), contour points on the image border left out so that an
//   ellipse partly outside the image is still found from its visible arc.
//
// Several primitives of one frame are detected in scene order by one
// Detector: what a primitive took is not offered to the next ones.

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>

#include "ImageMeasurement.h"

#include "Scene.h"
#include "Tracking.h"

namespace primservo {

/// Nothing in the frame looks like the primitive.
class DetectionFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A straight edge found in the image (pixels): its extent and support.
struct DetectedLine {
  vpImagePoint a, b;
  double support = 0;  ///< total length of the edge segments on it, pixels
  double theta = 0;    ///< normal angle in [0, π), pixel frame
  double rho = 0;      ///< u cos θ + v sin θ, pixels
};

/// An ellipse fitted to an edge contour (pixels).
struct DetectedEllipse {
  double u = 0, v = 0;        ///< centre
  double a = 0, b = 0;        ///< semi-axes, a ≥ b
  double angle = 0;           ///< of the a axis from the u axis, radians (v down)
  double residual = 0;        ///< RMS distance of the contour points to the ellipse, pixels
  size_t points = 0;          ///< contour points used
};

/// The second-order moments n_ij = μ_ij / area (pixels², ViSP's convention) of an ellipse.
void ellipseMoments(const DetectedEllipse &e, double &n20, double &n11, double &n02);

/// What points detection at the right object: pixels it passes near (the
/// task's `init: {auto: true, near: [...]}`), a region of interest (`roi:`),
/// and after a loss the predicted measurement with the gate around it. A
/// candidate outside any of them is refused; the nearest passing one is taken.
struct DetectionHint {
  std::vector<vpImagePoint> near;
  std::optional<std::array<double, 4>> roi;  ///< u0, v0, u1, v1 (pixels)
  std::optional<ImageMeasurement> predicted; ///< normalised, in the camera below
  vpCameraParameters cam;
  double gate_px = 40;  ///< farthest accepted distance to the prediction or to the near points
  /// After a loss: where the primitive was last tracked, and the largest
  /// angle (degrees) a line may have turned from it since, besides gate_px
  /// (which counts a degree as a pixel). A gate widened for the distance a
  /// lost primitive may have moved, or a prediction turned by a noisy rate,
  /// must not let in an edge turned 20-70° (another side of the same box).
  /// At a start from init points that did not start the tracker: the
  /// line(s) they draw, which a detected edge may not cross either.
  std::optional<ImageMeasurement> last_seen;
  double gate_deg = 180;
  /// At a start from a line's init points that did not start the tracker:
  /// the points, one of which at least a detected line passes within
  /// clicked_reach_px of (the first search's reach: a user's points lie on
  /// the edge, one of them at least within it).
  std::vector<vpImagePoint> clicked;
  double clicked_reach_px = 0;
  /// Refuse when more than one distinct candidate passes: a gate grown
  /// around where an object with no learnt look was last seen cannot tell
  /// which of several alike it is (mire-2's dots), but one alone is it.
  bool unique = false;
  /// After a loss: whether a candidate looks like the lost primitive (its
  /// tracker's appearance); one it refuses is skipped, the next tried.
  std::function<bool(const TrackerSeed &)> accept;
  /// After a loss, when the tracker learnt the primitive's look: a judge that
  /// refuses what it cannot judge. With it, a line or cylinder not found
  /// among the frame's strong edges is looked for among its faint ones too
  /// (a sheet's edge whose contrast fell as the camera moved); without a
  /// judge texture's faint edges would be taken. Lines only: a cylinder's
  /// faint limbs are searched only where the task points at them.
  std::function<bool(const TrackerSeed &)> accept_faint;
  double faint_gate_px = INFINITY;  ///< the faint candidates' gate (gate_px if smaller)
  bool empty() const { return near.empty() && !roi && !predicted; }
};

class Detector {
 public:
  /// Finds the edges, segments and contours of the frame once.
  explicit Detector(const vpImage<unsigned char> &I);

  /// The seed of one primitive (line, cylinder, square, sphere or ellipse), with a
  /// one-line description and a JSON record of what was found. Throws DetectionFailed.
  TrackerSeed detect(const Primitive &primitive, std::string &description, nlohmann::json &record,
                     const DetectionHint &hint = {});

  /// The finders of each kind of primitive (its PrimitiveKind::detect calls
  /// one): the longest straight edge, the two limbs of a cylinder, a
  /// square's outline, an ellipse. Each throws DetectionFailed.
  TrackerSeed findLine(const DetectionHint &hint, std::string &description, nlohmann::json &record);
  /// findLine on the lines found so far (the faint ones, once added, among them).
  TrackerSeed findLineOnce(const DetectionHint &hint, std::string &description, nlohmann::json &record);
  TrackerSeed findLimbs(const DetectionHint &hint, std::string &description, nlohmann::json &record);
  /// findLimbs on the lines found so far (the faint ones, once added, among them).
  TrackerSeed findLimbsOnce(const DetectionHint &hint, std::string &description, nlohmann::json &record);
  TrackerSeed findQuadrilateral(const DetectionHint &hint, std::string &description, nlohmann::json &record);
  TrackerSeed findEllipse(const DetectionHint &hint, std::string &description, nlohmann::json &record);

  const std::vector<DetectedLine> &lines() const { return lines_; }
  const std::vector<DetectedEllipse> &ellipses() const { return ellipses_; }

 private:
  std::array<vpImagePoint, 2> seedSegment(const DetectedLine &line) const;
  /// The frame's straight edges again with Canny's thresholds lowered
  /// (kFaintCanny*), found once: a line the task's near pixels point at may
  /// be fainter than the detector's default finds (a white sheet on a white
  /// table), and so may one lost on a frame where its contrast fell.
  const std::vector<DetectedLine> &faintLines();
  /// Called from a finder's catch block: rethrows unless the faint lines may
  /// be searched (near pixels at the start, or a strict judge after a loss),
  /// then runs `find` again with them added to the strong ones (for that
  /// search only) and the judge that applies.
  TrackerSeed findFaint(const DetectionHint &hint, nlohmann::json &record,
                        const std::function<TrackerSeed(const DetectionHint &)> &find);
  /// After a loss, a cylinder seen by one limb only: that limb and the other
  /// where the expected limbs' width puts it, if the lost cylinder's look
  /// accepts both.
  std::optional<TrackerSeed> oneLimbAndTheOther(const DetectionHint &hint, const std::optional<DetectedLine> (&limb)[2],
                                                nlohmann::json &record, std::string &description);
  const DetectedLine &takeLine(size_t k);

  unsigned width_, height_;
  vpImage<unsigned char> image_;           ///< the frame (a cylinder's inside is judged on it)
  std::vector<DetectedLine> lines_;        ///< by decreasing support
  std::vector<DetectedEllipse> ellipses_;  ///< by decreasing quality
  std::vector<std::array<vpImagePoint, 4>> quadrilaterals_;  ///< convex four-corner contours, largest first
  std::vector<bool> line_taken_, ellipse_taken_, quadrilateral_taken_;
  std::optional<std::vector<DetectedLine>> faint_lines_;  ///< by decreasing support, once searched
  std::vector<bool> faint_taken_;
  bool searching_faint_ = false;  ///< the faint lines are in lines_ (findFaint)
};

}  // namespace primservo
