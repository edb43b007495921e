#include "visp_ext/Linkage.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace primservo {
namespace {

constexpr double kAligned = 0.9999;  // |cos| above which a direction is "along x"
constexpr double kTiny = 1e-9;

/// Orthonormal bases of the kernel and of the row space of A (any shape),
/// as columns. A is padded with zero rows so that ViSP's SVD sees rows ≥ cols.
void kernelAndRowSpace(const vpMatrix &A, double threshold, vpMatrix &kernel, vpMatrix &row_space,
                       unsigned int &rank) {
  vpMatrix padded(std::max(A.getRows(), A.getCols()), A.getCols(), 0.0);
  for (unsigned int i = 0; i < A.getRows(); ++i)
    for (unsigned int j = 0; j < A.getCols(); ++j) padded[i][j] = A[i][j];
  vpMatrix Ap, imA, imAt, kerAt;
  vpColVector sv;
  rank = padded.pseudoInverse(Ap, sv, threshold, imA, imAt, kerAt);
  kernel = rank < A.getCols() ? kerAt.t() : vpMatrix(A.getCols(), 0);
  row_space = imAt;
  if (row_space.getCols() != rank) row_space = vpMatrix(A.getCols(), 0);
}

vpColVector block3(const vpColVector &twist, unsigned int offset) {
  vpColVector x(3);
  for (unsigned int i = 0; i < 3; ++i) x[i] = twist[offset + i];
  return x;
}

/// Turns an orthonormal basis Q (3 × m) of a subspace into another basis of the
/// same subspace whose vectors are as close as possible to camera axes (greedy
/// Gram–Schmidt over x, y, z), so that kernels read like the paper's columns.
std::vector<vpColVector> axisAlignedBasis(const vpMatrix &Q) {
  std::vector<vpColVector> basis;
  const vpMatrix P = Q * Q.t();
  for (unsigned int step = 0; step < Q.getCols(); ++step) {
    vpColVector best;
    double best_norm = -1;
    for (unsigned int axis = 0; axis < 3; ++axis) {
      vpColVector r = P.getCol(axis);
      for (const auto &b : basis) r -= vpColVector::dotProd(b, r) * b;
      const double n = r.frobeniusNorm();
      if (n > best_norm + 1e-9) {
        best_norm = n;
        best = r / n;
      }
    }
    basis.push_back(best);
  }
  return basis;
}

/// True when the largest component of a 3-vector (in magnitude) is negative:
/// such directions are flipped so that "along y" means +y.
bool dominantIsNegative(const vpColVector &v) {
  unsigned int arg = 0;
  for (unsigned int i = 1; i < 3; ++i)
    if (std::fabs(v[i]) > std::fabs(v[arg]) + 1e-12) arg = i;
  return v[arg] < 0;
}

std::string formatDirection(const vpColVector &d) {
  const char *names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    if (std::fabs(d[i]) > kAligned) return names[i];
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", d[0], d[1], d[2]);
  return text;
}

std::string formatPoint(const vpColVector &p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f) m", std::fabs(p[0]) < 5e-4 ? 0.0 : p[0],
                std::fabs(p[1]) < 5e-4 ? 0.0 : p[1], std::fabs(p[2]) < 5e-4 ? 0.0 : p[2]);
  return text;
}

FreeMotion translationMotion(const vpColVector &direction) {
  FreeMotion m;
  m.kind = FreeMotion::Kind::Translation;
  m.direction = direction;
  for (unsigned int i = 0; i < 3; ++i) m.twist[i] = direction[i];
  m.description = "translation along " + formatDirection(direction);
  return m;
}

/// A rotation or screw from a twist with ω ≠ 0: axis ω/|ω| through the point
/// p = ω × v / |ω|² nearest the optical centre, pitch ω·v / |ω|².
FreeMotion rotationMotion(vpColVector twist) {
  twist /= twist.frobeniusNorm();
  if (dominantIsNegative(block3(twist, 3))) twist = -twist;
  const vpColVector w = block3(twist, 3);
  const vpColVector v = block3(twist, 0);
  const double w2 = w.sumSquare();
  FreeMotion m;
  m.twist = twist;
  m.direction = w / std::sqrt(w2);
  m.point = vpColVector::crossProd(w, v) / w2;
  m.pitch = vpColVector::dotProd(w, v) / w2;
  m.kind = std::fabs(m.pitch) > 1e-7 ? FreeMotion::Kind::Screw : FreeMotion::Kind::Rotation;
  return m;
}

void describeRotation(FreeMotion &m) {
  m.description = (m.kind == FreeMotion::Kind::Screw ? "screw about " : "rotation about ") +
                  formatDirection(m.direction) + " through " + formatPoint(m.point);
  if (m.kind == FreeMotion::Kind::Screw) {
    char text[48];
    std::snprintf(text, sizeof text, ", pitch %.4f m/rad", m.pitch);
    m.description += text;
  }
}

/// The point common to every rotation axis, if there is one (least squares on
/// v_i = c × ω_i); returns false when the axes do not meet.
bool commonPoint(const std::vector<FreeMotion> &rotations, vpColVector &c) {
  if (rotations.size() < 2) return false;
  vpMatrix A(3 * rotations.size(), 3);
  vpColVector b(3 * rotations.size());
  for (size_t k = 0; k < rotations.size(); ++k) {
    const vpColVector v = block3(rotations[k].twist, 0), w = block3(rotations[k].twist, 3);
    // c × w = −[w]× c
    const double Wx[3][3] = {{0, w[2], -w[1]}, {-w[2], 0, w[0]}, {w[1], -w[0], 0}};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) A[3 * k + i][j] = Wx[i][j];
      b[3 * k + i] = v[i];
    }
  }
  c = A.pseudoInverse(1e-9) * b;
  return (A * c - b).frobeniusNorm() < 1e-7;
}

bool parallel(const vpColVector &a, const vpColVector &b) {
  return std::fabs(vpColVector::dotProd(a, b)) > kAligned;
}

std::string linkageName(const std::vector<FreeMotion> &translations,
                        const std::vector<FreeMotion> &rotations, bool rotations_meet) {
  const size_t nt = translations.size(), nr = rotations.size(), d = nt + nr;
  const bool any_screw = [&] {
    for (const auto &r : rotations)
      if (r.kind == FreeMotion::Kind::Screw) return true;
    return false;
  }();
  if (d == 0) return "rigid";
  if (d == 1) {
    if (nt == 1) return "prismatic";
    return any_screw ? "helical" : "revolute";
  }
  if (d == 2 && nt == 1 && !any_screw && parallel(translations[0].direction, rotations[0].direction))
    return "cylindrical";
  if (d == 2 && nt == 2) return "planar translation";
  if (d == 2 && nt == 0 && rotations_meet) return "universal";
  if (d == 3 && nt == 0 && rotations_meet) return "ball-and-socket";
  if (d == 3 && nt == 3) return "translation";
  if (d == 3 && nt == 2 && !any_screw) {
    const vpColVector normal =
        vpColVector::crossProd(translations[0].direction, translations[1].direction);
    if (parallel(normal, rotations[0].direction)) return "planar";
  }
  // Free rotations about a point that may slide along a line: a ball in a cylinder.
  if (d == 4 && nt == 1 && nr == 3 && rotations_meet) return "linear annular";
  if (d == 4 && nt == 2 && nr == 2) return "linear rectilinear";
  if (d == 5) return "point contact";
  if (d == 6) return "free";
  char text[96];
  std::snprintf(text, sizeof text, "%zu-d.o.f. (%zu translations, %zu rotations)", d, nt, nr);
  return text;
}

}  // namespace

vpMatrix LinkageAnalysis::kernel() const {
  vpMatrix K(6, static_cast<unsigned int>(free_motions.size()));
  for (unsigned int j = 0; j < free_motions.size(); ++j)
    for (unsigned int i = 0; i < 6; ++i) K[i][j] = free_motions[j].twist[i];
  return K;
}

LinkageAnalysis analyseLinkage(const vpMatrix &L, double relative_threshold) {
  for (unsigned int i = 0; i < L.getRows(); ++i)
    for (unsigned int j = 0; j < L.getCols(); ++j)
      if (!std::isfinite(L[i][j]))
        throw std::invalid_argument("the interaction matrix is not finite (a primitive seen edge-on or through the optical centre?)");
  LinkageAnalysis result;
  vpMatrix K, row_space;
  kernelAndRowSpace(L, relative_threshold, K, row_space, result.rank);
  const unsigned int d = K.getCols();
  if (d == 0) {
    result.name = "rigid";
    return result;
  }

  // Split Ker L into pure translations (ω = 0) and the rest (eq. 17, 23 layout).
  vpMatrix Omega(3, d);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < d; ++j) Omega[i][j] = K[3 + i][j];
  vpMatrix N_translation, N_rotation;
  unsigned int omega_rank = 0;
  kernelAndRowSpace(Omega, 1e-9, N_translation, N_rotation, omega_rank);

  std::vector<FreeMotion> translations, rotations;
  if (N_translation.getCols() > 0) {
    const vpMatrix T = K * N_translation;  // 6 × nt, ω rows are zero
    vpMatrix Tv(3, T.getCols());
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < T.getCols(); ++j) Tv[i][j] = T[i][j];
    for (const auto &direction : axisAlignedBasis(Tv))
      translations.push_back(translationMotion(dominantIsNegative(direction) ? -direction : direction));
  }
  if (N_rotation.getCols() > 0) {
    const vpMatrix R = K * N_rotation;  // 6 × nr, orthogonal to the translations
    vpMatrix Omega_R(3, R.getCols());
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < R.getCols(); ++j) Omega_R[i][j] = R[3 + i][j];
    // An orthonormal basis of the ω's the kernel allows, then the twist of each.
    vpMatrix Q, unused;
    unsigned int r = 0;
    kernelAndRowSpace(Omega_R.t(), 1e-9, unused, Q, r);
    const vpMatrix Omega_R_pinv = Omega_R.pseudoInverse(1e-9);
    for (const auto &w : axisAlignedBasis(Q)) rotations.push_back(rotationMotion(R * (Omega_R_pinv * w)));
  }

  vpColVector meeting_point(3, 0.0);
  const bool rotations_meet = commonPoint(rotations, meeting_point);
  for (auto &rotation : rotations) {
    if (rotations_meet && rotation.kind == FreeMotion::Kind::Rotation) rotation.point = meeting_point;
    describeRotation(rotation);
  }
  result.name = linkageName(translations, rotations, rotations_meet);
  if (result.name == "cylindrical") result.paper_name = "prismatic/revolute";
  for (auto *motions : {&translations, &rotations})
    for (auto &m : *motions)
      for (unsigned int i = 0; i < 6; ++i)
        if (std::fabs(m.twist[i]) < 1e-12) m.twist[i] = 0.0;  // round-off, not motion
  result.free_motions = translations;
  result.free_motions.insert(result.free_motions.end(), rotations.begin(), rotations.end());
  return result;
}

}  // namespace primservo
