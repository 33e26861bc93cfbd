// SPDX-License-Identifier: MIT
#pragma once
/// TOML configuration of a simulation (`demcal simulate --config FILE`), units at the edge: MPa, GPa,
/// mm, degrees, labelled in every key. Unknown keys and out-of-range values are InputErrors naming
/// the file, line and key. Layout and defaults: README.md "Configuration file".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dem/genesis.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/material.hpp"

namespace dem {

struct SimulationConfig {
  std::optional<std::string> mix;
  std::optional<std::filesystem::path> data;  ///< mix table; relative paths are relative to the config file
  std::optional<double> pb_strength_pa;       ///< mean bond tensile strength (the calibration variable)
  std::optional<double> cohesion_ratio;       ///< c / sigma_c, applied after the strength is set
  std::optional<double> cohesion_pa;          ///< absolute c ([bond] cohesion_mpa), applied after the strength is set
  std::optional<double> fj_tensile_pa;        ///< [flat_joint] tensile_strength_mpa, wins over pb_strength_pa
  std::optional<double> fj_cohesion_pa;       ///< [flat_joint] cohesion_mpa
  std::uint64_t seed = 1;
  GenesisOptions genesis;
  MaterialParams material;
  lab::UniaxialOptions test;
};

/// The project's documented default micro-parameters (README.md "Default micro-parameters").
[[nodiscard]] SimulationConfig default_simulation_config();

[[nodiscard]] SimulationConfig load_simulation_config(const std::filesystem::path& path);
[[nodiscard]] SimulationConfig parse_simulation_config(std::string_view text, const std::filesystem::path& source);

}  // namespace dem
