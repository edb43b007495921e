#pragma once
/*!
  \file SphereFeature.h
  \brief The sphere feature s = (Xc, Yc, mu) of paper section 4.2, with its exact interaction matrix.

  (Xc, Yc) is the centre of the sphere's image ellipse and
  mu = (mu20 + mu02)/2 its mean second-order moment in the paper's
  normalisation: for a sphere of radius r centred at distance zd on the optical
  axis the image is a circle of radius R, R^2 = r^2/(zd^2 - r^2) = mu_d.
  ViSP's ellipse moments are n_ij = mu_ij/area, a quarter of the paper's
  (a circle of radius R has n20 = n02 = R^2/4), so mu = 2 (n20 + n02).

  The interaction matrix is exact at any pose, not only the paper's eq. (22)
  at s_d: the rows of vpFeatureEllipse (x, y, n20, n11, n02) with the depth of
  the sphere's polar plane, 1/Z = A x + B y + C with
  (A, B, C) = (X0, Y0, Z0)/(X0^2 + Y0^2 + Z0^2 - r^2), combined as
  L_Xc = L_x, L_Yc = L_y, L_mu = 2 (L_n20 + L_n02). The full ellipse is kept
  for that.
*/

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColor.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpSphere.h>
#include <visp3/me/vpMeEllipse.h>
#include <visp3/visual_features/vpBasicFeature.h>

namespace primservo
{

class SphereFeature : public vpBasicFeature
{
public:
  SphereFeature();
  virtual ~SphereFeature() {}

  /*! From a vpSphere whose cP and p are up to date (changeFrame() and projection() called); sets the depth too. */
  void buildFrom(const vpSphere &sphere);

  /*!
    From a tracked ellipse. vpMeEllipse::getCenter() and get_nij() are in
    pixels; converted with the camera: x = (u - u0)/px, y = (v - v0)/py,
    n20/px^2, n11/(px py), n02/py^2. The depth (A, B, C) is NOT known from the
    image: set it with setABC() or setSphereDepth() (see SphereReconstruction.h).
  */
  void buildFrom(const vpCameraParameters &cam, const vpMeEllipse &ellipse);

  /*! Full ellipse (normalised coordinates, ViSP's n_ij = mu_ij/area) and depth plane 1/Z = A x + B y + C. */
  void buildFrom(double xc, double yc, double n20, double n11, double n02, double A, double B, double C);

  /*!
    From (Xc, Yc, mu) only, taking the ellipse as the circle n20 = n02 = mu/4,
    n11 = 0. The image of a sphere is a circle only when it is centred
    (Xc = Yc = 0), e.g. the desired value s_d = (0, 0, mu_d): the interaction
    matrix is exact there, approximate elsewhere.
  */
  void buildFrom(double xc, double yc, double mu, double A, double B, double C);

  /*! Depth plane 1/Z = A x + B y + C of the sphere's limb (its polar plane). */
  void setABC(double A, double B, double C);

  /*! Depth plane from the sphere centre (X0, Y0, Z0) in the camera frame and its radius r. */
  void setSphereDepth(double X0, double Y0, double Z0, double r);

  double getXc() const { return s[0]; }
  double getYc() const { return s[1]; }
  double getMu() const { return s[2]; }
  double get_n20() const { return m_n20; }
  double get_n11() const { return m_n11; }
  double get_n02() const { return m_n02; }
  double getA() const { return m_A; }
  double getB() const { return m_B; }
  double getC() const { return m_C; }

  /*!
    Exact interaction matrix, rows selected among selectXc(), selectYc(), selectMu() (dim: selected x 6).
    \throw vpFeatureException::badInitializationError when the depth was never set.
  */
  vpMatrix interaction(unsigned int select = FEATURE_ALL) override;

  /*! s - s_star on the selected rows. */
  vpColVector error(const vpBasicFeature &s_star, unsigned int select = FEATURE_ALL) override;

  void print(unsigned int select = FEATURE_ALL) const override;

  /*! Draws the image ellipse (the circle at s_d). */
  void display(const vpCameraParameters &cam, const vpImage<unsigned char> &I, const vpColor &color = vpColor::green,
               unsigned int thickness = 1) const override;
  void display(const vpCameraParameters &cam, const vpImage<vpRGBa> &I, const vpColor &color = vpColor::green,
               unsigned int thickness = 1) const override;

  /*! A new, default-initialised feature of the same type (what vpServo expects). */
  SphereFeature *duplicate() const override;

  void init() override;

  static unsigned int selectXc();
  static unsigned int selectYc();
  static unsigned int selectMu();

private:
  void setEllipse(double xc, double yc, double n20, double n11, double n02);

  double m_n20, m_n11, m_n02;
  double m_A, m_B, m_C;
};

} // namespace primservo
