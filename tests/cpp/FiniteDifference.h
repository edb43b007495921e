#pragma once
// Numerical interaction matrices: central finite differences of a feature's own
// projection under small camera motions.
//
// Convention (ViSP's, as in vpSimulatorCamera): a camera moving with twist
// v = (V, omega) during dt goes to cMc' = vpExponentialMap::direct(v, dt), so the
// object seen from the new camera is c'Mo = cMc'^-1 cMo. With that sign the
// point feature's L is the paper's eq. (4).

#include <functional>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

namespace primservo_test
{

/*! Features from the geometry at pose cMo. */
using FeatureFunction = std::function<vpColVector(const vpHomogeneousMatrix &cMo)>;
/*! Rewrites s in the representation closest to s_ref (e.g. line (rho, theta) ambiguity); may be empty. */
using AlignFunction = std::function<void(vpColVector &s, const vpColVector &s_ref)>;

/*! The pose of the object seen from a camera that moved by the twist v (during 1 s) from cMo. */
inline vpHomogeneousMatrix moveCamera(const vpHomogeneousMatrix &cMo, const vpColVector &v)
{
  return vpExponentialMap::direct(v).inverse() * cMo;
}

/*!
  L_num (dim s x 6), column i = (s(+h e_i) - s(-h e_i)) / (2h), the perturbed
  features aligned to s(cMo) first when align is given.
*/
inline vpMatrix numericalInteraction(const FeatureFunction &features, const vpHomogeneousMatrix &cMo, double h,
                                     const AlignFunction &align = AlignFunction())
{
  const vpColVector s0 = features(cMo);
  vpMatrix L(s0.size(), 6);
  for (unsigned int i = 0; i < 6; i++) {
    vpColVector v(6, 0.0);
    v[i] = h;
    vpColVector s_plus = features(moveCamera(cMo, v));
    vpColVector s_minus = features(moveCamera(cMo, -v));
    if (align) {
      align(s_plus, s0);
      align(s_minus, s0);
    }
    for (unsigned int k = 0; k < s0.size(); k++) {
      L[k][i] = (s_plus[k] - s_minus[k]) / (2.0 * h);
    }
  }
  return L;
}

} // namespace primservo_test
