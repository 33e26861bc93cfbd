// SPDX-License-Identifier: MIT
#pragma once
/// Closing the loop on the DEM itself (issue 16, `demcal validate`): the calibrated material (sigma_pb
/// per mix, the rest of the material as given) runs through every lab test for which a measured
/// value exists (uniaxial: fc, E, nu; direct tension: tensile; Brazilian: splitting; three-point
/// bending: flexural), as one batch through the calib::Executor; the DEM values are compared with the
/// lab per property and mix, and discover's residual analysis (estimator/residual_search.hpp) looks
/// for the effect the DEM lacks among the mix descriptors and micro-parameters, with the error before
/// and after it.
///
/// The bond model is a pass-through: MaterialParams goes to the tasks as given (sigma_pb and the
/// cohesion scaled with it by dem::with_bond_strength), so another bond model in the material plugs
/// in without touching this code; its name is a descriptor column (`bond_model`).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calib/executor.hpp"
#include "calib/task.hpp"
#include "dem/genesis.hpp"
#include "dem/material.hpp"
#include "dem/mix.hpp"
#include "estimator/residual_search.hpp"

namespace calib {

enum class LabProperty { Compressive, Tensile, Splitting, Flexural, Young, Poisson };
inline constexpr std::array<LabProperty, 6> kLabProperties = {LabProperty::Compressive, LabProperty::Tensile,
                                                              LabProperty::Splitting,   LabProperty::Flexural,
                                                              LabProperty::Young,       LabProperty::Poisson};
/// "fc", "tensile", "splitting", "flexural", "young", "poisson".
[[nodiscard]] std::string_view to_string(LabProperty p);
/// The lab-table column: fc_mpa, tensile_mpa, splitting_mpa, flexural_mpa, young_gpa, poisson.
[[nodiscard]] std::string_view column_of(LabProperty p);
/// The DEM test that measures it.
[[nodiscard]] LabTest test_of(LabProperty p);

/// One mix of a lab table: SI values (Pa, or 1 for nu) of the properties it gives.
struct LabRow {
  std::string mix;
  std::size_t line = 0;
  std::array<std::optional<double>, 6> value;  ///< indexed like kLabProperties
};

struct LabTable {
  std::filesystem::path source;
  std::vector<LabRow> rows;
};

/// Reads a lab CSV: a `mix` column (or `name`) and any subset of fc_mpa, tensile_mpa, splitting_mpa,
/// flexural_mpa, young_gpa, poisson (empty cell: not measured); other columns (source, notes) are
/// ignored. InputError naming file, line and column for: no mix column, a duplicated mix, none of
/// the property columns, a value that is not a positive number (poisson in (0, 0.5)).
[[nodiscard]] LabTable load_lab_table(const std::filesystem::path& path);

struct ValidateSpec {
  LabTable lab;
  std::vector<dem::Mix> mixes;         ///< one per lab row, same order (grading, density)
  std::vector<double> pb_strength_pa;  ///< sigma_pb per mix, same order
  std::string pb_source;               ///< where sigma_pb came from (for the report)
  dem::MaterialParams material;        ///< everything but sigma_pb (and the cohesion scaled with it)
  /// Per mix, same order, when the calibration moved more than sigma_pb (a flat-joint calibration of
  /// E*, kn/ks, sigma_c and c per mix): replaces `material` for that mix; empty: `material` for all.
  std::vector<dem::MaterialParams> mix_materials;
  /// The micro-parameters that differ per mix ("flat_joint.effective_modulus_gpa"): candidate columns
  /// of the residual analysis (analysis_csv, "flat_joint_effective_modulus_gpa"), in display units.
  std::vector<std::string> mix_material_keys;
  std::string bond_model = "parallel"; ///< name of the bond model in `material` (a descriptor)
  dem::GenesisOptions genesis;         ///< cube specimen and resolution of the uniaxial/tension runs
  /// Beam of the bending test (EN 12390-5: 100 x 100 x 400 mm, span 300 mm, three-point).
  dem::SpecimenGeometry beam{dem::Shape::Prism, 0.400, 0.100, 0.100};
  std::size_t seeds = 1;
  std::uint64_t first_seed = 1;
  std::filesystem::path cache_dir;
  Backend backend = Backend::Dem;
  estimator::ResidualSearchOptions search;
  /// Problems naming their field; empty: valid.
  [[nodiscard]] std::vector<std::string> validate() const;
  /// The material of mix `i` before its sigma_pb is applied (mix_materials[i], else material).
  [[nodiscard]] const dem::MaterialParams& material_of(std::size_t i) const {
    return mix_materials.empty() ? material : mix_materials[i];
  }
  /// The batch: per mix and per measured property's test (each test once per seed).
  [[nodiscard]] std::vector<UcsTask> tasks() const;
};

struct Comparison {
  LabProperty property = LabProperty::Compressive;
  std::string mix;
  double lab = 0.0;        ///< SI
  double dem = 0.0;        ///< mean over the runs that finished (SI)
  double dem_sd = 0.0;     ///< sample sd over them (0 with one run)
  std::size_t runs = 0, failed = 0;
  [[nodiscard]] double ratio() const { return dem / lab; }
};

struct PropertyAnalysis {
  LabProperty property = LabProperty::Compressive;
  std::vector<std::string> mixes;  ///< the rows of the analysis
  std::optional<estimator::ResidualSearchResult> search;  ///< unset with fewer than 4 mixes
  std::string note;                ///< why there is no analysis, when there is none
};

struct ValidateReport {
  std::vector<Comparison> comparisons;   ///< per property (kLabProperties order), then mix
  std::vector<PropertyAnalysis> analyses;
  std::vector<UcsTask> tasks;
  std::vector<UcsOutcome> outcomes;
  std::string pb_source, bond_model, resolution;
  std::size_t seeds = 0;
  double wall_seconds = 0.0;
};

/// Runs the batch on `executor` (progress: one call per finished run), compares, analyses.
[[nodiscard]] ValidateReport run_validation(const ValidateSpec& spec, Executor& executor,
                                            const TaskDone& on_done = {});

/// The analysis table (discover layout) of a property: one row per mix with a DEM value, the target
/// column holding sigma_pb (a micro-parameter; copied to `sigma_pb_mpa` as a candidate), copies of the
/// lab fc (`lab_fc_mpa`), density, aggregate and grading (`mix_*`: discover does not search its base
/// columns), `bond_model`, and the frac_* columns (from which the grading descriptors are derived).
[[nodiscard]] std::string analysis_csv(const ValidateSpec& spec, const ValidateReport& report, LabProperty p);

/// Text report (tables) and one JSON object; HDF5 record (layout "demcal/validate/1", docs/discover.md).
[[nodiscard]] std::string validation_text(const ValidateReport& report);
[[nodiscard]] std::string validation_json(const ValidateReport& report);
void write_validation_h5(const std::filesystem::path& path, const ValidateReport& report, const std::string& command_line);

}  // namespace calib
