// SPDX-License-Identifier: MIT
#pragma once
/// The field tables of the records (dem/schema/field.hpp): material parameters, genesis options and
/// the options and results of each lab test. Add a field to a struct here, once, and the JSON of the
/// task files, the TOML configuration, the HDF5 attributes, validate() and the generated
/// docs/configuration.md and docs/hdf5_schema.md all follow.
#include "dem/genesis.hpp"
#include "dem/lab/bending.hpp"
#include "dem/lab/brazilian.hpp"
#include "dem/lab/direct_tension.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/material.hpp"
#include "dem/schema/field.hpp"

namespace dem::schema {

// Material parameters (core/src/schema/material_schema.cpp). HDF5: `/parameters` attributes
// `contact_*`, `bond_*`, `flat_joint_*` (flat-joint model only), `wall_*`, `bond_model`, `local_damping`.
[[nodiscard]] Table<ContactParams> contact_fields();
[[nodiscard]] Table<ParallelBondParams> bond_fields();
[[nodiscard]] Table<FlatJointParams> flat_joint_fields();
[[nodiscard]] Table<WallParams> wall_fields();
/// The members of MaterialParams itself: bond_model, local_damping.
[[nodiscard]] Table<MaterialParams> material_fields();
/// Sets the numeric material parameter with TOML name `name` ("flat_joint.cohesion_mpa",
/// "contact.effective_modulus_gpa") from a value in its display unit: "" when set, the problem ("outside
/// (0, 100000] MPa") when the value is refused, std::nullopt when no parameter has that name.
[[nodiscard]] std::optional<std::string> set_material_value(MaterialParams& m, std::string_view name, double display_value);
/// ... and its value in the display unit (std::nullopt when no parameter has that name).
[[nodiscard]] std::optional<double> get_material_value(const MaterialParams& m, std::string_view name);

// Genesis (core/src/schema/genesis_schema.cpp). JSON of the task files; TOML [specimen] and [genesis].
[[nodiscard]] Table<GenesisOptions> genesis_fields();
/// The `/genesis` group of an HDF5 record: the options a packing was made with and what genesis made.
struct GenesisRecord {
  const GenesisOptions* options = nullptr;
  const Packing* packing = nullptr;
};
[[nodiscard]] Table<GenesisRecord> genesis_record_fields();

// Lab tests (core/src/schema/lab_schema.cpp): options (JSON of the task files, HDF5 `/parameters`,
// TOML [test] for the uniaxial test) and results (HDF5 `/summary`).
[[nodiscard]] Table<lab::UniaxialOptions> uniaxial_option_fields();
[[nodiscard]] Table<lab::UniaxialResult> uniaxial_result_fields();
[[nodiscard]] Table<lab::BrazilianOptions> brazilian_option_fields();
[[nodiscard]] Table<lab::BrazilianResult> brazilian_result_fields();
[[nodiscard]] Table<lab::DirectTensionOptions> tension_option_fields();
[[nodiscard]] Table<lab::DirectTensionResult> tension_result_fields();
[[nodiscard]] Table<lab::BendingOptions> bending_option_fields();
/// Bending `/parameters` beyond the options: layout, span_m, load_span_m, roller_radius_m and
/// loading_speed_mps as the run used them.
[[nodiscard]] Table<lab::BendingResult> bending_geometry_fields();
[[nodiscard]] Table<lab::BendingResult> bending_result_fields();

// The load curves: HDF5 `/curve` datasets, one row per sample (dem::io::write_columns).
[[nodiscard]] Table<lab::CurvePoint> uniaxial_curve_fields();
[[nodiscard]] Table<lab::LoadPoint> brazilian_curve_fields();  ///< sides: platen_a_force_n, platen_b_force_n
[[nodiscard]] Table<lab::LoadPoint> tension_curve_fields();    ///< sides: bottom_grip_force_n, top_grip_force_n
[[nodiscard]] Table<lab::BendingPoint> bending_curve_fields();

// The run a lab report describes (core/src/schema/simulate_schema.cpp): `demcal simulate`'s JSON and
// table rows before the test's own (dem/lab/lab_tests.hpp, report_rows).
struct SimulateContext {
  std::string mix;
  std::string test;        ///< the `--test` value ("bending3")
  double pb_strength_pa = 0.0;
  std::string bond_model;
  const GenesisOptions* genesis = nullptr;
  const Packing* packing = nullptr;
  std::uint64_t seed = 0;
  double test_seconds = 0.0;  ///< the test alone (wall_seconds adds the genesis)
};
[[nodiscard]] Table<SimulateContext> simulate_context_fields();

}  // namespace dem::schema
