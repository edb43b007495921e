#include "LineProfiles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <visp3/core/vpPixelMeterConversion.h>

#include "EdgeProfile.h"
#include "SubpixelEdges.h"
#include "visp_ext/LineConvention.h"

namespace primservo {
namespace {

constexpr double kReachPx = 3.0;    // the edge is looked for this far either side of the line
constexpr int kStretchHalf = 10;    // a stretch's profile: ±10 px across the line
constexpr int kSitesPerStretch = 6, kMinSitesPerStretch = 4;
constexpr int kProfilesAround = 2;
constexpr int kLearnProfiles = 200, kStretchProfiles = 60;
constexpr int kCompareHalf = 28, kMinCompareHalf = 6;  // px either side a re-detected candidate is compared over
constexpr double kProfileSpacingPx = 1.0;
constexpr int kMinStretches = 3, kMaxStretches = 6;
constexpr size_t kMinTemplateSites = 6;
constexpr int kMaxPasses = 4;
constexpr double kSettledPx = 0.15;  // matching stops when no stretch moved more than this
constexpr double kMaxTemplateCentringPx = 1.5;  // a line farther from the edge on its mean profile learns nothing
constexpr double kStretchOutlierPx = 1.0;  // a matched point this far from the others' line is dropped

/// The line c u + s v = d in pixels, (c, s) its unit normal.
struct PixelLine {
  double c, s, d;
  double distance(const vpImagePoint &p) const { return c * p.get_u() + s * p.get_v() - d; }
  vpImagePoint foot(const vpImagePoint &p) const {
    const double t = distance(p);
    vpImagePoint f;
    f.set_uv(p.get_u() - t * c, p.get_v() - t * s);
    return f;
  }
};

PixelLine toPixels(const vpCameraParameters &cam, const ImageLine &l) {
  const double c = std::cos(l.theta) / cam.get_px(), s = std::sin(l.theta) / cam.get_py();
  const double d = l.rho + c * cam.get_u0() + s * cam.get_v0(), norm = std::hypot(c, s);
  return {c / norm, s / norm, d / norm};
}

/// The mean of the profiles across `across` at `members` of `sites`, read
/// every 1/per_pixel px over ±half px: the profiles of the majority's
/// contrast sign that lie in the image. Returns how many went in and their
/// mean foot point.
struct StackedProfile {
  std::vector<double> mean;
  vpImagePoint foot;
  int count = 0;
};

StackedProfile stack(const vpImage<unsigned char> &I, const PixelLine &across, const std::vector<vpImagePoint> &sites,
                     const std::vector<size_t> &members, int half, int per_pixel, int around) {
  const int M = half * per_pixel, n = 2 * M + 1;
  const double step_u = across.c / per_pixel, step_v = across.s / per_pixel;
  std::vector<std::vector<double>> profiles;
  std::vector<vpImagePoint> feet;
  std::vector<int> signs;
  int balance = 0;
  // `around` profiles each side of every site, kProfileSpacingPx apart along
  // the line: the texture and the noise average over more of the edge than
  // the sites alone (5 px apart by default).
  for (size_t i : members)
    for (int j = -around; j <= around; ++j) {
    std::vector<double> samples(n);
    vpImagePoint foot = across.foot(sites[i]);
    foot.set_uv(foot.get_u() - j * kProfileSpacingPx * across.s, foot.get_v() + j * kProfileSpacingPx * across.c);
    if (!readNormalProfile(I, foot, step_u, step_v, M, M, BeyondBorder::refuse, samples.data())) continue;
    double contrast = 0;
    for (int r = 1; r <= static_cast<int>(kReachPx) * per_pixel; ++r) contrast += samples[M + r] - samples[M - r];
    signs.push_back(contrast >= 0 ? 1 : -1);
    balance += signs.back();
    profiles.push_back(std::move(samples));
    feet.push_back(foot);
    }
  const int sign = balance >= 0 ? 1 : -1;  // profiles of the other sign are on something else
  StackedProfile out;
  out.mean.assign(n, 0.0);
  double u = 0, v = 0;
  for (size_t p = 0; p < profiles.size(); ++p) {
    if (signs[p] != sign) continue;
    for (int k = 0; k < n; ++k) out.mean[k] += profiles[p][k];
    u += feet[p].get_u(), v += feet[p].get_v(), ++out.count;
  }
  if (out.count == 0) return out;
  for (double &m : out.mean) m /= out.count;
  out.foot.set_uv(u / out.count, v / out.count);
  return out;
}

struct MatchedPoint {
  double x, y, weight, blur;
};

/// Weighted total least squares through `points` (normalised).
ImageLine fitThrough(const std::vector<MatchedPoint> &points) {
  double mx = 0, my = 0, w = 0;
  for (const auto &p : points) mx += p.weight * p.x, my += p.weight * p.y, w += p.weight;
  mx /= w, my /= w;
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto &p : points) {
    const double dx = p.x - mx, dy = p.y - my;
    sxx += p.weight * dx * dx, sxy += p.weight * dx * dy, syy += p.weight * dy * dy;
  }
  ImageLine l;
  l.theta = 0.5 * std::atan2(2 * sxy, sxx - syy) + M_PI / 2;  // the normal: the scatter's minor axis
  l.rho = mx * std::cos(l.theta) + my * std::sin(l.theta);
  return l;
}

}  // namespace

std::optional<EdgeTemplate> learnEdgeTemplate(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                              const ImageLine &line, const std::vector<vpImagePoint> &sites) {
  std::vector<size_t> all(sites.size());
  std::iota(all.begin(), all.end(), 0);
  if (sites.size() < kMinTemplateSites) return std::nullopt;
  // About kLearnProfiles profiles: a long line's sites alone average its texture out.
  const int around = std::clamp((kLearnProfiles / static_cast<int>(sites.size()) - 1) / 2, 0, kProfilesAround);
  const auto stacked =
      stack(I, toPixels(cam, line), sites, all, EdgeTemplate::kHalfWidth, EdgeTemplate::kPerPixel, around);
  if (stacked.count < static_cast<int>(kMinTemplateSites) * (2 * around + 1)) return std::nullopt;
  // Centred on the edge found on the mean profile itself (one pixel apart, as
  // for a site): a line a little off its edge does not shift the template.
  const int M = EdgeTemplate::kHalfWidth * EdgeTemplate::kPerPixel, half = profileHalfLength(static_cast<int>(kReachPx));
  if (half > EdgeTemplate::kHalfWidth) return std::nullopt;
  std::vector<double> pixels(2 * half + 1);
  for (int k = -half; k <= half; ++k) pixels[k + half] = stacked.mean[M + k * EdgeTemplate::kPerPixel];
  const auto edge = edgeInProfile(pixels.data(), static_cast<int>(kReachPx), true, [] { return true; });
  if (!edge || std::fabs(*edge) > kMaxTemplateCentringPx) return std::nullopt;
  std::vector<double> centred(stacked.mean.size());
  for (size_t k = 0; k < centred.size(); ++k) {
    const double from = std::clamp(k + *edge * EdgeTemplate::kPerPixel, 0.0, centred.size() - 1.001);
    const size_t i = static_cast<size_t>(from);
    centred[k] = (1 - (from - i)) * stacked.mean[i] + (from - i) * stacked.mean[i + 1];
  }
  return EdgeTemplate(centred);
}

std::optional<TemplateLine> matchEdgeTemplate(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                              const ImageLine &line, const std::vector<vpImagePoint> &sites,
                                              const EdgeTemplate &edge, double max_blur) {
  if (sites.size() < static_cast<size_t>(kMinSitesPerStretch * kMinStretches)) return std::nullopt;
  const int stretches =
      std::clamp(static_cast<int>(sites.size()) / kSitesPerStretch, kMinStretches, kMaxStretches);
  // The sites in order along the line, split into stretches.
  const PixelLine first = toPixels(cam, line);
  std::vector<size_t> order(sites.size());
  std::iota(order.begin(), order.end(), 0);
  auto along = [&](size_t i) { return -first.s * sites[i].get_u() + first.c * sites[i].get_v(); };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return along(a) < along(b); });
  std::vector<std::vector<size_t>> members(stretches);
  for (size_t r = 0; r < order.size(); ++r) members[r * stretches / order.size()].push_back(order[r]);

  TemplateLine current{line, 0};
  // Each pass reads the profiles across the result of the one before, so that
  // a shift or tilt of the input line does not smear them: until the matched
  // offsets are all small.
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    double largest_offset = 0;
    const PixelLine across = toPixels(cam, current.line);
    std::vector<MatchedPoint> points;
    for (const auto &m : members) {
      // About kStretchProfiles profiles: a long line's stretches need no more than its sites.
      const int around = std::clamp((kStretchProfiles / static_cast<int>(m.size()) - 1) / 2, 0, kProfilesAround);
      const auto stacked = stack(I, across, sites, m, kStretchHalf, 1, around);
      if (stacked.count < kMinSitesPerStretch * (2 * around + 1)) continue;
      const auto match = edge.match(stacked.mean.data(), kStretchHalf, kReachPx, max_blur);
      if (!match) continue;
      largest_offset = std::max(largest_offset, std::fabs(match->offset));
      vpImagePoint at;
      at.set_uv(stacked.foot.get_u() + match->offset * across.c, stacked.foot.get_v() + match->offset * across.s);
      MatchedPoint p{0, 0, static_cast<double>(stacked.count), match->blur};
      vpPixelMeterConversion::convertPoint(cam, at, p.x, p.y);
      points.push_back(p);
    }
    // A stretch off the others' line (an end of the edge, something else across it) is dropped, the worst first.
    while (points.size() > 3) {
      const ImageLine fit = fitThrough(points);
      size_t worst = 0;
      double worst_px = 0;
      for (size_t i = 0; i < points.size(); ++i) {
        const double px = std::fabs(points[i].x * std::cos(fit.theta) + points[i].y * std::sin(fit.theta) - fit.rho) *
                          cam.get_px();
        if (px > worst_px) worst_px = px, worst = i;
      }
      if (worst_px <= kStretchOutlierPx) break;
      points.erase(points.begin() + worst);
    }
    if (points.size() < static_cast<size_t>(kMinStretches)) return std::nullopt;
    current.line = fitThrough(points);
    alignLineToReference(current.line.rho, current.line.theta, line.rho, line.theta);
    std::vector<double> blurs;
    for (const auto &p : points) blurs.push_back(p.blur);
    std::nth_element(blurs.begin(), blurs.begin() + blurs.size() / 2, blurs.end());
    current.blur = blurs[blurs.size() / 2];
    if (largest_offset < kSettledPx) break;
  }
  return current;
}

std::optional<EdgeTemplate::Match> compareWithTemplate(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                                       const ImageLine &line, const std::vector<vpImagePoint> &sites,
                                                       const EdgeTemplate &edge) {
  const PixelLine across = toPixels(cam, line);
  const int W = kCompareHalf, n = 2 * W + 1;
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const auto &site : sites) {
    const vpImagePoint foot = across.foot(site);
    for (int t = -W; t <= W; ++t) {
      vpImagePoint at;
      at.set_uv(foot.get_u() + t * across.c, foot.get_v() + t * across.s);
      double value = 0;
      if (readNormalProfile(I, at, across.c, across.s, 0, 0, BeyondBorder::refuse, &value)) sum[t + W] += value, ++count[t + W];
    }
  }
  // The window about the line where most profiles are in the image.
  const int enough = std::max(3, static_cast<int>(sites.size()) / 2);
  if (count[W] < enough) return std::nullopt;
  int first = 0, last = 0;
  while (first > -W && count[first - 1 + W] >= enough) --first;
  while (last < W && count[last + 1 + W] >= enough) ++last;
  if (first > -kMinCompareHalf || last < kMinCompareHalf) return std::nullopt;
  std::vector<double> mean;
  for (int t = first; t <= last; ++t) mean.push_back(sum[t + W] / count[t + W]);
  if (auto fit = edge.match(mean.data(), first, last, kReachPx)) return fit;
  // Judged, and nothing alike: the contrast the other way, or the edge out of reach.
  return EdgeTemplate::Match{0, 0, 0, 0, std::numeric_limits<double>::infinity()};
}

std::optional<GreyStep> greyStepAcross(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                       const ImageLine &line, const vpImagePoint &a, const vpImagePoint &b) {
  constexpr int kStepReach = 3, kMinStepProfiles = 10;
  const PixelLine across = toPixels(cam, line);
  const vpImagePoint from = across.foot(a), to = across.foot(b);
  const int count = static_cast<int>(vpImagePoint::distance(from, to)) + 1;
  double sum = 0, squares = 0;
  int used = 0;
  double samples[2 * kStepReach + 1];
  for (int i = 0; i < count; ++i) {
    const double f = count > 1 ? static_cast<double>(i) / (count - 1) : 0.5;
    vpImagePoint at;
    at.set_uv(from.get_u() + f * (to.get_u() - from.get_u()), from.get_v() + f * (to.get_v() - from.get_v()));
    if (!readNormalProfile(I, at, across.c, across.s, kStepReach, kStepReach, BeyondBorder::refuse, samples)) continue;
    double step = 0;
    for (int r = 1; r <= kStepReach; ++r) step += samples[kStepReach + r] - samples[kStepReach - r];
    step /= kStepReach;
    sum += step, squares += step * step, ++used;
  }
  if (used < kMinStepProfiles) return std::nullopt;
  const double mean = sum / used, variance = std::max(0.0, squares / used - mean * mean);
  // Profiles a pixel apart are not independent (the texture and a blur span
  // pixels): the error counts one in three.
  return GreyStep{mean, std::sqrt(variance / std::max(1, used / 3))};
}

}  // namespace primservo
