#include "Renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "RenderFilters.h"

namespace primservo {
namespace {

constexpr int kSupersampling = 8;  // kSupersampling^2 subsamples per supersampled pixel
constexpr double kNearDepth = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kPartsPerPrimitive = 4;
/// Below this contour radius (pixels) a sphere's edge is not straight across a pixel.
constexpr double kMinContourRadiusPx = 4.0;

double dot(const Vec3 &a, const Vec3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 normalized(const Vec3 &a) {
  const double n = std::sqrt(dot(a, a));
  if (n <= 0) throw std::invalid_argument("Renderer: zero-length direction in the scene");
  return {a[0] / n, a[1] / n, a[2] / n};
}

Vec3 add(const Vec3 &a, const Vec3 &b, double s = 1.0) {
  return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
}

Vec3 cross(const Vec3 &a, const Vec3 &b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Rigid transform of a point: cMo * oP.
Vec3 transformPoint(const vpHomogeneousMatrix &cMo, const Vec3 &oP) {
  Vec3 cP;
  for (unsigned r = 0; r < 3; ++r)
    cP[r] = cMo[r][0] * oP[0] + cMo[r][1] * oP[1] + cMo[r][2] * oP[2] + cMo[r][3];
  return cP;
}

/// Rotation of a direction: cRo * oV.
Vec3 rotateVector(const vpHomogeneousMatrix &cMo, const Vec3 &oV) {
  Vec3 cV;
  for (unsigned r = 0; r < 3; ++r) cV[r] = cMo[r][0] * oV[0] + cMo[r][1] * oV[1] + cMo[r][2] * oV[2];
  return cV;
}

/// The image line l . (x, y, 1) >= 0 in pixel coordinates.
HalfPlane toPixels(const Vec3 &l, const vpCameraParameters &cam) {
  const double a = l[0] / cam.get_px(), b = l[1] / cam.get_py();
  return {a, b, l[2] - a * cam.get_u0() - b * cam.get_v0()};
}

/// 8-bit grey level of v + ½ (the ½ already added): clamped, then truncated.
inline std::uint8_t toByte(float v) { return std::uint8_t(std::min(std::max(v, 0.f), 255.5f)); }

}  // namespace

Renderer::Renderer(std::vector<Primitive> scene, const vpCameraParameters &cam, unsigned width,
                   unsigned height, const RenderSettings &settings)
    : scene_(std::move(scene)),
      cam_(cam),
      width_(width),
      height_(height),
      settings_(settings),
      plain_(!settings.textured_background && settings.light_gradient == 0.0 && settings.blur_sigma <= 0.0),
      noise_(settings.seed) {
  if (width == 0 || height == 0) throw std::invalid_argument("Renderer: image size must be positive");
  const std::size_t n = std::size_t(width) * height;
  frame_.resize(n);
  ids_.resize(n);
  levels_.resize(width);
  row_span_.resize(height);
  buildBackground();
  const auto &quantiles = GaussianNoise::quantiles();
  const float sigma = float(settings.noise_sigma);
  for (int k = 0; k < GaussianNoise::kLevels; ++k) {
    noise_grey_[k] = sigma * quantiles[k] + 0.5f;
    noisy_background_[k] = toByte(float(settings.background) + noise_grey_[k]);
  }
  // Sheared regular grid: every subsample has its own column and its own row
  // (N^2 distinct x and y), so the coverage of near-vertical and
  // near-horizontal edges is resolved to 1/N^2 of a pixel, not 1/N.
  const int N = kSupersampling;
  for (int ky = 0; ky < N; ++ky)
    for (int kx = 0; kx < N; ++kx)
      subpixel_offsets_.push_back({(kx + (ky + 0.5) / N) / N - 0.5, (ky + (kx + 0.5) / N) / N - 0.5});
}

void Renderer::buildBackground() {
  background_.assign(std::size_t(width_) * height_, float(settings_.background));
  if (!settings_.textured_background) return;
  // A generator of its own, so the texture does not consume the noise stream.
  std::mt19937 texture_engine(settings_.seed ^ 0x9e3779b9u);
  const std::vector<float> coarse = valueNoise(width_, height_, 32, texture_engine);
  const std::vector<float> fine = valueNoise(width_, height_, 8, texture_engine);
  constexpr float kAmplitude = 15.f;
  for (std::size_t k = 0; k < background_.size(); ++k)
    background_[k] += kAmplitude * (0.7f * coarse[k] + 0.3f * fine[k]);
}

float Renderer::backgroundAt(std::size_t k) const { return plain_ ? float(settings_.background) : background_[k]; }

void Renderer::render(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I) {
  prepareFrame(cMo);
  computeSpans();
  if (!plain_) std::copy(background_.begin(), background_.end(), frame_.begin());
  castPixelCentres(!plain_);
  resolveSilhouettes();
  paintDots(cMo);
  if (settings_.light_gradient != 0.0) {
    const double step = width_ > 1 ? settings_.light_gradient / (width_ - 1) : 0.0;
    for (unsigned i = 0; i < height_; ++i) {
      float *row = &frame_[std::size_t(i) * width_];
      for (unsigned j = 0; j < width_; ++j) row[j] += float(step * j);
    }
  }
  if (settings_.blur_sigma > 0.0) gaussianBlur(frame_, scratch_, int(width_), int(height_), settings_.blur_sigma);
  writeImage(I);
}

/// Noise and the conversion to 8 bits in one pass, one row at a time; every
/// pixel draws one noise level in raster order whatever the path.
void Renderer::writeImage(vpImage<unsigned char> &I) {
  if (I.getWidth() != width_ || I.getHeight() != height_) I.resize(height_, width_);
  const bool noisy = settings_.noise_sigma > 0.0;
  const std::uint8_t background = toByte(float(settings_.background) + 0.5f);
  const int W = int(width_);
  for (unsigned i = 0; i < height_; ++i) {
    std::uint8_t *out = I.bitmap + std::size_t(i) * W;
    const float *in = &frame_[std::size_t(i) * W];
    if (noisy) noise_.drawLevels(levels_.data(), W);
    const std::uint16_t *level = levels_.data();
    const Span span = plain_ ? row_span_[i] : Span{0, W - 1};
    const int lo = std::clamp(span.lo, 0, W), hi = std::min(W - 1, span.hi);
    int j = 0;
    for (; j < lo; ++j) out[j] = noisy ? noisy_background_[level[j]] : background;
    if (noisy)
      for (; j <= hi; ++j) out[j] = toByte(in[j] + noise_grey_[level[j]]);
    else
      for (; j <= hi; ++j) out[j] = toByte(in[j] + 0.5f);
    for (j = std::max(j, lo); j < W; ++j) out[j] = noisy ? noisy_background_[level[j]] : background;
  }
}

Renderer::PixelBox Renderer::projectedBox(const std::vector<Vec3> &corners) const {
  const int W = int(width_), H = int(height_);
  PixelBox box{0, W - 1, 0, H - 1};
  bool all_in_front = true;
  for (const Vec3 &c : corners) all_in_front = all_in_front && c[2] > kNearDepth;
  if (all_in_front) {
    double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
    for (const Vec3 &c : corners) {
      const double u = cam_.get_u0() + cam_.get_px() * c[0] / c[2];
      const double v = cam_.get_v0() + cam_.get_py() * c[1] / c[2];
      umin = std::min(umin, u), umax = std::max(umax, u);
      vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    }
    // Margin of 2 pixels: pixels whose square touches the primitive, and their neighbours.
    auto clampTo = [](double value, int hi) { return int(std::max(-1.0, std::min(double(hi + 1), value))); };
    box.jmin = std::max(box.jmin, clampTo(std::floor(umin) - 2, W));
    box.jmax = std::min(box.jmax, clampTo(std::ceil(umax) + 2, W));
    box.imin = std::max(box.imin, clampTo(std::floor(vmin) - 2, H));
    box.imax = std::min(box.imax, clampTo(std::ceil(vmax) + 2, H));
  }
  return box;
}

void Renderer::prepareFrame(const vpHomogeneousMatrix &cMo) {
  cylinders_.clear();
  spheres_.clear();
  squares_.clear();
  half_planes_.clear();
  std::vector<Vec3> corners;
  for (std::size_t index = 0; index < scene_.size(); ++index) {
    const int id = int(index) * kPartsPerPrimitive;
    std::visit(
        [&](const auto &primitive) {
          using T = std::decay_t<decltype(primitive)>;
          if constexpr (std::is_same_v<T, CylinderPrimitive>) {
            CylinderInView cyl;
            const Vec3 a = normalized(rotateVector(cMo, primitive.axis));
            const Vec3 p = transformPoint(cMo, primitive.point);
            cyl.a = a;
            cyl.pa = dot(p, a);
            cyl.p_perp = add(p, a, -cyl.pa);
            cyl.radius = primitive.radius;
            cyl.C = dot(cyl.p_perp, cyl.p_perp) - primitive.radius * primitive.radius;
            cyl.half_length = primitive.length / 2;
            cyl.closed = primitive.closed;
            cyl.id = id;
            // Limbs: with u = p_perp/|p_perp| and w = a x u, the side's
            // discriminant B^2 - A C is r^2 (u.d)^2 - C (w.d)^2 =
            // (l1.d)(l2.d), l1,2 = r u -+ sqrt(C) w: the rays that hit the
            // side in front of the camera are those with l1.d >= 0 and l2.d >= 0.
            if (cyl.C > 1e-12) {
              const Vec3 u = normalized(cyl.p_perp), w = cross(a, u);
              const double sc = std::sqrt(cyl.C);
              cyl.limbs[0] = toPixels(add(Vec3{cyl.radius * u[0], cyl.radius * u[1], cyl.radius * u[2]}, w, -sc), cam_);
              cyl.limbs[1] = toPixels(add(Vec3{cyl.radius * u[0], cyl.radius * u[1], cyl.radius * u[2]}, w, sc), cam_);
              cyl.has_limbs = true;
            }
            // Bounding box of the finite cylinder: end centres +- r sqrt(1 - a_k^2) along each axis.
            const Vec3 ext{primitive.radius * std::sqrt(std::max(0.0, 1 - a[0] * a[0])),
                           primitive.radius * std::sqrt(std::max(0.0, 1 - a[1] * a[1])),
                           primitive.radius * std::sqrt(std::max(0.0, 1 - a[2] * a[2]))};
            Vec3 lo, hi;
            for (int k = 0; k < 3; ++k) {
              const double e0 = p[k] + cyl.half_length * a[k], e1 = p[k] - cyl.half_length * a[k];
              lo[k] = std::min(e0, e1) - ext[k];
              hi[k] = std::max(e0, e1) + ext[k];
            }
            corners.clear();
            for (int k = 0; k < 8; ++k)
              corners.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
            cyl.box = projectedBox(corners);
            cylinders_.push_back(cyl);
          } else if constexpr (std::is_same_v<T, SpherePrimitive>) {
            SphereInView sph;
            sph.c = transformPoint(cMo, primitive.center);
            sph.radius = primitive.radius;
            sph.C = dot(sph.c, sph.c) - primitive.radius * primitive.radius;
            sph.id = id;
            corners.clear();
            const double r = primitive.radius;
            for (int k = 0; k < 8; ++k)
              corners.push_back({sph.c[0] + (k & 1 ? r : -r), sph.c[1] + (k & 2 ? r : -r), sph.c[2] + (k & 4 ? r : -r)});
            sph.box = projectedBox(corners);
            // Contour radius (pixels) of the cone of tangent rays, seen along its axis.
            sph.has_contour = sph.c[2] > r + kNearDepth && sph.C > 0 &&
                              cam_.get_px() * r / std::sqrt(sph.C) > kMinContourRadiusPx;
            spheres_.push_back(sph);
          } else if constexpr (std::is_same_v<T, SquarePrimitive>) {
            SquareInView sq;
            const auto [e1, e2] = squareEdgeFrame(primitive);
            sq.e1 = rotateVector(cMo, e1);
            sq.e2 = rotateVector(cMo, e2);
            sq.n = normalized(rotateVector(cMo, primitive.normal));
            const Vec3 c = transformPoint(cMo, primitive.center);
            sq.nc = dot(sq.n, c);
            sq.c1 = dot(sq.e1, c);
            sq.c2 = dot(sq.e2, c);
            sq.half_side = primitive.side / 2;
            sq.id = id;
            corners.clear();
            for (const Vec3 &oP : squareCorners(primitive)) corners.push_back(transformPoint(cMo, oP));
            sq.box = projectedBox(corners);
            sq.has_outline = std::all_of(corners.begin(), corners.end(), [](const Vec3 &q) { return q[2] > kNearDepth; });
            if (sq.has_outline) {
              std::array<std::array<double, 2>, 4> uv;
              for (int k = 0; k < 4; ++k)
                uv[k] = {cam_.get_u0() + cam_.get_px() * corners[k][0] / corners[k][2],
                         cam_.get_v0() + cam_.get_py() * corners[k][1] / corners[k][2]};
              double area2 = 0;
              for (int k = 0; k < 4; ++k) area2 += uv[k][0] * uv[(k + 1) % 4][1] - uv[(k + 1) % 4][0] * uv[k][1];
              const double orientation = area2 >= 0 ? 1.0 : -1.0;
              for (int k = 0; k < 4; ++k) {
                const auto &p0 = uv[k], &p1 = uv[(k + 1) % 4];
                // inside: cross(p1 - p0, x - p0) has the polygon's orientation
                const double a = -(p1[1] - p0[1]) * orientation, b = (p1[0] - p0[0]) * orientation;
                sq.edges[k] = {a, b, -(a * p0[0] + b * p0[1])};
              }
              sq.has_outline = std::fabs(area2) > 1e-9;
            }
            squares_.push_back(sq);
          } else if constexpr (std::is_same_v<T, LinePrimitive>) {
            if (primitive.geometry && primitive.half_plane) prepareHalfPlane(primitive, cMo, id);
          }
          // Points and ellipses are not solids: nothing to draw.
        },
        scene_[index]);
  }
}

void Renderer::prepareHalfPlane(const LinePrimitive &line, const vpHomogeneousMatrix &cMo, int id) {
  HalfPlaneInView h;
  const Vec3 d = normalized(rotateVector(cMo, line.direction));
  h.s = normalized(rotateVector(cMo, *line.half_plane));
  h.n = normalized(cross(d, h.s));
  const Vec3 p = transformPoint(cMo, line.point);
  h.nc = dot(h.n, p);
  h.cs = dot(h.s, p);
  h.id = id;
  h.box = PixelBox{0, int(width_) - 1, 0, int(height_) - 1};
  // The ray t d hits the plane at t = nc / (d.n), in front when sign(nc) d.n > 0,
  // on the half-plane when s.(t d) >= cs, i.e. sign(nc) d.(nc s - cs n) >= 0.
  h.has_outline = std::fabs(h.nc) > 1e-9;
  if (h.has_outline) {
    const double sigma = h.nc > 0 ? 1.0 : -1.0;
    h.edges[0] = toPixels({sigma * (h.nc * h.s[0] - h.cs * h.n[0]), sigma * (h.nc * h.s[1] - h.cs * h.n[1]),
                           sigma * (h.nc * h.s[2] - h.cs * h.n[2])},
                          cam_);
    h.edges[1] = toPixels({sigma * h.n[0], sigma * h.n[1], sigma * h.n[2]}, cam_);
  }
  half_planes_.push_back(h);
}

}  // namespace primservo
