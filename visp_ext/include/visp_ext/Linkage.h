#pragma once
/*!
  \file Linkage.h
  Virtual linkage analysis (paper eq. 8, 17, 23): the camera motions that leave
  the features unchanged at s = s_d are Ker L. Their number and their kind
  (translations, rotations about axes through given points, screws) name the
  linkage, after the theory of mechanisms: rigid, cylindrical (the paper's
  "prismatic/revolute"), ball-and-socket, ...
*/

#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

namespace primservo {

/// One free motion of the camera: a unit twist (v, ω) in the camera frame.
struct FreeMotion {
  enum class Kind { Translation, Rotation, Screw };
  Kind kind = Kind::Translation;
  vpColVector twist = vpColVector(6, 0.0);  ///< unit vector (vx, vy, vz, wx, wy, wz)
  vpColVector direction = vpColVector(3, 0.0);  ///< translation direction or rotation axis (unit)
  vpColVector point = vpColVector(3, 0.0);      ///< a point of the rotation axis (camera frame, m)
  double pitch = 0.0;                           ///< m/rad, screws only
  std::string description;                      ///< "translation along y", "rotation about ..."
};

struct LinkageAnalysis {
  unsigned int rank = 0;                 ///< rank of L
  std::vector<FreeMotion> free_motions;  ///< a basis of Ker L, translations first
  std::string name;                      ///< "rigid", "cylindrical", "ball-and-socket", ...
  /// The paper's words for the same linkage where they differ from `name`
  /// ("prismatic/revolute" for a cylindrical joint, §4.1), else empty.
  std::string paper_name;
  /// Ker L as a 6 × d matrix, one column per free motion (the paper's layout).
  vpMatrix kernel() const;
};

/// Analyses L (k × 6). Singular values below `relative_threshold` × σ_max count as zero.
LinkageAnalysis analyseLinkage(const vpMatrix &L, double relative_threshold = 1e-8);

}  // namespace primservo
