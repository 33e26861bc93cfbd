// SPDX-License-Identifier: MIT
#include "dem/lab/registry.hpp"

#include "dem/error.hpp"

namespace dem::lab {

const LabTestInfo& info(LabTest t) {
  for (const LabTestInfo& i : kLabTests)
    if (i.test == t) return i;
  DEM_ASSERT(false, "lab test missing from kLabTests");
  return kLabTests.front();
}

std::optional<LabTest> parse_lab_test(std::string_view name) {
  for (const LabTestInfo& i : kLabTests)
    if (i.name == name) return i.test;
  return std::nullopt;
}

std::string_view to_string(LabTest t) { return info(t).name; }

std::string lab_test_names() {
  std::string s;
  for (const LabTestInfo& i : kLabTests) {
    if (!s.empty()) s += '|';
    s += i.name;
  }
  return s;
}

std::optional<VariantRef> parse_variant(std::string_view name) {
  for (const LabTestInfo& i : kLabTests)
    for (std::size_t v = 0; v < i.variants.size(); ++v)
      if (!i.variants[v].name.empty() && i.variants[v].name == name) return VariantRef{i.test, v};
  return std::nullopt;
}

std::string variant_names(std::string_view sep, bool with_descriptions) {
  std::string s;
  for (const LabTestInfo& i : kLabTests)
    for (const LabTestVariant& v : i.variants) {
      if (v.name.empty()) continue;
      if (!s.empty()) s += sep;
      s += v.name;
      if (with_descriptions && !v.description.empty()) s += " (" + std::string(v.description) + ")";
    }
  return s;
}

bool takes_shape(LabTest t, Shape s) { return (info(t).shapes & shape_bit(s)) != 0; }

std::string shape_names(LabTest t) {
  std::string s;
  for (const Shape shape : {Shape::Cube, Shape::Cylinder, Shape::Prism, Shape::HollowBlock}) {
    if (!takes_shape(t, shape)) continue;
    if (!s.empty()) s += '|';
    s += to_string(shape);
  }
  return s;
}

}  // namespace dem::lab
