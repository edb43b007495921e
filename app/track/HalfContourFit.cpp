#include "HalfContourFit.h"

#include <cmath>

#include <visp3/core/vpMath.h>

#include "PixelEllipses.h"
#include "SubpixelEdges.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

constexpr double kOpenGapDeg = 90;    // a contour with a gap this long is fitted on part of it
constexpr double kNeighbourSteps = 3;  // edges within this many sample steps along the contour are neighbours
constexpr int kMaxLevers = 3;          // edges (or groups) dropped one after the other, at most
constexpr size_t kMaxLeverEdges = 3;   // a group left out together holds this many edges at most
constexpr size_t kMinKept = 3 * kMinSites;

/// Edges left out together, and the ellipse fitted without them.
struct Lever {
  std::vector<size_t> members;
  ImageEllipse without;
};

/// Among each edge alone and each edge with its neighbours along the contour
/// (within `reach` of its parameter on e, kMaxLeverEdges at most: two strays
/// side by side each bend the fit made without the other), the group whose
/// every member lies farthest beyond `floor_px` and 3 robust sigmas from the
/// ellipse fitted without the group; nothing when no group does.
std::optional<Lever> worstLever(const std::vector<vpImagePoint> &edges, const PixelEllipse &e, double reach,
                                const vpCameraParameters &cam, double floor_px) {
  std::vector<double> t;
  for (const auto &p : edges) t.push_back(e.parameterOf(p));
  std::optional<Lever> worst;
  double worst_px = 0;
  std::vector<vpImagePoint> others;
  std::vector<double> gaps;
  auto judge = [&](const std::vector<size_t> &group) {
    others.clear();
    for (size_t j = 0, g = 0; j < edges.size(); ++j) {
      if (g < group.size() && group[g] == j) {
        ++g;
        continue;
      }
      others.push_back(edges[j]);
    }
    const auto without = fitEllipse(others, cam, EllipseSolver::normal_equations);
    if (!without) return;
    const PixelEllipse w = toPixels(cam, *without);
    gaps.clear();
    for (const auto &p : others) gaps.push_back(pixelDistance(w, p));
    const double limit = std::max(3 * 1.4826 * medianInPlace(gaps), floor_px);
    double nearest = INFINITY;
    for (size_t j : group) nearest = std::min(nearest, pixelDistance(w, edges[j]));
    if (nearest > limit && nearest > worst_px) worst_px = nearest, worst = Lever{group, *without};
  };
  std::vector<size_t> group;
  for (size_t i = 0; i < edges.size(); ++i) {
    judge({i});
    group.clear();
    for (size_t j = 0; j < edges.size(); ++j)
      if (std::fabs(std::remainder(t[i] - t[j], 2 * M_PI)) <= reach) group.push_back(j);
    if (group.size() > 1 && group.size() <= kMaxLeverEdges) judge(group);
  }
  return worst;
}

}  // namespace

std::optional<ImageEllipse> withoutUnsupportedEdges(std::vector<vpImagePoint> &edges, const ImageEllipse &fit,
                                                    const vpCameraParameters &cam, double sample_step_deg,
                                                    double floor_px) {
  const double open_gap = vpMath::rad(kOpenGapDeg);
  if (edges.size() <= kMinKept || largestGap(toPixels(cam, fit), edges) < open_gap) return std::nullopt;
  std::optional<ImageEllipse> result;
  const double reach = vpMath::rad(kNeighbourSteps * sample_step_deg);
  for (int lever = 0; lever < kMaxLevers && edges.size() > kMinKept; ++lever) {
    if (largestGap(toPixels(cam, result ? *result : fit), edges) < open_gap) break;
    const auto worst = worstLever(edges, toPixels(cam, result ? *result : fit), reach, cam, floor_px);
    if (!worst) break;
    for (auto k = worst->members.rbegin(); k != worst->members.rend(); ++k) edges.erase(edges.begin() + static_cast<long>(*k));
    result = worst->without;
  }
  return result;
}

}  // namespace primservo
