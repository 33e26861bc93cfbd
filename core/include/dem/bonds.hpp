// SPDX-License-Identifier: MIT
#pragma once
/// The bonds of a System: the model-independent table (ends, rest distance, status, engaged, break
/// records) plus the selected model's per-bond arrays (bond/registry.hpp). ends[b][0] < ends[b][1].
#include <cstddef>
#include <variant>

#include "dem/bond/registry.hpp"

namespace dem {

using bond::BondStatus;
using bond::BreakEvent;

struct Bonds : bond::BondTable {
  bond::BondModels model;

  [[nodiscard]] std::size_t size() const { return ends.size(); }
  /// Failures in mode `s` so far: broken bonds (parallel) or broken elements (flat joint), counted from
  /// the break records; for Intact/Unbonded, the interfaces in that status now.
  [[nodiscard]] std::size_t count(BondStatus s) const;
  [[nodiscard]] bond::BondModelKind kind() const { return static_cast<bond::BondModelKind>(model.index()); }
  /// The arrays of model M (std::bad_variant_access if another model is installed).
  template <class M>
  [[nodiscard]] M& as() { return std::get<M>(model); }
  template <class M>
  [[nodiscard]] const M& as() const { return std::get<M>(model); }
  void clear();
};

}  // namespace dem
