#include "GivenFeature.h"

#include <iostream>
#include <stdexcept>

#include "visp_ext/LineConvention.h"

namespace primservo::bindings {
namespace {

bool selected(unsigned int select, unsigned int i) {
  return select == vpBasicFeature::FEATURE_ALL || (i < 32 && (select & vpBasicFeature::FEATURE_LINE[i]));
}

}  // namespace

GivenFeature::GivenFeature(unsigned int size, std::vector<bool> angular) : angular_(std::move(angular)) {
  dim_s = size;
  init();
}

void GivenFeature::init() {
  s.resize(dim_s);
  nbParameters = 0;
}

void GivenFeature::set(const vpColVector &values, const vpMatrix &L) {
  s = values;
  L_ = L;
}

vpMatrix GivenFeature::interaction(unsigned int select) {
  if (L_.getRows() != dim_s) throw std::invalid_argument("L: no interaction matrix given for this feature");
  if (select == FEATURE_ALL) return L_;
  vpMatrix out;
  for (unsigned int i = 0; i < dim_s; ++i)
    if (selected(select, i)) out.stack(vpMatrix(L_, i, 0, 1, 6));
  return out;
}

vpColVector GivenFeature::error(const vpBasicFeature &s_star, unsigned int select) {
  vpColVector out;
  for (unsigned int i = 0; i < dim_s; ++i) {
    if (!selected(select, i)) continue;
    double d = s[i] - s_star[i];
    if (angular_[i]) d = wrapAngle(d);
    out.stack(d);
  }
  return out;
}

void GivenFeature::print(unsigned int) const { std::cout << "GivenFeature " << s.t() << "\n"; }

GivenFeature *GivenFeature::duplicate() const { return new GivenFeature(dim_s, angular_); }

}  // namespace primservo::bindings
