// SPDX-License-Identifier: MIT
#include "calib/task_fields.hpp"

#include <array>

namespace calib {
namespace {

namespace s = dem::schema;
using O = UcsOutcome;
constexpr unsigned kRun = s::kNoToml | s::kNoCheck;

const auto kOutcome = std::to_array<s::Field<O>>({
    {.group = "", .key = "ok", .unit = "", .range = s::any(), .doc = "1: the run gave a positive peak", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, ok)},
    {.group = "", .key = "message", .unit = "", .range = s::any(), .doc = "why it failed, or a warning", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, message)},
    {.group = "", .key = "test", .unit = "", .range = s::any(), .doc = "the lab test that ran",
     .choices = "uniaxial|brazilian|tension|bending", .flags = kRun | s::kNoH5,
     DEM_SCHEMA_ENUM(O, test, calib::to_string, calib::parse_lab_test)},
    {.group = "", .key = "peak_stress_pa", .unit = "Pa", .range = s::any(),
     .doc = "the test's strength: compressive, tensile or flexural", .flags = kRun, DEM_SCHEMA_MEMBER(O, peak_stress_pa)},
    {.group = "", .key = "peak_found", .unit = "", .range = s::any(), .doc = "stopped after a clear peak",
     .flags = kRun | s::kNoH5, DEM_SCHEMA_MEMBER(O, peak_found)},
    {.group = "", .key = "strain_at_peak", .unit = "1", .range = s::any(),
     .doc = "axial strain; tension: opening / gauge; Brazilian: closure / D", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, strain_at_peak)},
    {.group = "", .key = "young_modulus_pa", .unit = "Pa", .range = s::any(), .doc = "uniaxial and direct tension",
     .flags = kRun, DEM_SCHEMA_MEMBER(O, young_modulus_pa)},
    {.group = "", .key = "poisson_ratio", .unit = "1", .range = s::any(), .doc = "uniaxial only", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, poisson_ratio)},
    {.group = "", .key = "particles", .unit = "1", .range = s::any(), .doc = "particles", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, particles)},
    {.group = "", .key = "bonds", .unit = "1", .range = s::any(), .doc = "bonds installed", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, bonds)},
    {.group = "", .key = "broken_tension", .unit = "1", .range = s::any(), .doc = "bonds broken in tension",
     .flags = kRun, DEM_SCHEMA_MEMBER(O, broken_tension)},
    {.group = "", .key = "broken_shear", .unit = "1", .range = s::any(), .doc = "bonds broken in shear", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, broken_shear)},
    {.group = "", .key = "steps", .unit = "1", .range = s::any(), .doc = "loading steps", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, steps)},
    {.group = "", .key = "packing_key", .unit = "", .range = s::any(), .doc = "cache key of the packing", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, packing_key)},
    {.group = "", .key = "packing_from_cache", .unit = "", .range = s::any(), .doc = "1: the packing came from the cache",
     .flags = kRun, DEM_SCHEMA_MEMBER(O, packing_from_cache)},
    {.group = "", .key = "genesis_seconds", .unit = "s", .range = s::any(), .doc = "genesis run by this task",
     .flags = kRun, DEM_SCHEMA_MEMBER(O, genesis_seconds)},
    {.group = "", .key = "packing_genesis_seconds", .unit = "s", .range = s::any(),
     .doc = "what generating the packing took", .flags = kRun | s::kNoH5, DEM_SCHEMA_MEMBER(O, packing_genesis_seconds)},
    {.group = "", .key = "ucs_seconds", .unit = "s", .range = s::any(), .doc = "the lab test alone", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, ucs_seconds)},
    {.group = "", .key = "wall_seconds", .unit = "s", .range = s::any(), .doc = "the whole task", .flags = kRun,
     DEM_SCHEMA_MEMBER(O, wall_seconds)},
});

using L = StandInLaw;
constexpr unsigned kLaw = s::kNoToml | s::kNoH5 | s::kNoCheck;  // StandInLaw::validate() checks
const auto kStandIn = std::to_array<s::Field<L>>({
    {.group = "", .key = "reference_bond_pa", .unit = "Pa", .range = s::any(), .doc = "sigma_pb of the reference peak",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_bond_pa)},
    {.group = "", .key = "reference_peak_pa", .unit = "Pa", .range = s::any(), .doc = "mean peak at the reference",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_peak_pa)},
    {.group = "", .key = "exponent", .unit = "1", .range = s::any(), .doc = "d ln(peak) / d ln(sigma_pb)", .flags = kLaw,
     DEM_SCHEMA_MEMBER(L, exponent)},
    {.group = "", .key = "packing_spread", .unit = "1", .range = s::any(), .doc = "half-width of the packing factor",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, packing_spread)},
    {.group = "", .key = "reference_cohesion_ratio", .unit = "1", .range = s::any(), .doc = "c / sigma_c of the reference",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_cohesion_ratio)},
    {.group = "", .key = "cohesion_exponent", .unit = "1", .range = s::any(), .doc = "d ln(UCS) / d ln(c / sigma_c)",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, cohesion_exponent)},
    {.group = "", .key = "reference_tensile_pa", .unit = "Pa", .range = s::any(), .doc = "tensile strength at the reference",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_tensile_pa)},
    {.group = "", .key = "tensile_cohesion_exponent", .unit = "1", .range = s::any(),
     .doc = "d ln(sigma_t) / d ln(c / sigma_c)", .flags = kLaw, DEM_SCHEMA_MEMBER(L, tensile_cohesion_exponent)},
    {.group = "", .key = "reference_modulus_pa", .unit = "Pa", .range = s::any(), .doc = "E_bar of the reference",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_modulus_pa)},
    {.group = "", .key = "reference_stiffness_ratio", .unit = "1", .range = s::any(), .doc = "kn / ks of the reference",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_stiffness_ratio)},
    {.group = "", .key = "reference_young_pa", .unit = "Pa", .range = s::any(), .doc = "Young's modulus of the reference",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_young_pa)},
    {.group = "", .key = "young_ratio_exponent", .unit = "1", .range = s::any(), .doc = "d ln(E) / d ln(kn / ks)",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, young_ratio_exponent)},
    {.group = "", .key = "reference_poisson", .unit = "1", .range = s::any(), .doc = "Poisson's ratio of the reference",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, reference_poisson)},
    {.group = "", .key = "poisson_ratio_exponent", .unit = "1", .range = s::any(), .doc = "d ln(nu) / d ln(kn / ks)",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, poisson_ratio_exponent)},
    {.group = "", .key = "poisson_strength_exponent", .unit = "1", .range = s::any(),
     .doc = "d ln(nu) / d ln(sigma_c / reference_bond_pa)", .flags = kLaw, DEM_SCHEMA_MEMBER(L, poisson_strength_exponent)},
    {.group = "", .key = "poisson_cohesion_exponent", .unit = "1", .range = s::any(),
     .doc = "d ln(nu) / d ln((c / sigma_c) / reference_cohesion_ratio)", .flags = kLaw | s::kMayBeAbsent,
     DEM_SCHEMA_MEMBER(L, poisson_cohesion_exponent)},
    {.group = "", .key = "ucs_stiffness_exponent", .unit = "1", .range = s::any(),
     .doc = "d ln(UCS) / d ln((kn / ks) / reference_stiffness_ratio)", .flags = kLaw | s::kMayBeAbsent,
     DEM_SCHEMA_MEMBER(L, ucs_stiffness_exponent)},
    {.group = "", .key = "fail_below_pa", .unit = "Pa", .range = s::any(), .doc = "runs below this sigma_pb fail",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, fail_below_pa)},
    {.group = "", .key = "fail_genesis_seed", .unit = "1", .range = s::any(), .doc = "this seed's genesis fails (0: none)",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, fail_genesis_seed)},
    {.group = "", .key = "delay_s", .unit = "s", .range = s::any(), .doc = "sleep per run", .flags = kLaw,
     DEM_SCHEMA_MEMBER(L, delay_s)},
    {.group = "", .key = "particles", .unit = "1", .range = s::any(), .doc = "size of the synthetic packing",
     .flags = kLaw, DEM_SCHEMA_MEMBER(L, particles)},
});

}  // namespace

dem::schema::Table<UcsOutcome> outcome_fields() { return kOutcome; }
dem::schema::Table<StandInLaw> standin_fields() { return kStandIn; }

}  // namespace calib
