// SPDX-License-Identifier: MIT
#pragma once
/// HDF5 record of a uniaxial compression run, schema "demcal/uniaxial/1" (layout in README.md).
/// Written to a temporary sibling and renamed, so an interrupted run leaves no half-written file.
#include <cstdint>
#include <filesystem>
#include <string>

#include "dem/genesis.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/material.hpp"

namespace dem::io {

inline constexpr const char* kUniaxialSchema = "demcal/uniaxial/1";

struct UniaxialRecord {
  std::string mix;
  std::string command_line;
  std::uint64_t seed = 0;
  double bulk_density_kg_m3 = 0.0;
  const GenesisOptions* genesis = nullptr;
  const Packing* packing = nullptr;
  const MaterialParams* material = nullptr;
  const lab::UniaxialOptions* options = nullptr;
  const lab::UniaxialResult* result = nullptr;
};

void write_uniaxial_h5(const std::filesystem::path& path, const UniaxialRecord& record);

}  // namespace dem::io
