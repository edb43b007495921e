#include "FeatureBlocks.h"

#include <stdexcept>

#include "PrimitiveKind.h"

namespace primservo {

std::unique_ptr<FeatureBlock> makeFeatureBlock(const Primitive &primitive) { return kindOf(primitive).features(primitive); }

FeatureStack makeFeatureStack(const std::vector<Primitive> &scene) {
  FeatureStack stack;
  for (const auto &primitive : scene) stack.blocks.push_back(makeFeatureBlock(primitive));
  return stack;
}

std::vector<std::string> FeatureStack::names() const {
  std::vector<std::string> names;
  for (size_t k = 0; k < blocks.size(); ++k)
    for (const auto &name : blocks[k]->names())
      names.push_back(blocks.size() > 1 ? std::to_string(k) + ":" + name : name);
  return names;
}

size_t FeatureStack::size() const {
  size_t n = 0;
  for (const auto &block : blocks) n += block->size();
  return n;
}

std::vector<std::vector<double>> FeatureStack::split(const std::vector<double> &stacked) const {
  if (stacked.size() != size())
    throw std::invalid_argument("expected " + std::to_string(size()) + " feature values, got " +
                                std::to_string(stacked.size()));
  std::vector<std::vector<double>> slices;
  size_t offset = 0;
  for (const auto &block : blocks) {
    slices.emplace_back(stacked.begin() + offset, stacked.begin() + offset + block->size());
    offset += block->size();
  }
  return slices;
}

namespace {
template <class Get> std::vector<double> concat(const std::vector<std::unique_ptr<FeatureBlock>> &blocks, Get get) {
  std::vector<double> values;
  for (const auto &block : blocks) {
    const auto v = get(*block);
    values.insert(values.end(), v.begin(), v.end());
  }
  return values;
}
}  // namespace

std::vector<double> FeatureStack::current() const {
  return concat(blocks, [](const FeatureBlock &b) { return b.current(); });
}
std::vector<double> FeatureStack::desired() const {
  return concat(blocks, [](const FeatureBlock &b) { return b.desired(); });
}
std::vector<double> FeatureStack::fromGeometry(const vpHomogeneousMatrix &cMo) {
  return concat(blocks, [&](FeatureBlock &b) { return b.fromGeometry(cMo); });
}
void FeatureStack::addTo(TaskFunction &task) {
  for (auto &block : blocks) block->addTo(task);
}

}  // namespace primservo
