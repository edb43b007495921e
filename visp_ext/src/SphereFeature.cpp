#include <visp_ext/SphereFeature.h>

#include <iostream>

#include <visp3/core/vpFeatureDisplay.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/visual_features/vpFeatureEllipse.h>
#include <visp3/visual_features/vpFeatureException.h>

namespace primservo
{

namespace
{
// flags: 0..2 the three features, 3 the depth plane
const unsigned int kDepthFlag = 3;
} // namespace

SphereFeature::SphereFeature() : m_n20(0), m_n11(0), m_n02(0), m_A(0), m_B(0), m_C(0) { init(); }

void SphereFeature::init()
{
  dim_s = 3;
  nbParameters = 4;
  s.resize(dim_s);
  if (flags == NULL) {
    flags = new bool[nbParameters];
  }
  for (unsigned int i = 0; i < nbParameters; i++) {
    flags[i] = false;
  }
  m_n20 = m_n11 = m_n02 = 0.0;
  m_A = m_B = m_C = 0.0;
}

void SphereFeature::setEllipse(double xc, double yc, double n20, double n11, double n02)
{
  m_n20 = n20;
  m_n11 = n11;
  m_n02 = n02;
  s[0] = xc;
  s[1] = yc;
  s[2] = 2.0 * (n20 + n02); // paper's mu = (mu20 + mu02)/2 with mu_ij = 4 n_ij
  for (unsigned int i = 0; i < 3; i++) {
    flags[i] = true;
  }
}

void SphereFeature::setABC(double A, double B, double C)
{
  m_A = A;
  m_B = B;
  m_C = C;
  flags[kDepthFlag] = true;
}

void SphereFeature::setSphereDepth(double X0, double Y0, double Z0, double r)
{
  const double d = X0 * X0 + Y0 * Y0 + Z0 * Z0 - r * r;
  if (d <= 0.0) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "SphereFeature::setSphereDepth: the optical centre is inside the sphere");
  }
  setABC(X0 / d, Y0 / d, Z0 / d);
}

void SphereFeature::buildFrom(const vpSphere &sphere)
{
  setEllipse(sphere.get_x(), sphere.get_y(), sphere.get_n20(), sphere.get_n11(), sphere.get_n02());
  setSphereDepth(sphere.getX(), sphere.getY(), sphere.getZ(), sphere.getR());
}

void SphereFeature::buildFrom(const vpCameraParameters &cam, const vpMeEllipse &ellipse)
{
  double xc = 0.0, yc = 0.0;
  vpPixelMeterConversion::convertPoint(cam, ellipse.getCenter(), xc, yc);
  const vpColVector nij = ellipse.get_nij();
  const double px = cam.get_px(), py = cam.get_py();
  setEllipse(xc, yc, nij[0] / (px * px), nij[1] / (px * py), nij[2] / (py * py));
  flags[kDepthFlag] = false;  // the image alone does not give the depth: set it again
}

void SphereFeature::buildFrom(double xc, double yc, double n20, double n11, double n02, double A, double B, double C)
{
  setEllipse(xc, yc, n20, n11, n02);
  setABC(A, B, C);
}

void SphereFeature::buildFrom(double xc, double yc, double mu, double A, double B, double C)
{
  setEllipse(xc, yc, mu / 4.0, 0.0, mu / 4.0);
  setABC(A, B, C);
}

vpMatrix SphereFeature::interaction(unsigned int select)
{
  if (!flags[kDepthFlag]) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "SphereFeature::interaction: depth plane (A, B, C) not set; call setABC() or "
                             "setSphereDepth()");
  }
  vpFeatureEllipse ellipse;
  ellipse.buildFrom(s[0], s[1], m_n20, m_n11, m_n02, m_A, m_B, m_C);
  const vpMatrix L_ellipse = ellipse.interaction(); // rows x, y, n20, n11, n02

  vpMatrix L(0, 6);
  vpMatrix row(1, 6);
  if (selectXc() & select) {
    for (unsigned int j = 0; j < 6; j++)
      row[0][j] = L_ellipse[0][j];
    L.stack(row);
  }
  if (selectYc() & select) {
    for (unsigned int j = 0; j < 6; j++)
      row[0][j] = L_ellipse[1][j];
    L.stack(row);
  }
  if (selectMu() & select) {
    for (unsigned int j = 0; j < 6; j++)
      row[0][j] = 2.0 * (L_ellipse[2][j] + L_ellipse[4][j]);
    L.stack(row);
  }
  return L;
}

vpColVector SphereFeature::error(const vpBasicFeature &s_star, unsigned int select)
{
  vpColVector e(0);
  const unsigned int selectors[3] = {selectXc(), selectYc(), selectMu()};
  for (unsigned int i = 0; i < 3; i++) {
    if (selectors[i] & select) {
      vpColVector ei(1);
      ei[0] = s[i] - s_star[i];
      e.stack(ei);
    }
  }
  return e;
}

void SphereFeature::print(unsigned int select) const
{
  std::cout << "Sphere:";
  if (selectXc() & select)
    std::cout << " Xc=" << s[0];
  if (selectYc() & select)
    std::cout << " Yc=" << s[1];
  if (selectMu() & select)
    std::cout << " mu=" << s[2];
  std::cout << " (n20=" << m_n20 << " n11=" << m_n11 << " n02=" << m_n02 << "; A=" << m_A << " B=" << m_B
            << " C=" << m_C << ")" << std::endl;
}

void SphereFeature::display(const vpCameraParameters &cam, const vpImage<unsigned char> &I, const vpColor &color,
                            unsigned int thickness) const
{
  vpFeatureDisplay::displayEllipse(s[0], s[1], m_n20, m_n11, m_n02, cam, I, color, thickness);
}

void SphereFeature::display(const vpCameraParameters &cam, const vpImage<vpRGBa> &I, const vpColor &color,
                            unsigned int thickness) const
{
  vpFeatureDisplay::displayEllipse(s[0], s[1], m_n20, m_n11, m_n02, cam, I, color, thickness);
}

SphereFeature *SphereFeature::duplicate() const { return new SphereFeature; }

unsigned int SphereFeature::selectXc() { return FEATURE_LINE[0]; }
unsigned int SphereFeature::selectYc() { return FEATURE_LINE[1]; }
unsigned int SphereFeature::selectMu() { return FEATURE_LINE[2]; }

} // namespace primservo
