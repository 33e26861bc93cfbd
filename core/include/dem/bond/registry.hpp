// SPDX-License-Identifier: MIT
#pragma once
/// The closed registry of bond models (docs/dev/adding_a_bond_model.md). The System holds the bonds as
/// one alternative of BondModels and dispatches once per step (std::visit outside the pair loop).
#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>

#include "dem/bond/flat_joint.hpp"
#include "dem/bond/parallel_bond.hpp"

namespace dem::bond {

/// Alternative index of BondModels.
enum class BondModelKind : std::uint8_t { Parallel = 0, FlatJoint = 1 };

using BondModels = std::variant<ParallelBondModel, FlatJointModel>;

inline std::string_view to_string(BondModelKind k) {
  return k == BondModelKind::Parallel ? ParallelBondModel::kName : FlatJointModel::kName;
}

/// "parallel" | "flat-joint"; nullopt otherwise.
inline std::optional<BondModelKind> parse_bond_model(std::string_view s) {
  if (s == ParallelBondModel::kName) return BondModelKind::Parallel;
  if (s == FlatJointModel::kName) return BondModelKind::FlatJoint;
  return std::nullopt;
}

/// "parallel|flat-joint", for messages.
inline constexpr std::string_view kBondModelNames = "parallel|flat-joint";

}  // namespace dem::bond
