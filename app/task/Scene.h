#pragma once
// The scene of a task file: the geometrical primitives the camera looks at,
// expressed in the object frame (metres). Immutable once loaded.

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace primservo {

using Vec3 = std::array<double, 3>;
using PixelPoint = std::array<double, 2>;  // (u, v) in pixels

/// How a primitive known only in the image is found in the first frame (`run`).
/// Empty points means automatic detection.
/// How a tracker starts in `run`: from points on the primitive, or detected
/// automatically, optionally near some pixels or inside a region of interest.
struct ImageInit {
  std::vector<PixelPoint> points;
  std::vector<PixelPoint> near;              ///< auto: the primitive passes near these pixels
  std::optional<std::array<double, 4>> roi;  ///< auto: u0, v0, u1, v1 — the primitive's centre is inside
  bool automatic() const { return points.empty(); }
};

/// Finite cylinder: axis through `point` along unit `axis`, segment of `length`
/// centred on `point`; `closed` draws the two end discs.
struct CylinderPrimitive {
  Vec3 axis{0, 1, 0};
  Vec3 point{0, 0, 0};
  double radius = 0.04;
  double length = 0.8;
  bool closed = true;
  std::optional<ImageInit> init;
};

struct SpherePrimitive {
  Vec3 center{0, 0, 0};
  double radius = 0.02;
  std::optional<ImageInit> init;
};

/// Planar square of side `side`, centred at `center`, with unit `normal`.
/// Its in-plane edge directions are fixed by `squareEdgeFrame()` (Scene.cpp)
/// so the renderer and the feature builder agree on where the edges are.
struct SquarePrimitive {
  Vec3 center{0, 0, 0};
  Vec3 normal{0, 0, 1};
  double side = 0.1;
  std::optional<ImageInit> init;  ///< run: its four corners in the first frame, in either order around it
};

/// Infinite 3D line, or a line known only in the image when `geometry` is
/// false. simulate draws it as the straight edge of a half-plane: the plane
/// through the line that holds `half_plane`, on the side `half_plane` points
/// to (a unit vector orthogonal to `direction`; the task file's `half_plane`,
/// else the one facing the desired camera, see defaultHalfPlane()).
struct LinePrimitive {
  Vec3 point{0, 0, 0};
  Vec3 direction{1, 0, 0};
  bool geometry = true;
  std::optional<Vec3> half_plane;
  std::optional<ImageInit> init;
};

/// A point (paper eq. 4); simulate draws it as a dark disc of `radius`
/// facing the camera, tracked as a dot (vpDot2).
struct PointPrimitive {
  Vec3 position{0, 0, 0};
  double radius = 0.01;
  std::optional<ImageInit> init;  ///< run: the dot's centre in the first frame, [[u, v]]
};

/// An ellipse known only in the image (`run`): a circle or a blob's contour.
struct EllipsePrimitive {
  std::optional<ImageInit> init;
};

using Primitive = std::variant<CylinderPrimitive, SpherePrimitive, SquarePrimitive, LinePrimitive,
                               PointPrimitive, EllipsePrimitive>;

/// Type name as written in the task file ("cylinder", "sphere", ...).
std::string primitiveTypeName(const Primitive &primitive);

/// Two orthonormal in-plane directions (e1, e2) of a square, with e1 x e2 = normal.
/// The square's corners are center ± side/2 e1 ± side/2 e2.
std::array<Vec3, 2> squareEdgeFrame(const SquarePrimitive &square);

/// The side s of a line's half-plane that makes the half-plane face a camera
/// at `camera_in_object`: s is a unit vector orthogonal to the line's
/// direction d, and the plane's normal d × s points from the line to the camera.
Vec3 defaultHalfPlane(const LinePrimitive &line, const Vec3 &camera_in_object);

/// The four corners of a square in the object frame, counter-clockwise about the normal.
std::array<Vec3, 4> squareCorners(const SquarePrimitive &square);

}  // namespace primservo
