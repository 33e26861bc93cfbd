// SPDX-License-Identifier: MIT
#pragma once
/// `demcal simulate --test bending3|bending4`: runs the bending test on a generated prism packing and
/// prints the table or the JSON object, and writes the HDF5 record (schema demcal/bending/1).
#include <functional>
#include <string>

#include "dem/genesis.hpp"
#include "dem/lab/bending.hpp"
#include "dem/material.hpp"
#include "dem/mix.hpp"

namespace demcal::cli {

struct BendingRun {
  const dem::Mix* mix = nullptr;
  const dem::GenesisOptions* genesis = nullptr;
  const dem::Packing* packing = nullptr;
  const dem::MaterialParams* material = nullptr;
  dem::lab::BendingOptions options;
  double pb_strength_pa = 0.0;
  std::uint64_t seed = 1;
  std::string h5, command_line;
  bool json = false;
  std::function<void(const std::string&)> progress;  ///< throttled progress lines (stderr)
  std::string plot;  ///< load-deflection PNG (empty: none)
};

/// Returns the exit code (0); throws dem::RunError on a numerical failure, dem::InputError on bad input.
int run_bending_command(BendingRun run);

}  // namespace demcal::cli
