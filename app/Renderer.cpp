#include "Renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace primservo {
namespace {

constexpr int kSupersampling = 8;  // kSupersampling^2 subsamples per silhouette pixel
constexpr double kNearDepth = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Surface parts, so that a change of part (cylinder side against end disc) is
// treated like a silhouette and supersampled.
constexpr int kPartsPerPrimitive = 4;
enum CylinderPart { kOuterSide = 0, kInnerSide = 1, kTopDisc = 2, kBottomDisc = 3 };

double dot(const Vec3 &a, const Vec3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 normalized(const Vec3 &a) {
  const double n = std::sqrt(dot(a, a));
  if (n <= 0) throw std::invalid_argument("Renderer: zero-length direction in the scene");
  return {a[0] / n, a[1] / n, a[2] / n};
}

Vec3 add(const Vec3 &a, const Vec3 &b, double s = 1.0) {
  return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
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

/// d . v for the ray direction d = (x, y, 1).
inline double rayDot(double x, double y, const Vec3 &v) { return x * v[0] + y * v[1] + v[2]; }

/// Headlight shading from the cosine between the normal and the light.
inline double shade(double n_dot_l) {
  return Renderer::kAmbient + Renderer::kDiffuse * n_dot_l * n_dot_l;
}

/// Smooth value noise in [-1, 1]: random lattice values, cubic-smoothstep interpolation.
std::vector<float> valueNoise(unsigned width, unsigned height, unsigned cell, std::mt19937 &engine) {
  const unsigned nx = width / cell + 2, ny = height / cell + 2;
  std::uniform_real_distribution<float> uniform(-1.f, 1.f);
  std::vector<float> lattice(nx * ny);
  for (float &value : lattice) value = uniform(engine);
  auto smooth = [](float t) { return t * t * (3.f - 2.f * t); };
  std::vector<float> noise(width * height);
  for (unsigned i = 0; i < height; ++i) {
    const unsigned gi = i / cell;
    const float ti = smooth(float(i % cell) / cell);
    for (unsigned j = 0; j < width; ++j) {
      const unsigned gj = j / cell;
      const float tj = smooth(float(j % cell) / cell);
      const float top = lattice[gi * nx + gj] * (1 - tj) + lattice[gi * nx + gj + 1] * tj;
      const float bottom = lattice[(gi + 1) * nx + gj] * (1 - tj) + lattice[(gi + 1) * nx + gj + 1] * tj;
      noise[i * width + j] = top * (1 - ti) + bottom * ti;
    }
  }
  return noise;
}

std::vector<float> gaussianKernel(double sigma) {
  const int radius = std::max(1, int(std::ceil(3 * sigma)));
  std::vector<float> kernel(2 * radius + 1);
  double sum = 0;
  for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] = float(std::exp(-0.5 * k * k / (sigma * sigma)));
  for (float &w : kernel) w = float(w / sum);
  return kernel;
}

}  // namespace

Renderer::Renderer(std::vector<Primitive> scene, const vpCameraParameters &cam, unsigned width,
                   unsigned height, const RenderSettings &settings)
    : scene_(std::move(scene)),
      cam_(cam),
      width_(width),
      height_(height),
      settings_(settings),
      noise_engine_(settings.seed) {
  if (width == 0 || height == 0) throw std::invalid_argument("Renderer: image size must be positive");
  const std::size_t n = std::size_t(width) * height;
  frame_.resize(n);
  scratch_.resize(n);
  ids_.resize(n);
  buildBackground();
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

void Renderer::render(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I) {
  prepareFrame(cMo);
  std::copy(background_.begin(), background_.end(), frame_.begin());
  std::fill(ids_.begin(), ids_.end(), -1);
  castPixelCentres();
  supersampleSilhouettes();
  applyLightGradient();
  applyBlur();
  applyNoise();
  writeImage(I);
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
            squares_.push_back(sq);
          }
          // Lines, points and ellipses are not solids: nothing to draw.
        },
        scene_[index]);
  }
  union_box_ = PixelBox{};
  union_box_.jmin = int(width_), union_box_.imin = int(height_);
  auto grow = [this](const PixelBox &b) {
    if (b.jmin > b.jmax || b.imin > b.imax) return;
    union_box_.jmin = std::min(union_box_.jmin, b.jmin), union_box_.jmax = std::max(union_box_.jmax, b.jmax);
    union_box_.imin = std::min(union_box_.imin, b.imin), union_box_.imax = std::max(union_box_.imax, b.imax);
  };
  for (const auto &c : cylinders_) grow(c.box);
  for (const auto &s : spheres_) grow(s.box);
  for (const auto &s : squares_) grow(s.box);
}

/// Nearest surface along the ray through normalised point (x, y); (i, j) is the
/// pixel the point belongs to, for the bounding-box culling. The ray parameter
/// of d = (x, y, 1) is the depth Z.
Renderer::Sample Renderer::castRay(double x, double y, int i, int j) const {
  Sample best;
  best.depth = kInf;
  const double dd = x * x + y * y + 1;  // |d|^2
  auto offer = [&best](double depth, double grey, int id) {
    if (depth > kNearDepth && depth < best.depth) best = Sample{grey, depth, id};
  };

  for (const SphereInView &s : spheres_) {
    if (!s.box.contains(i, j)) continue;
    // |t d - c|^2 = r^2  =>  t^2 |d|^2 - 2 t (d.c) + |c|^2 - r^2 = 0
    const double b = rayDot(x, y, s.c);
    const double disc = b * b - dd * s.C;
    if (disc < 0) continue;
    const double root = std::sqrt(disc);
    const double t_near = (b - root) / dd;
    const double t = t_near > kNearDepth ? t_near : (b + root) / dd;
    if (t <= kNearDepth || t >= best.depth) continue;
    // n.l = sqrt(disc) / (r |d|) at both intersections.
    offer(t, shade(std::min(1.0, root / (s.radius * std::sqrt(dd)))), s.id);
  }

  for (const CylinderInView &c : cylinders_) {
    if (!c.box.contains(i, j)) continue;
    // Side: |t d_perp - p_perp|^2 = r^2 with d_perp = d - (d.a) a:
    // A t^2 - 2 B t + C = 0, A = |d|^2 - (d.a)^2, B = d.p_perp.
    const double da = rayDot(x, y, c.a);
    const double A = dd - da * da;
    const double B = rayDot(x, y, c.p_perp);
    const double disc = B * B - A * c.C;
    // A ray that misses the infinite cylinder misses its end discs too.
    if (disc < 0) continue;
    const double inv_norm_d = 1 / std::sqrt(dd);
    if (A > 1e-12) {
      const double root = std::sqrt(disc);
      const double grey = shade(std::min(1.0, root * inv_norm_d / c.radius));
      const double inv_A = 1 / A;
      const double t_out = (B - root) * inv_A, t_in = (B + root) * inv_A;
      if (std::fabs(t_out * da - c.pa) <= c.half_length) offer(t_out, grey, c.id + kOuterSide);
      if (std::fabs(t_in * da - c.pa) <= c.half_length) offer(t_in, grey, c.id + kInnerSide);
    }
    if (c.closed && std::fabs(da) > 1e-12) {
      const double grey = shade(std::fabs(da) * inv_norm_d);
      const double inv_da = 1 / da;
      for (int sign : {1, -1}) {
        const double t = (c.pa + sign * c.half_length) * inv_da;
        if (t <= kNearDepth || t >= best.depth) continue;
        if (A * t * t - 2 * B * t + c.C <= 0) offer(t, grey, c.id + (sign > 0 ? kTopDisc : kBottomDisc));
      }
    }
  }

  for (const SquareInView &s : squares_) {
    if (!s.box.contains(i, j)) continue;
    const double dn = rayDot(x, y, s.n);
    if (std::fabs(dn) < 1e-12) continue;
    const double t = s.nc / dn;
    if (t <= kNearDepth || t >= best.depth) continue;
    if (std::fabs(t * rayDot(x, y, s.e1) - s.c1) <= s.half_side &&
        std::fabs(t * rayDot(x, y, s.e2) - s.c2) <= s.half_side)
      offer(t, kSquareGrey, s.id);
  }
  return best;
}

void Renderer::castPixelCentres() {
  const PixelBox &b = union_box_;
  const double px = cam_.get_px(), py = cam_.get_py(), u0 = cam_.get_u0(), v0 = cam_.get_v0();
  for (int i = b.imin; i <= b.imax; ++i) {
    const double y = (i - v0) / py;
    for (int j = b.jmin; j <= b.jmax; ++j) {
      const Sample s = castRay((j - u0) / px, y, i, j);
      if (s.id < 0) continue;
      const std::size_t k = std::size_t(i) * width_ + j;
      frame_[k] = float(s.grey);
      ids_[k] = s.id;
    }
  }
}

/// A straight edge through a pixel square separates its corners: a pixel whose
/// four corners see the surface its centre sees is not crossed by a silhouette
/// (up to edges curved on the scale of a pixel).
bool Renderer::cornersDisagree(int i, int j, int centre_id) const {
  const double px = cam_.get_px(), py = cam_.get_py(), u0 = cam_.get_u0(), v0 = cam_.get_v0();
  for (double di : {-0.5, 0.5})
    for (double dj : {-0.5, 0.5})
      if (castRay((j + dj - u0) / px, (i + di - v0) / py, i, j).id != centre_id) return true;
  return false;
}

/// Pixels whose 3x3 neighbourhood of centres sees more than one surface may be
/// crossed by a silhouette (a straight edge through a pixel square always
/// separates its 8 neighbours' centres): their grey level is the mean over
/// subsamples of the pixel square (box filter).
void Renderer::supersampleSilhouettes() {
  const PixelBox &b = union_box_;
  if (b.jmin > b.jmax || b.imin > b.imax) return;
  const int W = int(width_), H = int(height_);
  const double px = cam_.get_px(), py = cam_.get_py(), u0 = cam_.get_u0(), v0 = cam_.get_v0();
  const double inv_count = 1.0 / subpixel_offsets_.size();
  for (int i = std::max(0, b.imin - 1); i <= std::min(H - 1, b.imax + 1); ++i) {
    for (int j = std::max(0, b.jmin - 1); j <= std::min(W - 1, b.jmax + 1); ++j) {
      const std::size_t k = std::size_t(i) * width_ + j;
      const int id = ids_[k];
      bool uniform = true;
      for (int di = -1; di <= 1 && uniform; ++di) {
        const int ii = i + di;
        if (ii < 0 || ii >= H) continue;
        for (int dj = -1; dj <= 1; ++dj) {
          const int jj = j + dj;
          if (jj >= 0 && jj < W && ids_[std::size_t(ii) * width_ + jj] != id) {
            uniform = false;
            break;
          }
        }
      }
      if (uniform || !cornersDisagree(i, j, id)) continue;
      double sum = 0;
      for (const auto &o : subpixel_offsets_) {
        const Sample s = castRay((j + o[0] - u0) / px, (i + o[1] - v0) / py, i, j);
        sum += s.id < 0 ? background_[k] : s.grey;
      }
      frame_[k] = float(sum * inv_count);
    }
  }
}

void Renderer::applyLightGradient() {
  if (settings_.light_gradient == 0.0) return;
  const double step = width_ > 1 ? settings_.light_gradient / (width_ - 1) : 0.0;
  for (unsigned i = 0; i < height_; ++i) {
    float *row = &frame_[std::size_t(i) * width_];
    for (unsigned j = 0; j < width_; ++j) row[j] += float(step * j);
  }
}

/// Separable Gaussian blur, borders replicated.
void Renderer::applyBlur() {
  if (settings_.blur_sigma <= 0.0) return;
  const std::vector<float> kernel = gaussianKernel(settings_.blur_sigma);
  const int radius = int(kernel.size() / 2), W = int(width_), H = int(height_);
  std::vector<float> line(std::size_t(W + 2 * radius));  // one row with replicated borders
  for (int i = 0; i < H; ++i) {
    const float *in = &frame_[std::size_t(i) * W];
    std::fill(line.begin(), line.begin() + radius, in[0]);
    std::copy(in, in + W, line.begin() + radius);
    std::fill(line.begin() + radius + W, line.end(), in[W - 1]);
    float *out = &scratch_[std::size_t(i) * W];
    for (int j = 0; j < W; ++j) out[j] = 0;
    for (int k = 0; k <= 2 * radius; ++k) {
      const float w = kernel[k];
      const float *shifted = &line[k];
      for (int j = 0; j < W; ++j) out[j] += w * shifted[j];
    }
  }
  for (int i = 0; i < H; ++i) {
    float *out = &frame_[std::size_t(i) * W];
    for (int j = 0; j < W; ++j) out[j] = 0;
    for (int k = -radius; k <= radius; ++k) {
      const float w = kernel[k + radius];
      const float *in = &scratch_[std::size_t(std::clamp(i + k, 0, H - 1)) * W];
      for (int j = 0; j < W; ++j) out[j] += w * in[j];
    }
  }
}

/// Gaussian noise: a frame needs width × height values, so they come from a
/// quantile table, five per 64-bit draw of the renderer's mt19937_64.
namespace {

/// Φ⁻¹((k + ½)/n) for k = 0 … n−1: drawing a level uniformly gives a
/// Gaussian sample quantised to 1/n in probability, far finer than the grey
/// levels the image is rounded to, at the cost of a table lookup.
std::vector<float> gaussianQuantiles(int n) {
  std::vector<float> table(n);
  for (int k = 0; k < n; ++k) {
    const double p = (k + 0.5) / n;
    double x = 0;
    for (int it = 0; it < 50; ++it) {  // Newton on Φ(x) = p
      const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
      const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
      const double step = (cdf - p) / pdf;
      x -= step;
      if (std::fabs(step) < 1e-12) break;
    }
    table[k] = float(x);
  }
  return table;
}

constexpr int kQuantileBits = 12;

}  // namespace

void Renderer::applyNoise() {
  if (settings_.noise_sigma <= 0.0) return;
  if (gaussian_quantiles_.empty()) gaussian_quantiles_ = gaussianQuantiles(1 << kQuantileBits);
  const float sigma = float(settings_.noise_sigma);
  constexpr std::uint64_t kMask = (1u << kQuantileBits) - 1;
  constexpr int kPerDraw = 64 / kQuantileBits;  // five 12-bit levels per 64-bit draw
  const std::size_t n = frame_.size();
  for (std::size_t k = 0; k < n;) {
    std::uint64_t bits = noise_engine_();
    for (int d = 0; d < kPerDraw && k < n; ++d, bits >>= kQuantileBits)
      frame_[k++] += sigma * gaussian_quantiles_[bits & kMask];
  }
}

void Renderer::writeImage(vpImage<unsigned char> &I) const {
  if (I.getWidth() != width_ || I.getHeight() != height_) I.resize(height_, width_);
  unsigned char *out = I.bitmap;
  for (std::size_t k = 0; k < frame_.size(); ++k)
    out[k] = static_cast<unsigned char>(std::clamp(frame_[k], 0.f, 255.f) + 0.5f);  // rounds: value >= 0
}

}  // namespace primservo
