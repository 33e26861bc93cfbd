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

}  // namespace dem::lab
