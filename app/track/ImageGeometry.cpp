#include "ImageGeometry.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpImageDraw.h>

namespace primservo {

bool clipToImage(vpImagePoint &a, vpImagePoint &b, double width, double height, double margin) {
  double t0 = 0, t1 = 1;
  const double du = b.get_u() - a.get_u(), dv = b.get_v() - a.get_v();
  const double p[4] = {-du, du, -dv, dv};
  const double q[4] = {a.get_u() - margin, width - 1 - margin - a.get_u(), a.get_v() - margin,
                       height - 1 - margin - a.get_v()};
  for (int k = 0; k < 4; ++k) {
    if (std::fabs(p[k]) < 1e-12) {
      if (q[k] < 0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
  }
  if (t0 >= t1) return false;
  const vpImagePoint a0 = a;
  a.set_uv(a0.get_u() + t0 * du, a0.get_v() + t0 * dv);
  b.set_uv(a0.get_u() + t1 * du, a0.get_v() + t1 * dv);
  return true;
}

void drawEllipse(vpImage<vpRGBa> &I, const vpImagePoint &center, double n20, double n11, double n02,
                 const vpColor &color, unsigned thickness) {
  // p = c + 2 C (cos t, sin t) with C the Cholesky factor of Σ.
  const double l11 = std::sqrt(std::max(n20, 1e-12)), l21 = n11 / l11;
  const double l22 = std::sqrt(std::max(n02 - l21 * l21, 1e-12));
  vpImagePoint previous;
  for (int k = 0; k <= 90; ++k) {
    const double t = 2 * M_PI * k / 90, a = 2 * std::cos(t), b = 2 * std::sin(t);
    vpImagePoint p;
    p.set_uv(center.get_u() + l11 * a, center.get_v() + l21 * a + l22 * b);
    if (k > 0) vpImageDraw::drawLine(I, previous, p, color, thickness);
    previous = p;
  }
}

}  // namespace primservo
