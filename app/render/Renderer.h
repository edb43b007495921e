#pragma once
// Renders the scene of a task from a camera pose into a grey-level image:
// shaded primitives with anti-aliased silhouettes, optional blur and noise.
//
// What is drawn: cylinders (side, and end discs when `closed`), spheres,
// squares, and lines as the straight edge of a half-plane (the plane through
// the line on the side of `LinePrimitive::half_plane`, flat and uniform like a
// square). Points and ellipses are not drawn.
//
// Image model: a pinhole camera without distortion, u = u0 + px x,
// v = v0 + py y with (x, y) = (X/Z, Y/Z); pixel (i, j) is the square
// [j-0.5, j+0.5] x [i-0.5, i+0.5] centred on (u = j, v = i). A pixel's grey
// level is the box-filtered (area-averaged) scene over that square, so across
// a silhouette the grey level is linear in the covered area. Features smaller
// than a pixel that fall between pixel centres may be missed.
//
// Shading: a point light at the camera centre (a headlight), grey =
// kAmbient + kDiffuse (n.l)^2. Squaring the Lambert term makes the grey level
// approach the ambient level linearly (not as a square root) at the limbs,
// where n.l -> 0, so silhouettes are clean steps for the edge trackers.
// Squares are flat and uniform (kSquareGrey).
//
// How (RendererRows.cpp): each row only visits the span of pixels its
// primitives can touch, computed from their projection (the two limb lines of
// a cylinder, the contour conic of a sphere, the projected square); pixel
// centres are shaded in closed form along the ray; a pixel a silhouette
// crosses gets its exact area coverage from the edge line(s), and only the
// rare pixels with more than one edge (an end disc, an occlusion) are
// supersampled. Noise and the conversion to 8 bits are one pass.

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

#include "GaussianNoise.h"
#include "PixelCoverage.h"
#include "Scene.h"

namespace primservo {

struct RenderSettings {
  double noise_sigma = 0.0;   ///< Gaussian noise, grey levels
  double blur_sigma = 0.0;    ///< Gaussian blur, pixels (0: none)
  unsigned seed = 1;          ///< noise seed: same seed, same frames
  double background = 60.0;   ///< background grey level
  bool textured_background = false;  ///< adds smooth noise of at most +-15 grey levels
  double light_gradient = 0.0;  ///< grey levels added from left to right edge of the image
  double feature_noise = 0.0;   ///< simulate --geometric: Gaussian noise on every feature of s (its own unit)
};

class Renderer {
 public:
  static constexpr double kAmbient = 140.0;     ///< grey at the limbs of cylinders and spheres
  static constexpr double kDiffuse = 80.0;      ///< added where the surface faces the camera
  static constexpr double kSquareGrey = 200.0;  ///< uniform grey of squares and of lines' half-planes
  static constexpr double kDotGrey = 20.0;      ///< grey of the points' discs

  Renderer(std::vector<Primitive> scene, const vpCameraParameters &cam, unsigned width,
           unsigned height, const RenderSettings &settings);

  /// Renders the next frame seen from cMo (object frame to camera frame).
  /// Frames rendered in the same order with the same seed are identical.
  void render(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I);

  unsigned width() const { return width_; }
  unsigned height() const { return height_; }

  /// Pixels of the last frame whose coverage came from supersampling rather
  /// than from the edge lines in closed form (for tests and the bench).
  std::size_t supersampledPixels() const { return supersampled_; }

 private:
  /// Pixel rectangle (inclusive) outside which a primitive cannot be seen.
  struct PixelBox {
    int jmin = 0, jmax = -1, imin = 0, imax = -1;
  };
  /// Columns [lo, hi] of one row that a primitive can touch (empty: lo > hi).
  struct Span {
    int lo = 0, hi = -1;
    bool contains(int j) const { return j >= lo && j <= hi; }
  };
  /// Cylinder in the camera frame, with the ray-independent terms of its quadric.
  struct CylinderInView {
    Vec3 a;      ///< unit axis
    Vec3 p_perp; ///< centre minus its component along the axis
    double pa;   ///< centre . axis
    double C;    ///< |p_perp|^2 - r^2
    double radius, half_length;
    bool closed;
    int id;
    PixelBox box;
    bool has_limbs = false;     ///< camera outside the cylinder: the limbs are two lines
    std::array<HalfPlane, 2> limbs;  ///< the side of each limb line the cylinder is on
  };
  struct SphereInView {
    Vec3 c;
    double C;  ///< |c|^2 - r^2
    double radius;
    int id;
    PixelBox box;
    bool has_contour = false;  ///< in front of the camera and large enough for a straight edge per pixel
  };
  struct SquareInView {
    Vec3 n, e1, e2;  ///< unit normal and edge directions
    double nc, c1, c2;  ///< n.centre, e1.centre, e2.centre
    double half_side;
    int id;
    PixelBox box;
    bool has_outline = false;  ///< all corners in front: a convex quadrilateral
    std::array<HalfPlane, 4> edges;
  };
  /// A line's half-plane in the camera frame: the points q of the plane
  /// n.q = nc with s.q >= cs. Its image is the intersection of two image
  /// half-planes: the side of the line's image, and the side of the plane's
  /// vanishing line where the plane is in front of the camera.
  struct HalfPlaneInView {
    Vec3 n, s;       ///< unit normal of the plane, unit in-plane direction away from the line
    double nc, cs;   ///< n.p and s.p for a point p of the line
    int id;
    PixelBox box;
    bool has_outline = false;  ///< the camera is off the plane: `edges` bound its image
    std::array<HalfPlane, 2> edges;
  };
  /// What the ray through one image point sees: grey level and surface id
  /// (primitive index * 4 + part, or -1 for the background).
  struct Sample {
    double grey = 0.0;
    double depth = 0.0;
    int id = -1;
  };

  void prepareFrame(const vpHomogeneousMatrix &cMo);
  void prepareHalfPlane(const LinePrimitive &line, const vpHomogeneousMatrix &cMo, int id);
  /// Cylinders, spheres, squares and half-planes of the frame (the spans' stride).
  std::size_t primitivesInView() const {
    return cylinders_.size() + spheres_.size() + squares_.size() + half_planes_.size();
  }
  PixelBox projectedBox(const std::vector<Vec3> &corners_in_camera) const;
  void computeSpans();
  Span sphereSpan(const SphereInView &s, int i) const;
  /// Nearest surface along the ray through normalised (x, y); `spans` are
  /// the primitives' spans of the row, j the column, for the culling.
  Sample castRay(double x, double y, const Span *spans, int j) const;
  Sample castPixel(double u, double v, const Span *spans, int j) const;
  void castPixelCentres(bool background_everywhere);
  void resolveSilhouettes();
  /// Draws the scene's points as dark discs (RendererDots.cpp).
  void paintDots(const vpHomogeneousMatrix &cMo);
  /// Grey level of a silhouette pixel from the edge lines in closed form;
  /// false when the pixel needs supersampling.
  bool exactCoverage(int i, int j, int id, const std::array<Sample, 4> &corners, float &grey) const;
  float supersample(int i, int j) const;
  int idAt(int i, int j) const;
  float backgroundAt(std::size_t k) const;
  void writeImage(vpImage<unsigned char> &I);
  void buildBackground();

  std::vector<Primitive> scene_;
  vpCameraParameters cam_;
  unsigned width_, height_;
  RenderSettings settings_;
  bool plain_;  ///< flat background, no gradient, no blur: the pixels off the spans are the background level
  GaussianNoise noise_;
  std::array<float, GaussianNoise::kLevels> noise_grey_;       ///< σ Φ⁻¹ + ½ (the ½ rounds)
  std::array<std::uint8_t, GaussianNoise::kLevels> noisy_background_;  ///< the plain background plus each level

  // Per-frame data: the scene in the camera frame, and each row's spans
  // (cylinders, then spheres, then squares, then half-planes).
  std::vector<CylinderInView> cylinders_;
  std::vector<SphereInView> spheres_;
  std::vector<SquareInView> squares_;
  std::vector<HalfPlaneInView> half_planes_;
  std::vector<Span> spans_;      ///< height × primitives
  std::vector<Span> row_span_;   ///< union of each row's spans
  std::size_t supersampled_ = 0;

  // Buffers, allocated once (width * height, row-major).
  std::vector<float> background_;  ///< plain or textured background, without the gradient
  std::vector<float> frame_;       ///< grey levels being built (valid on the row spans when plain_)
  std::vector<float> scratch_;     ///< blur's intermediate pass
  std::vector<int> ids_;           ///< surface id at each pixel centre (valid on the row spans)
  std::vector<std::uint16_t> levels_;  ///< one row of noise levels
  std::vector<std::array<double, 2>> subpixel_offsets_;  ///< supersampling pattern, pixels
};

}  // namespace primservo
