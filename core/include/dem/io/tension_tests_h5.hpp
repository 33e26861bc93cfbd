// SPDX-License-Identifier: MIT
#pragma once
/// HDF5 records of the two tensile-strength tests, schemas "demcal/brazilian/1" and
/// "demcal/tension/1" (layout in README.md), and the `/profile` group of measurement spheres that
/// every lab record may carry. Written to a temporary sibling and renamed, like the uniaxial record.
#include <cstdint>
#include <filesystem>
#include <string>

#include "dem/genesis.hpp"
#include "dem/io/h5.hpp"
#include "dem/lab/brazilian.hpp"
#include "dem/lab/direct_tension.hpp"
#include "dem/lab/measurement.hpp"
#include "dem/material.hpp"

namespace dem::io {

inline constexpr const char* kBrazilianSchema = "demcal/brazilian/1";
inline constexpr const char* kTensionSchema = "demcal/tension/1";

/// What every lab record shares (the packing, the parameters, provenance).
struct LabRecordContext {
  std::string mix;
  std::string command_line;
  std::uint64_t seed = 0;
  double bulk_density_kg_m3 = 0.0;
  const GenesisOptions* genesis = nullptr;
  const Packing* packing = nullptr;
  const MaterialParams* material = nullptr;
};

void write_brazilian_h5(const std::filesystem::path& path, const LabRecordContext& context,
                        const lab::BrazilianOptions& options, const lab::BrazilianResult& result);
void write_tension_h5(const std::filesystem::path& path, const LabRecordContext& context,
                      const lab::DirectTensionOptions& options, const lab::DirectTensionResult& result);

/// `/profile`: attrs load_n, time_s, step; datasets centre_m (n x 3), radius_m, stress_pa (n x 9,
/// row-major, symmetric, tension positive), particles, porosity. Nothing is written for an empty profile.
void write_profile_group(hid_t file, const lab::StressProfile& profile);

}  // namespace dem::io
