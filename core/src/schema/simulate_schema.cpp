// SPDX-License-Identifier: MIT
// The context rows of a lab report (dem/schema/records.hpp, SimulateContext): what `demcal simulate`
// prints before the test's own rows. Display keys are the JSON keys.
#include <array>

#include "dem/schema/records.hpp"
#include "dem/units.hpp"

namespace dem::schema {
namespace {

using SC = SimulateContext;
constexpr unsigned kReport = kNoToml | kNoCheck;

const auto kSimulateContext = std::to_array<Field<SC>>({
    {.group = "", .key = "mix", .unit = "", .range = any(), .doc = "mix name", .flags = kReport, DEM_SCHEMA_READ(SC, mix)},
    {.group = "", .key = "test", .unit = "", .range = any(), .doc = "the `--test` value", .flags = kReport,
     DEM_SCHEMA_READ(SC, test)},
    {.group = "", .key = "pb_strength_pa", .unit = "Pa", .range = any(), .doc = "mean bond tensile strength sigma_pb",
     .display_key = "pb_strength_mpa", .display_unit = "MPa", .scale = units::kMPa, .flags = kReport,
     DEM_SCHEMA_READ(SC, pb_strength_pa)},
    {.group = "", .key = "bond_model", .unit = "", .range = any(), .doc = "bond law", .flags = kReport,
     DEM_SCHEMA_READ(SC, bond_model)},
    {.group = "", .key = "shape", .unit = "", .range = any(), .doc = "specimen shape", .flags = kReport,
     DEM_SCHEMA_READ(SC, packing->geometry.shape)},
    {.group = "", .key = "resolution", .unit = "", .range = any(), .doc = "genesis resolution", .flags = kReport,
     DEM_SCHEMA_READ(SC, genesis->resolution)},
    {.group = "", .key = "porosity", .unit = "1", .range = any(), .doc = "1 - solid / vessel volume after genesis",
     .flags = kReport, DEM_SCHEMA_READ(SC, packing->porosity)},
    {.group = "", .key = "cutoff_m", .unit = "m", .range = any(), .doc = "smallest particle diameter kept",
     .display_key = "cutoff_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kReport,
     DEM_SCHEMA_READ(SC, packing->cutoff_m)},
    {.group = "", .key = "size_scale", .unit = "1", .range = any(), .doc = "particle diameters x this to meet the count",
     .flags = kReport, DEM_SCHEMA_READ(SC, packing->size_scale)},
    {.group = "", .key = "genesis_steps", .unit = "1", .range = any(), .doc = "steps of the genesis", .flags = kReport,
     DEM_SCHEMA_READ(SC, packing->steps)},
    {.group = "", .key = "genesis_seconds", .unit = "s", .range = any(), .doc = "wall time of the genesis",
     .flags = kReport, DEM_SCHEMA_READ(SC, packing->wall_seconds)},
    {.group = "", .key = "genesis_isotropic_stress_pa", .unit = "Pa", .range = any(),
     .doc = "isotropic stress at the end of genesis", .display_key = "genesis_isotropic_stress_mpa",
     .display_unit = "MPa", .scale = units::kMPa, .flags = kReport, DEM_SCHEMA_READ(SC, packing->isotropic_stress_pa)},
    {.group = "", .key = "genesis_unbalanced_force_ratio", .unit = "1", .range = any(),
     .doc = "mean unbalanced / mean contact force at the end of genesis", .flags = kReport,
     DEM_SCHEMA_READ(SC, packing->unbalanced_force_ratio)},
    {.group = "", .key = "wall_seconds", .unit = "s", .range = any(), .doc = "wall time of genesis and test",
     .flags = kReport, .type = Type::Real,
     .get = [](const SC& c) { return Value(c.test_seconds + c.packing->wall_seconds); }, .set = nullptr},
    {.group = "", .key = "seed", .unit = "1", .range = any(), .doc = "packing and bond-strength seed", .flags = kReport,
     DEM_SCHEMA_READ(SC, seed)},
});

}  // namespace

Table<SimulateContext> simulate_context_fields() { return kSimulateContext; }

}  // namespace dem::schema
