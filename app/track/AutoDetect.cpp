#include "AutoDetect.h"

#include <functional>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "EdgeShapes.h"
#include "ImageGeometry.h"
#include "LimbPair.h"
#include "PrimitiveKind.h"
#include <visp3/core/vpImageConvert.h>

namespace primservo {
namespace {

constexpr double kCannyLow = 40, kCannyHigh = 120;  // on the Gaussian-smoothed image, L2 gradient
// For a line the near pixels point at when nothing is found at the default
// thresholds: mbt/cube's sheet of paper on the table, an 11-grey step whose
// gradient is under kCannyHigh, is tracked from init points on all 218 frames.
constexpr double kFaintCannyLow = 10, kFaintCannyHigh = 30;
constexpr double kMinFaintLimbRatio = 0.5;  // of the longer limb's support, the shorter's (faint lines)
constexpr double kLimbAngle = kMaxLimbAngleDeg * M_PI / 180;  // limbs converge under perspective
constexpr double kMinLimbGap = 4.0;                 // pixels between the two limbs
constexpr double kMinLimbFacing = 0.5;              // of the shorter limb beside the other
constexpr double kMinLimbContrast = 5.0;            // grey levels between a cylinder's inside and outside
constexpr double kSeedShrink = 0.1;                 // fraction of a seed segment dropped at each end

std::string format(const char *fmt, double a, double b, double c, double d) {
  char text[128];
  std::snprintf(text, sizeof text, fmt, a, b, c, d);
  return text;
}

nlohmann::json lineRecord(const DetectedLine &l) {
  return {{"a", {l.a.get_u(), l.a.get_v()}}, {"b", {l.b.get_u(), l.b.get_v()}}, {"support_px", l.support}};
}


/// The predicted line (normalised) in the detector's pixel convention: normal
/// angle θ in [0, π), u cos θ + v sin θ = ρ.
DetectedLine pixelLine(const vpCameraParameters &cam, const ImageLine &l) {
  const double c = std::cos(l.theta) / cam.get_px(), s = std::sin(l.theta) / cam.get_py(), n = std::hypot(c, s);
  DetectedLine p;
  p.theta = std::atan2(s, c);
  p.rho = (l.rho + c * cam.get_u0() + s * cam.get_v0()) / n;
  if (p.theta < 0) p.theta += M_PI, p.rho = -p.rho;
  if (p.theta >= M_PI) p.theta -= M_PI, p.rho = -p.rho;
  return p;
}

/// How far a detected edge is from a predicted line: the distance of the
/// edge's middle to it (pixels) plus its angle (degrees, one per pixel).
double lineGap(const DetectedLine &edge, const DetectedLine &predicted) {
  const double um = 0.5 * (edge.a.get_u() + edge.b.get_u()), vm = 0.5 * (edge.a.get_v() + edge.b.get_v());
  bool wrapped;
  return distanceToLine(predicted, um, vm) + angleGap(edge.theta, predicted.theta, wrapped) * 180 / M_PI;
}

/// Whether the edge turned more than gate_deg degrees from the line it must continue.
bool turnedPast(const DetectedLine &edge, const std::optional<DetectedLine> &from, double gate_deg) {
  bool wrapped;
  return from && angleGap(edge.theta, from->theta, wrapped) * 180 / M_PI > gate_deg;
}

/// Line k of the hint's last-seen measurement in the detector's convention, if any.
std::optional<DetectedLine> lastSeenLine(const DetectionHint &hint, size_t k, size_t lines) {
  if (!hint.last_seen || hint.last_seen->lines.size() != lines) return std::nullopt;
  return pixelLine(hint.cam, hint.last_seen->lines[k]);
}

bool inRoi(const DetectionHint &hint, double u, double v) {
  if (!hint.roi) return true;
  const auto &r = *hint.roi;
  return u >= r[0] && v >= r[1] && u <= r[2] && v <= r[3];
}

double meanDistance(const std::vector<vpImagePoint> &points, const std::function<double(double, double)> &distance) {
  double sum = 0;
  for (const auto &p : points) sum += distance(p.get_u(), p.get_v());
  return points.empty() ? 0 : sum / points.size();
}

/// Where a hinted detection looked, for its failure: where the primitive was
/// expected (after a loss), or near the task's pixels and in its region.
std::string whereExpected(const DetectionHint &hint, const std::string &what = "it") {
  if (hint.predicted) return "where " + what + " was expected";
  std::string where;
  if (!hint.near.empty())
    where = "within " + std::to_string(static_cast<int>(std::lround(hint.gate_px))) + " px of the near pixels";
  if (hint.roi) where += std::string(where.empty() ? "" : " and ") + "in the region of interest";
  return where;
}

/// Distance (pixels, first order) from (u, v) to a detected ellipse's contour.
double ellipseGap(const DetectedEllipse &e, double u, double v) {
  const double c = std::cos(e.angle), s = std::sin(e.angle), du = u - e.u, dv = v - e.v;
  const double x = (du * c + dv * s) / e.a, y = (-du * s + dv * c) / e.b, r = std::hypot(x, y);
  if (r < 1e-9) return e.b;
  return std::fabs(r - 1) * std::hypot(e.a * x, e.b * y) / r;
}

/// A line's penalty under the hint (smaller is better); infinite when refused.
double lineCost(const DetectedLine &l, const DetectionHint &hint, const DetectedLine *predicted) {
  const double um = 0.5 * (l.a.get_u() + l.b.get_u()), vm = 0.5 * (l.a.get_v() + l.b.get_v());
  if (!inRoi(hint, um, vm)) return INFINITY;
  if (turnedPast(l, lastSeenLine(hint, 0, 1), hint.gate_deg)) return INFINITY;
  if (!hint.clicked.empty() &&
      std::none_of(hint.clicked.begin(), hint.clicked.end(), [&](const vpImagePoint &p) {
        return distanceToLine(l, p.get_u(), p.get_v()) <= hint.clicked_reach_px;
      }))
    return INFINITY;
  double cost = 0;
  if (predicted) {
    const double gap = lineGap(l, *predicted);
    if (gap > hint.gate_px) return INFINITY;
    cost += gap;
  }
  if (!hint.near.empty()) {
    const double gap = meanDistance(hint.near, [&](double u, double v) { return distanceToSegment(l, u, v); });
    if (gap > hint.gate_px) return INFINITY;
    cost += gap;
  }
  return cost;
}

}  // namespace

void ellipseMoments(const DetectedEllipse &e, double &n20, double &n11, double &n02) {
  // A filled ellipse of semi-axes a, b has μ20/area = a²/4 along its a axis.
  const double c = std::cos(e.angle), s = std::sin(e.angle), a2 = e.a * e.a, b2 = e.b * e.b;
  n20 = (a2 * c * c + b2 * s * s) / 4;
  n02 = (a2 * s * s + b2 * c * c) / 4;
  n11 = (a2 - b2) * s * c / 4;
}

Detector::Detector(const vpImage<unsigned char> &I) : width_(I.getWidth()), height_(I.getHeight()), image_(I) {
  cv::Mat grey, smooth, edges;
  vpImageConvert::convert(I, grey);
  cv::GaussianBlur(grey, smooth, cv::Size(5, 5), 1.2);
  cv::Canny(smooth, edges, kCannyLow, kCannyHigh, 3, true);
  lines_ = findLines(edges, width_, height_);
  ellipses_ = findEllipses(edges, width_, height_);
  quadrilaterals_ = findQuadrilaterals(edges, width_, height_);
  line_taken_.assign(lines_.size(), false);
  ellipse_taken_.assign(ellipses_.size(), false);
  quadrilateral_taken_.assign(quadrilaterals_.size(), false);
}

const DetectedLine &Detector::takeLine(size_t k) {
  line_taken_[k] = true;
  return lines_[k];
}

std::array<vpImagePoint, 2> Detector::seedSegment(const DetectedLine &line) const {
  vpImagePoint a = line.a, b = line.b;
  if (!clipToImage(a, b, width_, height_, kSeedMargin)) throw DetectionFailed("the detected edge lies on the image border");
  const double du = b.get_u() - a.get_u(), dv = b.get_v() - a.get_v();
  vpImagePoint a2, b2;
  a2.set_uv(a.get_u() + kSeedShrink * du, a.get_v() + kSeedShrink * dv);
  b2.set_uv(b.get_u() - kSeedShrink * du, b.get_v() - kSeedShrink * dv);
  return {a2, b2};
}

TrackerSeed Detector::detect(const Primitive &primitive, std::string &description, nlohmann::json &record,
                             const DetectionHint &hint) {
  record = {{"type", primitiveTypeName(primitive)}, {"mode", "auto"}};
  return kindOf(primitive).detect(*this, hint, description, record);
}

const std::vector<DetectedLine> &Detector::faintLines() {
  if (!faint_lines_) {
    cv::Mat grey, smooth, edges;
    vpImageConvert::convert(image_, grey);
    cv::GaussianBlur(grey, smooth, cv::Size(5, 5), 1.2);
    cv::Canny(smooth, edges, kFaintCannyLow, kFaintCannyHigh, 3, true);
    faint_lines_ = findLines(edges, width_, height_);
    faint_taken_.assign(faint_lines_->size(), false);
  }
  return *faint_lines_;
}

TrackerSeed Detector::findFaint(const DetectionHint &hint, nlohmann::json &record,
                                const std::function<TrackerSeed(const DetectionHint &)> &find) {
  const bool pointed_at = !hint.near.empty() && !hint.predicted;
  if (searching_faint_ || !(pointed_at || hint.accept_faint)) throw;
  // The faint lines join the strong ones for this search only: a later
  // search of the frame (another reference, another primitive) that is not
  // allowed them must not find them there.
  const auto &faint = faintLines();
  const size_t strong = lines_.size();
  lines_.insert(lines_.end(), faint.begin(), faint.end());
  line_taken_.insert(line_taken_.end(), faint_taken_.begin(), faint_taken_.end());
  searching_faint_ = true;
  auto restore = [&] {
    std::copy(line_taken_.begin() + static_cast<long>(strong), line_taken_.end(), faint_taken_.begin());
    lines_.resize(strong);
    line_taken_.resize(strong);
    searching_faint_ = false;
  };
  DetectionHint judged = hint;
  if (!pointed_at) {
    judged.accept = hint.accept_faint;
    judged.gate_px = std::min(hint.gate_px, hint.faint_gate_px);
  }
  try {
    TrackerSeed seed = find(judged);
    restore();
    record["faint"] = true;
    return seed;
  } catch (...) {
    restore();
    throw;
  }
}

TrackerSeed Detector::findLine(const DetectionHint &hint, std::string &description, nlohmann::json &record) {
  try {
    return findLineOnce(hint, description, record);
  } catch (const DetectionFailed &) {
    // Only where a person pointed at the line, or after a loss where its
    // learnt look judges every candidate, and only when no edge there is
    // strong enough: at the faint thresholds texture makes edges too.
    return findFaint(hint, record, [&](const DetectionHint &h) { return findLineOnce(h, description, record); });
  }
}

TrackerSeed Detector::findLineOnce(const DetectionHint &hint, std::string &description, nlohmann::json &record) {
  {
    std::optional<DetectedLine> predicted;
    if (hint.predicted && hint.predicted->lines.size() == 1) predicted = pixelLine(hint.cam, hint.predicted->lines[0]);
    // Candidates by increasing distance to the hint (by support without one);
    // one the border spoils is skipped, not the end of the search.
    std::vector<std::pair<double, size_t>> order;
    for (size_t k = 0; k < lines_.size(); ++k) {
      if (line_taken_[k]) continue;
      const double cost = lineCost(lines_[k], hint, predicted ? &*predicted : nullptr);
      if (std::isfinite(cost)) order.push_back({cost, k});
    }
    std::stable_sort(order.begin(), order.end(), [](const auto &x, const auto &y) { return x.first < y.first; });
    int refused = 0;
    for (const auto &[cost, k] : order) {
      TrackerSeed candidate;
      try {
        candidate.lines.push_back(seedSegment(lines_[k]));
      } catch (const DetectionFailed &) {
        continue;
      }
      if (hint.accept && !hint.accept(candidate)) {
        ++refused;
        continue;
      }
      const DetectedLine &l = takeLine(k);
      if (refused) record["refused_by_appearance"] = refused;
      record["lines"] = {lineRecord(l)};
      description = "line " + format("(%.1f, %.1f)-(%.1f, %.1f)", l.a.get_u(), l.a.get_v(), l.b.get_u(), l.b.get_v());
      return candidate;
    }
    if (refused)
      throw DetectionFailed("no straight edge that looks like the line (" + std::to_string(refused) +
                            " refused by their appearance)");
    throw DetectionFailed(hint.empty() ? "no straight edge found" : "no straight edge " + whereExpected(hint));
  }
}

TrackerSeed Detector::findLimbs(const DetectionHint &hint, std::string &description, nlohmann::json &record) {
  try {
    return findLimbsOnce(hint, description, record);
  } catch (const DetectionFailed &) {
    // As for a line (findLine): a cylinder pointed at whose limbs are not both
    // strong edges (a light tube's limb against a white sheet).
    // Only where pointed at: after a loss two faint edges side by side that
    // the look accepts are too easily texture (a hand-held variant's pair of
    // 40 px texture edges by the border, 13 px off the cylinder).
    DetectionHint pointed = hint;
    pointed.accept_faint = nullptr;
    return findFaint(pointed, record, [&](const DetectionHint &h) { return findLimbsOnce(h, description, record); });
  }
}

TrackerSeed Detector::findLimbsOnce(const DetectionHint &hint, std::string &description, nlohmann::json &record) {
  TrackerSeed seed;
  {
    // The two near-parallel lines whose weaker one is the strongest: both limbs must be seen.
    std::optional<DetectedLine> limb[2];
    if (hint.predicted && hint.predicted->lines.size() == 2)
      for (int k = 0; k < 2; ++k) limb[k] = pixelLine(hint.cam, hint.predicted->lines[k]);
    // Each limb inside the region; the near points near one limb or the other.
    DetectionHint region_only = hint;
    region_only.near.clear();
    std::vector<std::tuple<double, double, size_t, size_t>> pairs;  // score, gap between the limbs, i, j
    for (size_t i = 0; i < lines_.size(); ++i) {
      if (line_taken_[i] || !std::isfinite(lineCost(lines_[i], region_only, nullptr))) continue;
      for (size_t j = i + 1; j < lines_.size(); ++j) {
        if (line_taken_[j]) continue;
        bool wrapped;
        if (angleGap(lines_[i].theta, lines_[j].theta, wrapped) > kLimbAngle) continue;
        // Gap measured at the middle of the stronger line.
        const double um = 0.5 * (lines_[i].a.get_u() + lines_[i].b.get_u());
        const double vm = 0.5 * (lines_[i].a.get_v() + lines_[i].b.get_v());
        const double limb_gap = distanceToLine(lines_[j], um, vm);
        if (limb_gap < kMinLimbGap) continue;
        if (!std::isfinite(lineCost(lines_[j], region_only, nullptr))) continue;
        // One object's two sides: they face each other, and the cylinder lies between them.
        if (facingFraction(lines_[i], lines_[j]) < kMinLimbFacing ||
            !sameInsideContrast(image_, lines_[i], lines_[j], kMinLimbContrast))
          continue;
        // At the faint thresholds both limbs must be seen over much the same
        // length: on mbt/cube from frame 210 a tube's limb paired with 41 px of
        // the cube's edge behind it.
        if (searching_faint_ && std::min(lines_[i].support, lines_[j].support) <
                                      kMinFaintLimbRatio * std::max(lines_[i].support, lines_[j].support))
          continue;
        double score = std::min(lines_[i].support, lines_[j].support);
        if (!hint.near.empty()) {
          // A near point on either limb, or on the cylinder between them.
          const double gap = meanDistance(hint.near, [&](double u, double v) {
            if (liesBetween(lines_[i], lines_[j], u, v)) return 0.0;
            return std::min(distanceToSegment(lines_[i], u, v), distanceToSegment(lines_[j], u, v));
          });
          if (gap > hint.gate_px) continue;
          score /= 1 + gap;
        }
        if (!limb[0]) {
          // The limbs the task's init points draw: neither may be crossed, either way round.
          const auto seen0 = lastSeenLine(hint, 0, 2), seen1 = lastSeenLine(hint, 1, 2);
          if ((turnedPast(lines_[i], seen0, hint.gate_deg) || turnedPast(lines_[j], seen1, hint.gate_deg)) &&
              (turnedPast(lines_[i], seen1, hint.gate_deg) || turnedPast(lines_[j], seen0, hint.gate_deg)))
            continue;
        }
        if (limb[0]) {
          // After a loss: the pair must continue the two predicted limbs, either way round.
          const auto seen0 = lastSeenLine(hint, 0, 2), seen1 = lastSeenLine(hint, 1, 2);
          double straight = std::max(lineGap(lines_[i], *limb[0]), lineGap(lines_[j], *limb[1]));
          double crossed = std::max(lineGap(lines_[i], *limb[1]), lineGap(lines_[j], *limb[0]));
          if (turnedPast(lines_[i], seen0, hint.gate_deg) || turnedPast(lines_[j], seen1, hint.gate_deg)) straight = INFINITY;
          if (turnedPast(lines_[i], seen1, hint.gate_deg) || turnedPast(lines_[j], seen0, hint.gate_deg)) crossed = INFINITY;
          const double gap = std::min(straight, crossed);
          if (!(gap <= hint.gate_px)) continue;
          score /= 1 + gap;
        }
        if (score > 0) pairs.push_back({score, limb_gap, i, j});
      }
    }
    // The best pair first (of equal ones the narrower: two objects' facing
    // sides enclose a cylinder's limbs); one that does not look like the lost
    // cylinder is skipped.
    std::stable_sort(pairs.begin(), pairs.end(), [](const auto &x, const auto &y) {
      return std::get<0>(x) != std::get<0>(y) ? std::get<0>(x) > std::get<0>(y) : std::get<1>(x) < std::get<1>(y);
    });
    int refused = 0;
    bool found = false;
    size_t bi = 0, bj = 0;
    for (const auto &[score, limb_gap, i, j] : pairs) {
      TrackerSeed candidate;
      try {
        candidate.lines = {seedSegment(lines_[i]), seedSegment(lines_[j])};
      } catch (const DetectionFailed &) {
        if (!hint.accept) throw;  // as before: the best pair on the border is reported
        continue;
      }
      if (hint.accept && !hint.accept(candidate)) {
        ++refused;
        continue;
      }
      bi = i, bj = j, found = true;
      break;
    }
    if (!found && hint.accept && limb[0]) {
      if (auto one = oneLimbAndTheOther(hint, limb, record, description)) return *one;
    }
    if (!found && refused)
      throw DetectionFailed("no pair of near-parallel edges that looks like the cylinder (" + std::to_string(refused) +
                            " refused by their appearance)");
    if (!found)
      throw DetectionFailed(hint.empty() ? "no pair of near-parallel edges found (the two limbs of a cylinder)"
                                         : "no pair of near-parallel edges " + whereExpected(hint, "the cylinder"));
    if (refused) record["refused_by_appearance"] = refused;
    const DetectedLine &l1 = takeLine(bi), &l2 = takeLine(bj);
    seed.lines.push_back(seedSegment(l1));
    seed.lines.push_back(seedSegment(l2));
    record["lines"] = {lineRecord(l1), lineRecord(l2)};
    description = "limbs " + format("(%.1f, %.1f)-(%.1f, %.1f)", l1.a.get_u(), l1.a.get_v(), l1.b.get_u(), l1.b.get_v()) +
                  " and " + format("(%.1f, %.1f)-(%.1f, %.1f)", l2.a.get_u(), l2.a.get_v(), l2.b.get_u(), l2.b.get_v());
    return seed;
  }
}

std::optional<TrackerSeed> Detector::oneLimbAndTheOther(const DetectionHint &hint,
                                                        const std::optional<DetectedLine> (&limb)[2],
                                                        nlohmann::json &record, std::string &description) {
  // A motion-blurred limb's gradient may lie under Canny's threshold while the
  // other limb's is found: the other is put where the lost cylinder's width
  // puts it (the feet of the detected segment's ends on the two expected
  // limbs), the tracker's first search finds it, and the lost cylinder's look
  // judges both (hint.accept, strict here).
  for (size_t i = 0; i < lines_.size(); ++i) {
    if (line_taken_[i]) continue;
    for (int k = 0; k < 2; ++k) {
      const DetectedLine &found = lines_[i], &mine = *limb[k], &other = *limb[1 - k];
      if (lineGap(found, mine) > hint.gate_px || turnedPast(found, lastSeenLine(hint, k, 2), hint.gate_deg)) continue;
      auto foot = [](const DetectedLine &l, const vpImagePoint &p) {
        const double c = std::cos(l.theta), s = std::sin(l.theta), d = p.get_u() * c + p.get_v() * s - l.rho;
        vpImagePoint f;
        f.set_uv(p.get_u() - d * c, p.get_v() - d * s);
        return f;
      };
      DetectedLine across = found;
      for (vpImagePoint *end : {&across.a, &across.b}) {
        const vpImagePoint from = foot(mine, *end), to = foot(other, *end);
        end->set_uv(end->get_u() + to.get_u() - from.get_u(), end->get_v() + to.get_v() - from.get_v());
      }
      TrackerSeed candidate;
      candidate.placed_line = 1 - k;
      try {
        candidate.lines = {seedSegment(k == 0 ? found : across), seedSegment(k == 0 ? across : found)};
      } catch (const DetectionFailed &) {
        continue;
      }
      if (!hint.accept(candidate)) continue;
      takeLine(i);
      record["lines"] = {lineRecord(found)};
      record["other_limb"] = "where the lost cylinder's width puts it";
      description = "limb " + format("(%.1f, %.1f)-(%.1f, %.1f)", found.a.get_u(), found.a.get_v(), found.b.get_u(),
                                     found.b.get_v()) + " and the other where the cylinder's width puts it";
      return candidate;
    }
  }
  return std::nullopt;
}

TrackerSeed Detector::findQuadrilateral(const DetectionHint &hint, std::string &description, nlohmann::json &record) {
  {
    for (size_t k = 0; k < quadrilaterals_.size(); ++k) {
      if (quadrilateral_taken_[k]) continue;
      const auto &q = quadrilaterals_[k];
      double cu = 0, cv = 0;
      for (const auto &c : q) cu += c.get_u() / 4, cv += c.get_v() / 4;
      if (!inRoi(hint, cu, cv)) continue;
      if (hint.accept && !hint.accept(seedFromCorners(q))) continue;
      quadrilateral_taken_[k] = true;
      nlohmann::json corners = nlohmann::json::array();
      for (const auto &c : q) corners.push_back({c.get_u(), c.get_v()});
      record["corners"] = corners;
      description = "quadrilateral " + format("(%.1f, %.1f) (%.1f, %.1f)", q[0].get_u(), q[0].get_v(), q[1].get_u(),
                                              q[1].get_v()) +
                    format(" (%.1f, %.1f) (%.1f, %.1f)", q[2].get_u(), q[2].get_v(), q[3].get_u(), q[3].get_v());
      return seedFromCorners(q);
    }
    throw DetectionFailed("no convex four-cornered contour found (a square's outline)");
  }
}

TrackerSeed Detector::findEllipse(const DetectionHint &hint, std::string &description, nlohmann::json &record) {
  TrackerSeed seed;
  {
    std::optional<DetectedEllipse> expected;
    if (hint.predicted && hint.predicted->ellipse) {
      const ImageEllipse &p = *hint.predicted->ellipse;
      DetectedEllipse q;
      q.u = hint.cam.get_u0() + hint.cam.get_px() * p.xc;
      q.v = hint.cam.get_v0() + hint.cam.get_py() * p.yc;
      const double n20 = p.n20 * hint.cam.get_px() * hint.cam.get_px(), n02 = p.n02 * hint.cam.get_py() * hint.cam.get_py();
      const double n11 = p.n11 * hint.cam.get_px() * hint.cam.get_py();
      const double mean = (n20 + n02) / 2, gap = std::sqrt(std::pow((n20 - n02) / 2, 2) + n11 * n11);
      q.a = 2 * std::sqrt(std::max(0.0, mean + gap));
      q.b = 2 * std::sqrt(std::max(0.0, mean - gap));
      expected = q;
    }
    std::vector<std::pair<double, size_t>> order;
    for (size_t k = 0; k < ellipses_.size(); ++k) {
      if (ellipse_taken_[k]) continue;
      const DetectedEllipse &e = ellipses_[k];
      if (!inRoi(hint, e.u, e.v)) continue;
      double cost = 0;
      if (expected) {
        const double gap = std::hypot(e.u - expected->u, e.v - expected->v);
        // The same object: its centre within the gate, its size within a third.
        if (gap > hint.gate_px || std::fabs(e.a / expected->a - 1) > 0.33 || std::fabs(e.b / expected->b - 1) > 0.33) continue;
        cost += gap;
      }
      if (!hint.near.empty()) {
        const double gap = meanDistance(hint.near, [&](double u, double v) { return ellipseGap(e, u, v); });
        if (gap > hint.gate_px) continue;
        cost += gap;
      }
      order.push_back({cost, k});
    }
    std::stable_sort(order.begin(), order.end(), [](const auto &x, const auto &y) { return x.first < y.first; });
    if (hint.unique && !order.empty()) {
      // Contours of one object (a blurred edge's two sides) have centres
      // closer than its semi-minor axis; farther apart, they are two objects.
      const DetectedEllipse &first = ellipses_[order.front().second];
      for (const auto &candidate : order) {
        const DetectedEllipse &e = ellipses_[candidate.second];
        if (std::hypot(e.u - first.u, e.v - first.v) > std::min(first.b, e.b))
          throw DetectionFailed("more than one ellipse alike where it was last seen (which is it?)");
      }
    }
    for (const auto &candidate : order) {
      const size_t k = candidate.second;
      ellipse_taken_[k] = true;
      const DetectedEllipse &e = ellipses_[k];
      seed.has_ellipse = true;
      seed.ellipse_center.set_uv(e.u, e.v);
      ellipseMoments(e, seed.n20, seed.n11, seed.n02);
      record["ellipse"] = {{"center", {e.u, e.v}}, {"semi_axes", {e.a, e.b}}, {"angle_deg", e.angle * 180 / M_PI}, {"angle_rad", e.angle},
                           {"residual_px", e.residual}, {"contour_points", e.points}};
      description = "ellipse centre " + format("(%.1f, %.1f), semi-axes %.1f x %.1f px", e.u, e.v, e.a, e.b);
      return seed;
    }
    throw DetectionFailed(hint.empty() ? "no closed contour fitted by an ellipse found"
                                       : "no ellipse " + whereExpected(hint));
  }
}

}  // namespace primservo
