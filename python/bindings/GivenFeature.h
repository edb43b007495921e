#pragma once
// A visual feature whose value s and interaction matrix L are given from
// outside (Python): what primservo.TaskFunction stacks for people who measure
// their own features. Angle components are wrapped to [-pi, pi] in s - s_d.

#include <vector>

#include <visp3/visual_features/vpBasicFeature.h>

namespace primservo::bindings {

class GivenFeature : public vpBasicFeature {
 public:
  GivenFeature(unsigned int size, std::vector<bool> angular);

  /// s (size) and L (size × 6; empty when unknown).
  void set(const vpColVector &s, const vpMatrix &L);
  const vpMatrix &givenL() const { return L_; }

  vpMatrix interaction(unsigned int select = FEATURE_ALL) override;
  vpColVector error(const vpBasicFeature &s_star, unsigned int select = FEATURE_ALL) override;
  void init() override;
  void print(unsigned int select = FEATURE_ALL) const override;
  GivenFeature *duplicate() const override;
  void display(const vpCameraParameters &, const vpImage<unsigned char> &, const vpColor &,
               unsigned int) const override {}
  void display(const vpCameraParameters &, const vpImage<vpRGBa> &, const vpColor &, unsigned int) const override {}

 private:
  std::vector<bool> angular_;
  vpMatrix L_;
};

}  // namespace primservo::bindings
