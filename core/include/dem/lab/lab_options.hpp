// SPDX-License-Identifier: MIT
#pragma once
/// The options of every lab test side by side: a calibration task carries all of them (its `test`
/// says which one runs; the task JSON has one object per test, named as in the registry). One
/// member per test; its traits (lab/<test>_traits.hpp) point at it.
#include "dem/lab/bending.hpp"
#include "dem/lab/brazilian.hpp"
#include "dem/lab/direct_tension.hpp"
#include "dem/lab/uniaxial.hpp"

namespace dem::lab {

struct LabOptionsSet {
  UniaxialOptions uniaxial;         ///< `progress` must be empty in a task; `threads` is set by the executor
  BrazilianOptions brazilian;       ///< LabTest::Brazilian (same rules)
  DirectTensionOptions tension;     ///< LabTest::DirectTension (same rules)
  BendingOptions bending;           ///< LabTest::Bending (same rules)
};

/// A test's default options with the stop fraction and time-step safety of the TOML [test] (the
/// uniaxial options): what `simulate` starts the Brazilian and tension tests from.
template <class O>
O with_stop_rule_of(const UniaxialOptions& test_section) {
  O o;
  o.stop_fraction = test_section.stop_fraction;
  o.time_step_safety = test_section.time_step_safety;
  return o;
}

}  // namespace dem::lab
