// The renderer's dots: each point of the scene drawn as a small dark disc
// facing the camera (radius `radius` metres: px·r/Z pixels), on whatever the
// pixels show, with its covered area per pixel from a 4 × 4 grid of samples.
// Its image is a disc centred on the point's projection, so the centre of
// gravity a dot tracker measures is the point's image (x, y).

#include <algorithm>
#include <cmath>

#include <visp3/core/vpPoint.h>

#include "Renderer.h"

namespace primservo {

void Renderer::paintDots(const vpHomogeneousMatrix &cMo) {
  const int W = int(width_), H = int(height_);
  constexpr int kSamples = 4;
  for (const auto &primitive : scene_) {
    const auto *point = std::get_if<PointPrimitive>(&primitive);
    if (!point) continue;
    vpPoint P(point->position[0], point->position[1], point->position[2]);
    P.track(cMo);
    if (P.get_Z() <= 1e-6) continue;  // behind the camera
    const double uc = cam_.get_u0() + cam_.get_px() * P.get_x(), vc = cam_.get_v0() + cam_.get_py() * P.get_y();
    const double ru = cam_.get_px() * point->radius / P.get_Z(), rv = cam_.get_py() * point->radius / P.get_Z();
    const int jmin = std::max(0, int(std::floor(uc - ru - 1))), jmax = std::min(W - 1, int(std::ceil(uc + ru + 1)));
    const int imin = std::max(0, int(std::floor(vc - rv - 1))), imax = std::min(H - 1, int(std::ceil(vc + rv + 1)));
    for (int i = imin; i <= imax; ++i) {
      float *row = &frame_[std::size_t(i) * width_];
      if (plain_) {  // pixels off the row's span hold nothing yet: the background, then the span grows
        Span &span = row_span_[i];
        const bool empty = span.lo > span.hi;
        for (int j = jmin; j <= jmax; ++j)
          if (empty || j < span.lo || j > span.hi) row[j] = float(settings_.background);
        span.lo = empty ? jmin : std::min(span.lo, jmin);
        span.hi = empty ? jmax : std::max(span.hi, jmax);
      }
      for (int j = jmin; j <= jmax; ++j) {
        int inside = 0;
        for (int a = 0; a < kSamples; ++a)
          for (int b = 0; b < kSamples; ++b) {
            const double du = (j - 0.5 + (b + 0.5) / kSamples - uc) / ru;
            const double dv = (i - 0.5 + (a + 0.5) / kSamples - vc) / rv;
            inside += du * du + dv * dv <= 1.0;
          }
        const float cover = float(inside) / (kSamples * kSamples);
        row[j] = row[j] * (1 - cover) + float(kDotGrey) * cover;
      }
    }
  }
}

}  // namespace primservo
