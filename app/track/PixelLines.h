#pragma once
// Image lines (normalised ρ, θ) measured against pixels: the distance of a
// pixel to a line, a point along it, the line through two pixels, the gap
// between two lines over a segment, how many edge points support a line, and
// the line that most of them support (the line tracker's consensus when its
// sites split between two edges).

#include <array>
#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>

#include "ImageMeasurement.h"

namespace primservo {

/// Distance in pixels from a pixel to the line, its trigonometry done once
/// for all the pixels.
class LineDistance {
 public:
  LineDistance(const vpCameraParameters &cam, const ImageLine &l);
  double operator()(const vpImagePoint &p) const;

 private:
  double c_, s_, norm_, u0_, v0_, rho_;
};

double pixelDistance(const vpCameraParameters &cam, const ImageLine &l, const vpImagePoint &p);
/// The point of the line at abscissa t (normalised) along it from its foot.
vpImagePoint linePoint(const vpCameraParameters &cam, const ImageLine &l, double t);
/// The line through two pixels.
ImageLine lineThrough(const vpCameraParameters &cam, const vpImagePoint &a, const vpImagePoint &b);
/// Largest distance (pixels) from `from` to `to` at the ends of `segment` projected on `to`.
double lineGap(const vpCameraParameters &cam, const ImageLine &from, const ImageLine &to,
               const std::array<vpImagePoint, 2> &segment);
/// The two of `points` first and last along `line`: the points' extent.
/// ViSP's site lists are not in order along a line (vpMeLine::seekExtremities
/// in 3.5.0 appends the sites it adds at either end to the list's back), so
/// the list's first and last sites can be a few pixels apart.
std::array<vpImagePoint, 2> extentAlong(const vpCameraParameters &cam, const ImageLine &line,
                                        const std::vector<vpImagePoint> &points);
/// How many of `points` lie within `near_px` of `line`.
size_t support(const vpCameraParameters &cam, const ImageLine &line, const std::vector<vpImagePoint> &points,
               double near_px);
/// The median distance (pixels) from `points` to `line`; `buffer` is working space.
double medianDistance(const vpCameraParameters &cam, const ImageLine &line, const std::vector<vpImagePoint> &points,
                      std::vector<double> &buffer);
/// Of `points`, those farther than `near_px` from `line` (`off`), and how many
/// of those lie beyond the ends of the points near it, along it (`beyond`):
/// nearly all where another edge continues the line past its end, few where
/// the far points are scattered among the near ones.
struct PointsOffLine {
  size_t off = 0, beyond = 0;
};
PointsOffLine pointsOffLine(const vpCameraParameters &cam, const ImageLine &line, const std::vector<vpImagePoint> &points,
                            double near_px);
/// The line through two of `points` (at least `min_pair_px` apart) that most
/// of them lie on (within `near_px`); of those alike, the nearest to `near`
/// at the points' ends. Every pair when there are few points, pairs at a
/// stride when many (the cost stays under about 2000 pairs). Nothing for
/// fewer than `min_points`.
std::optional<ImageLine> bestSupportedLine(const vpCameraParameters &cam, const std::vector<vpImagePoint> &points,
                                           const ImageLine &near, double near_px, double min_pair_px,
                                           size_t min_points);

}  // namespace primservo
