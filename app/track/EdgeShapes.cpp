#include "EdgeShapes.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "ImageGeometry.h"

namespace primservo {
namespace {

constexpr double kMergeAngle = 2.0 * M_PI / 180;  // segments on one line: angle and distance
constexpr double kMergeDistance = 3.0;            // pixels
constexpr double kBorder = 3.0;                   // contour points this close to the border are the border's
constexpr double kMaxEllipseResidual = 1.5;       // pixels, RMS
constexpr size_t kMinContourPoints = 16;          // an ellipse candidate has this many edge points (a dot 10 px wide)
constexpr double kMinSemiAxisPx = 2.5;            // and a semi-axis this long at least
constexpr double kOnEllipsePx = 2.0;              // a contour point this close to a fit lies on it
constexpr double kMinOnFraction = 0.7;            // of a contour that must lie on its ellipse
constexpr int kTrimPasses = 5;                    // trimmed refits of a contour partly off its ellipse

}  // namespace

double angleGap(double t1, double t2, bool &wrapped) {
  double d = std::fabs(t1 - t2);
  wrapped = d > M_PI / 2;
  return wrapped ? M_PI - d : d;
}

double distanceToLine(const DetectedLine &l, double u, double v) {
  return std::fabs(u * std::cos(l.theta) + v * std::sin(l.theta) - l.rho);
}

double distanceToSegment(const DetectedLine &l, double u, double v) {
  const double du = l.b.get_u() - l.a.get_u(), dv = l.b.get_v() - l.a.get_v(), n2 = du * du + dv * dv;
  const double t = n2 > 0 ? std::clamp(((u - l.a.get_u()) * du + (v - l.a.get_v()) * dv) / n2, 0.0, 1.0) : 0.0;
  return std::hypot(u - (l.a.get_u() + t * du), v - (l.a.get_v() + t * dv));
}

/// Straight edges: HoughLinesP segments merged into lines, by decreasing support.
std::vector<DetectedLine> findLines(const cv::Mat &edges, unsigned width, unsigned height) {
  std::vector<cv::Vec4i> segments;
  const double min_length = std::max(20.0, 0.08 * std::min(width, height));
  cv::HoughLinesP(edges, segments, 1, M_PI / 360, 40, min_length, 5);
  std::sort(segments.begin(), segments.end(), [](const cv::Vec4i &s, const cv::Vec4i &t) {
    return std::hypot(s[2] - s[0], s[3] - s[1]) > std::hypot(t[2] - t[0], t[3] - t[1]);
  });
  struct Cluster {
    DetectedLine line;
    double tmin, tmax;  // extent along the direction (−sin θ, cos θ)
  };
  std::vector<Cluster> clusters;
  for (const auto &s : segments) {
    const double du = s[2] - s[0], dv = s[3] - s[1], length = std::hypot(du, dv);
    double theta = std::atan2(du, -dv);  // normal of the direction (du, dv)
    if (theta < 0) theta += M_PI;
    if (theta >= M_PI) theta -= M_PI;
    const double rho = s[0] * std::cos(theta) + s[1] * std::sin(theta);
    Cluster *home = nullptr;
    for (auto &c : clusters) {
      bool wrapped;
      if (angleGap(theta, c.line.theta, wrapped) > kMergeAngle) continue;
      if (distanceToLine(c.line, s[0], s[1]) > kMergeDistance || distanceToLine(c.line, s[2], s[3]) > kMergeDistance)
        continue;
      home = &c;
      break;
    }
    const auto along = [](const DetectedLine &l, double u, double v) { return -u * std::sin(l.theta) + v * std::cos(l.theta); };
    if (!home) {
      Cluster c;
      c.line.theta = theta;
      c.line.rho = rho;
      c.line.support = 0;
      c.tmin = c.tmax = along(c.line, s[0], s[1]);
      clusters.push_back(c);
      home = &clusters.back();
    }
    home->line.support += length;
    for (double t : {along(home->line, s[0], s[1]), along(home->line, s[2], s[3])}) {
      home->tmin = std::min(home->tmin, t);
      home->tmax = std::max(home->tmax, t);
    }
  }
  std::vector<DetectedLine> lines;
  for (auto &c : clusters) {
    const double ct = std::cos(c.line.theta), st = std::sin(c.line.theta);
    c.line.a.set_uv(c.line.rho * ct - c.tmin * st, c.line.rho * st + c.tmin * ct);
    c.line.b.set_uv(c.line.rho * ct - c.tmax * st, c.line.rho * st + c.tmax * ct);
    lines.push_back(c.line);
  }
  std::sort(lines.begin(), lines.end(), [](const DetectedLine &l, const DetectedLine &m) { return l.support > m.support; });
  (void)width;
  (void)height;
  return lines;
}

/// RMS distance (approximate, pixels) of points to an ellipse.
namespace {

double ellipseResidual(const DetectedEllipse &e, const std::vector<cv::Point> &points) {
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  double sum = 0;
  for (const auto &p : points) {
    const double du = p.x - e.u, dv = p.y - e.v;
    const double x = (du * c + dv * s) / e.a, y = (-du * s + dv * c) / e.b;
    const double r = std::hypot(x, y);
    if (r < 1e-9) return 1e9;
    const double d = (r - 1) * std::hypot(e.a * x, e.b * y) / r;  // radial distance, scaled
    sum += d * d;
  }
  return std::sqrt(sum / points.size());
}

/// Distance (pixels, to first order) from p to the ellipse e's contour, along its radius.
double radialDistance(const DetectedEllipse &e, const cv::Point &p) {
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  const double du = p.x - e.u, dv = p.y - e.v;
  const double x = (du * c + dv * s) / e.a, y = (-du * s + dv * c) / e.b;
  const double r = std::hypot(x, y);
  if (r < 1e-9) return 1e9;
  return std::fabs(r - 1) * std::hypot(e.a * x, e.b * y) / r;
}

double perimeterOf(const DetectedEllipse &e) {
  return M_PI * (3 * (e.a + e.b) - std::sqrt((3 * e.a + e.b) * (e.a + 3 * e.b)));  // Ramanujan
}

/// OpenCV's ellipse through `points` with its residual and point count; nothing
/// when it is degenerate, too thin, huge, or centred outside the image.
std::optional<DetectedEllipse> ellipseThroughImpl(const std::vector<cv::Point> &points, unsigned width, unsigned height) {
  if (points.size() < 5) return std::nullopt;
  const cv::RotatedRect r = cv::fitEllipse(points);
  DetectedEllipse e;
  e.u = r.center.x;
  e.v = r.center.y;
  const bool width_major = r.size.width >= r.size.height;
  e.a = 0.5 * std::max(r.size.width, r.size.height);
  e.b = 0.5 * std::min(r.size.width, r.size.height);
  e.angle = (r.angle + (width_major ? 0.0 : 90.0)) * M_PI / 180;
  if (!std::isfinite(e.a) || !std::isfinite(e.b) || e.b < kMinSemiAxisPx || e.a > 2.0 * (width + height)) return std::nullopt;
  if (e.u < 0 || e.v < 0 || e.u >= width || e.v >= height) return std::nullopt;  // the centre must be seen
  e.residual = ellipseResidual(e, points);
  e.points = points.size();
  return e;
}

}  // namespace

/// Convex four-corner polygons approximating the edge contours (a square seen
/// in perspective), the largest first, away from the image border.
std::vector<std::array<vpImagePoint, 4>> findQuadrilaterals(const cv::Mat &edges, unsigned width, unsigned height) {
  cv::Mat closed;
  cv::morphologyEx(edges, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(closed, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  std::vector<std::pair<double, std::array<vpImagePoint, 4>>> found;
  for (const auto &contour : contours) {
    const double length = cv::arcLength(contour, true);
    if (length < 120) continue;
    std::vector<cv::Point> polygon;
    cv::approxPolyDP(contour, polygon, 0.03 * length, true);
    if (polygon.size() != 4 || !cv::isContourConvex(polygon)) continue;
    const double area = cv::contourArea(polygon);
    if (area < 900) continue;
    bool inside = true;
    std::array<vpImagePoint, 4> corners;
    for (int k = 0; k < 4; ++k) {
      corners[k].set_uv(polygon[k].x, polygon[k].y);
      inside = inside && polygon[k].x > kSeedMargin && polygon[k].y > kSeedMargin &&
               polygon[k].x < width - 1 - kSeedMargin && polygon[k].y < height - 1 - kSeedMargin;
    }
    if (inside) found.push_back({area, corners});
  }
  std::sort(found.begin(), found.end(), [](const auto &a, const auto &b) { return a.first > b.first; });
  // A closed edge yields an inner and an outer contour of nearly the same polygon: keep one.
  std::vector<std::array<vpImagePoint, 4>> quadrilaterals;
  for (const auto &[area, corners] : found) {
    bool duplicate = false;
    for (const auto &q : quadrilaterals) {
      double gap = 0;
      for (const auto &c : corners) {
        double nearest = INFINITY;
        for (const auto &d : q) nearest = std::min(nearest, vpImagePoint::distance(c, d));
        gap = std::max(gap, nearest);
      }
      duplicate = duplicate || gap < 6;
    }
    if (!duplicate) quadrilaterals.push_back(corners);
  }
  return quadrilaterals;
}

/// Ellipses fitted to the edge contours, the best first (most points on the ellipse, small residual).
std::vector<DetectedEllipse> findEllipses(const cv::Mat &edges, unsigned width, unsigned height) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  std::vector<DetectedEllipse> found;
  auto ellipseThrough = [&](const std::vector<cv::Point> &points) { return ellipseThroughImpl(points, width, height); };
  for (const auto &contour : contours) {
    if (contour.size() < kMinContourPoints) continue;
    std::vector<cv::Point> points;  // the contour without what the image border cut
    for (const auto &p : contour)
      if (p.x >= kBorder && p.y >= kBorder && p.x <= width - 1 - kBorder && p.y <= height - 1 - kBorder) points.push_back(p);
    if (points.size() < kMinContourPoints) continue;
    auto fitted = ellipseThrough(points);
    if (!fitted) continue;
    DetectedEllipse e = *fitted;
    if (e.residual > kMaxEllipseResidual) {
      // Part of the contour is something else (an occluder's notch, a
      // shadow): fitted again, a few times, on the kMinOnFraction of its
      // points nearest the last fit (trimmed least squares), then on those
      // within kOnEllipsePx of it; kept when that is most of the contour
      // (ViSP-images/circle: a disc with a square notch, 23 % of its contour,
      // whose first fit was 8.6 px RMS off).
      std::vector<double> gaps;
      std::vector<cv::Point> nearest;
      for (int pass = 0; pass < kTrimPasses && fitted; ++pass) {
        gaps.clear();
        for (const auto &p : points) gaps.push_back(radialDistance(*fitted, p));
        std::vector<double> sorted = gaps;
        const size_t keep = static_cast<size_t>(kMinOnFraction * points.size());
        std::nth_element(sorted.begin(), sorted.begin() + keep, sorted.end());
        nearest.clear();
        for (size_t k = 0; k < points.size(); ++k)
          if (gaps[k] <= sorted[keep]) nearest.push_back(points[k]);
        fitted = ellipseThrough(nearest);
      }
      if (!fitted) continue;
      std::vector<cv::Point> on;
      for (const auto &p : points)
        if (radialDistance(*fitted, p) <= kOnEllipsePx) on.push_back(p);
      if (on.size() < kMinContourPoints || on.size() < kMinOnFraction * points.size()) continue;
      fitted = ellipseThrough(on);
      if (!fitted) continue;
      e = *fitted;
    }
    if (e.residual > kMaxEllipseResidual || e.points < 0.25 * perimeterOf(e)) continue;
    found.push_back(e);
  }
  auto score = [](const DetectedEllipse &e) { return e.points / (1.0 + e.residual); };
  std::sort(found.begin(), found.end(), [&](const DetectedEllipse &e, const DetectedEllipse &f) { return score(e) > score(f); });
  // The two traces of one edge ring give nearly the same ellipse: keep the better.
  std::vector<DetectedEllipse> distinct;
  for (const auto &e : found) {
    const bool seen = std::any_of(distinct.begin(), distinct.end(), [&](const DetectedEllipse &f) {
      return std::hypot(e.u - f.u, e.v - f.v) < 3 && std::fabs(e.a - f.a) < 3 && std::fabs(e.b - f.b) < 3;
    });
    if (!seen) distinct.push_back(e);
  }
  return distinct;
}


}  // namespace primservo
