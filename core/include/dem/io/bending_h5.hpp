// SPDX-License-Identifier: MIT
#pragma once
/// HDF5 record of a bending run, schema "demcal/bending/1" (layout in README.md). Written to a
/// temporary sibling and renamed, so an interrupted run leaves no half-written file.
#include <cstdint>
#include <filesystem>
#include <string>

#include "dem/genesis.hpp"
#include "dem/lab/bending.hpp"
#include "dem/material.hpp"

namespace dem::io {

inline constexpr const char* kBendingSchema = "demcal/bending/1";

struct BendingRecord {
  std::string mix;
  std::string command_line;
  std::uint64_t seed = 0;
  double bulk_density_kg_m3 = 0.0;
  const GenesisOptions* genesis = nullptr;
  const Packing* packing = nullptr;
  const MaterialParams* material = nullptr;
  const lab::BendingOptions* options = nullptr;
  const lab::BendingResult* result = nullptr;
};

void write_bending_h5(const std::filesystem::path& path, const BendingRecord& record);

}  // namespace dem::io
