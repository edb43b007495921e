#include "Overlay.h"

#include <cmath>
#include <cstdio>

#include <visp3/core/vpFont.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMeterPixelConversion.h>

#include "ImageGeometry.h"

namespace primservo {
namespace {

std::string baseName(const std::string &name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

void drawImageLine(vpImage<vpRGBa> &I, const vpCameraParameters &cam, double rho, double theta, const vpColor &color) {
  const double reach = 2.0 * (I.getWidth() + I.getHeight()) / cam.get_px();
  vpImagePoint a, b;
  const double x0 = rho * std::cos(theta), y0 = rho * std::sin(theta);
  vpMeterPixelConversion::convertPoint(cam, x0 - reach * std::sin(theta), y0 + reach * std::cos(theta), a);
  vpMeterPixelConversion::convertPoint(cam, x0 + reach * std::sin(theta), y0 - reach * std::cos(theta), b);
  if (clipToImage(a, b, I.getWidth(), I.getHeight(), 0)) vpImageDraw::drawLine(I, a, b, color, 1);
}

void drawImageEllipse(vpImage<vpRGBa> &I, const vpCameraParameters &cam, const ImageEllipse &e, const vpColor &color) {
  vpImagePoint c;
  vpMeterPixelConversion::convertPoint(cam, e.xc, e.yc, c);
  const double px = cam.get_px(), py = cam.get_py();
  drawEllipse(I, c, e.n20 * px * px, e.n11 * px * py, e.n02 * py * py, color, 1);
  vpImageDraw::drawCross(I, c, 7, color, 1);
}

void drawMeasurement(vpImage<vpRGBa> &I, const vpCameraParameters &cam, const ImageMeasurement &m, const vpColor &color) {
  for (const auto &l : m.lines) drawImageLine(I, cam, l.rho, l.theta, color);
  if (m.ellipse) drawImageEllipse(I, cam, *m.ellipse, color);
  for (const auto &p : m.points) {
    vpImagePoint ip;
    ip.set_uv(cam.get_u0() + cam.get_px() * p.x, cam.get_v0() + cam.get_py() * p.y);
    vpImageDraw::drawCircle(I, ip, 6, color, 1);
  }
}

/// s_d drawn from the feature names: (rho, theta) pairs are lines; (xc, yc, mu)
/// a sphere's circle (μ = 4 n20 for a circle); (x, y, n20, n11, n02) an ellipse.
void drawDesired(vpImage<vpRGBa> &I, const vpCameraParameters &cam, const std::vector<std::string> &names,
                 const std::vector<double> &sd, const vpColor &color) {
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string n = baseName(names[i]);
    if (n.rfind("rho", 0) == 0 && i + 1 < sd.size()) drawImageLine(I, cam, sd[i], sd[i + 1], color);
    if (n == "xc" && i + 2 < sd.size() && sd[i + 2] > 0)
      drawImageEllipse(I, cam, {sd[i], sd[i + 1], sd[i + 2] / 4, 0, sd[i + 2] / 4}, color);
    if (n == "x" && i + 4 < sd.size() && baseName(names[i + 2]) == "n20")
      drawImageEllipse(I, cam, {sd[i], sd[i + 1], sd[i + 2], sd[i + 3], sd[i + 4]}, color);
  }
}

}  // namespace

std::vector<std::optional<ImageMeasurement>> predictionsOf(const ServoSession &session) {
  std::vector<std::optional<ImageMeasurement>> p;
  for (size_t k = 0; k < session.primitiveCount(); ++k) p.push_back(session.predicted(k));
  return p;
}

void drawOverlay(vpImage<vpRGBa> &I, const ServoSession &session, const vpCameraParameters &cam,
                 const std::vector<std::optional<ImageMeasurement>> &predictions, const OverlayStatus &status,
                 bool tracked_primitives) {
  drawDesired(I, cam, session.featureNames(), session.s_d(), vpColor::yellow);
  for (const auto &p : predictions)
    if (p) drawMeasurement(I, cam, *p, vpColor::cyan);
  if (tracked_primitives) session.draw(I);
  char text[256];
  std::snprintf(text, sizeof text, "frame %ld  iteration %d  |s - s_d| %.3g  %s%s%s", status.frame, status.iteration,
                status.err_norm, status.tracked ? "tracked" : "LOST", status.note.empty() ? "" : "  ",
                status.note.c_str());
  static const vpFont font(14, vpFont::GENERIC_MONOSPACE);
  font.drawText(I, text, vpImagePoint(4, 4), vpColor::white, vpColor::black);
}

}  // namespace primservo
