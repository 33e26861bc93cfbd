// SPDX-License-Identifier: MIT
#pragma once
/// Multi-property calibration: several micro-parameters fitted to several macro-properties, in the
/// order practitioners use (Potyondy & Cundall 2004, §3.2 "calibration": deformability first, then
/// strength; [MasonryBlockDEM] §2.3):
///   stage "stiffness": the effective modulus E_c = E_bar (contacts and bonds together) to Young's
///                      modulus E, and the stiffness ratio kn/ks (contacts and bonds together) to
///                      Poisson's ratio nu, both read from the UCS test;
///   stage "strength":  the bond tensile strength sigma_c and cohesion c to the compressive strength
///                      (UCS test) and the tensile strength (Brazilian or direct tension).
/// With one target in a stage, one parameter moves: E alone -> E_bar; nu alone -> kn/ks; UCS alone
/// or sigma_t alone -> sigma_c and c scaled together (the bond calibration of calibrate.hpp).
///
/// Each stage solves a small square system r(y) = 0, y = ln(parameters), r_i = ln(simulated_i /
/// target_i), each simulated value a mean over K packings. The packings are the same at every
/// evaluation (same seeds; genesis does not depend on the calibrated parameters: it uses
/// PropertySpec::genesis.contact, the default contact unless set, not the trial material), so r is a
/// smooth function of y (common random numbers), and `demcal simulate` with the default contact
/// makes the same packings.
///
/// The search of one stage (every evaluation is one Executor batch: K UCS runs, plus K tensile runs
/// when the stage targets sigma_t):
///  1. evaluate the start;
///  2. one Newton step with the prior Jacobian of a bonded-particle model (prior_elasticity()):
///     E proportional to E_bar (all stiffnesses scale together), strengths proportional to the bond
///     strengths (sigma_c and c together), and the cross terms measured on our DEM (coarse, Gravel A;
///     docs/validation.md "Multi-property calibration");
///  3. Broyden steps (Broyden 1965, "good" update of the Jacobian from each new evaluation, the next
///     Newton step from the best point) while they improve the best point (up to 6; two misses in a
///     row end them);
///  4. if that still misses, NLopt LN_COBYLA on the minimax form: minimise t subject to
///     -t <= r_i(y) / tau_i <= t (tau_i = ln(1 + tolerance_i)), from the best point, preconditioned
///     y = y_best + S z with S the last Newton step (0.02 to 0.25 per parameter, in ln), initial step 1. COBYLA's linear models on n + 1 points are a secant (Broyden-like) Jacobian
///     inside a trust region; its extra variable t costs no evaluation (evaluations are memoised on y).
/// A stage stops when every |simulated / target - 1| <= tolerance at an evaluated point, when its
/// budget is spent, or when COBYLA ends on its own (a target the model cannot reach, e.g. a UCS /
/// tensile ratio beyond the parallel-bond limit: the best compromise is reported, not converged).
/// Failed runs are data; an evaluation with no usable run counts as far off (t = 50).
///
/// Rounds and the joint stage: when every stage met its own targets but a later stage moved an earlier
/// stage's target out of its tolerance, the stages run once more from the calibrated material (at most
/// 2 rounds). If a target is still out after that, one "joint" stage solves every parameter against
/// every target at once (4 x 4 for E, nu, UCS, sigma_t), the same search as above, its first Jacobian
/// fitted to every evaluation so far (a ridge towards the prior: a direction no evaluation moved keeps
/// the prior's elasticity) and its start the last stage's best evaluation (no new runs). Stages taken
/// in turn diverge when the couplings are strong (the coarse Light N flat joint: c raises nu, kn/ks
/// lowers the UCS; docs/validation/flat_joint.md); a joint Newton step sees them.
///
/// After the stages, the strength stage's UCS runs also give E and nu at the final micro-parameters;
/// the result reports every target's error there (bond strengths change the pre-peak micro-cracking,
/// so E can move slightly after the stiffness stage).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calib/executor.hpp"
#include "calib/task.hpp"
#include "dem/genesis.hpp"
#include "dem/lab/brazilian.hpp"
#include "dem/lab/direct_tension.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/material.hpp"
#include "dem/mix.hpp"

namespace calib {

enum class MacroProperty { YoungModulus, PoissonRatio, CompressiveStrength, TensileStrength };
/// A micro-parameter the multi-property calibration adjusts (a stage's unknowns). Not the study's
/// calib::study::MicroParameter (study/parameter.hpp: any material field a study can vary, by name).
enum class CalibratedParameter {
  Modulus,          ///< E_c = E_bar [Pa], contacts and bonds together (platen modulus kept in ratio)
  StiffnessRatio,   ///< kn/ks = kn_bar/ks_bar, contacts and bonds together
  TensileStrength,  ///< sigma_c [Pa] alone
  Cohesion,         ///< c [Pa] alone
  StrengthScale     ///< sigma_c [Pa] with c scaled along (c / sigma_c kept)
};
/// Deprecated name of CalibratedParameter (kept for code outside demcal; it clashed with calib::study::MicroParameter).
using MicroParameter = CalibratedParameter;
[[nodiscard]] std::string_view to_string(MacroProperty p);   ///< young_modulus|poisson_ratio|ucs|tensile_strength
[[nodiscard]] std::string_view to_string(CalibratedParameter p);  ///< modulus|stiffness_ratio|tensile_strength|cohesion|strength_scale
[[nodiscard]] std::string_view unit_of(MacroProperty p);     ///< "Pa" or "1"
[[nodiscard]] std::string_view unit_of(CalibratedParameter p);

/// The value of a micro-parameter in a material, and a material with it set.
[[nodiscard]] double get_parameter(const dem::MaterialParams& m, CalibratedParameter p);
[[nodiscard]] dem::MaterialParams set_parameter(dem::MaterialParams m, CalibratedParameter p, double value);

/// d ln(property) / d ln(parameter) of the prior model (step 2 above).
[[nodiscard]] double prior_elasticity(MacroProperty property, CalibratedParameter parameter);

/// What to fit; a property without a value is not a target.
struct PropertyTargets {
  std::optional<double> young_modulus_pa, poisson_ratio, ucs_pa, tensile_pa;
  double young_tolerance = 0.02;     ///< relative, on E
  double poisson_tolerance = 0.05;   ///< relative, on nu (nu ~ 0.2: +- 0.01)
  double strength_tolerance = 0.02;  ///< relative, on the UCS and sigma_t
  [[nodiscard]] std::optional<double> value(MacroProperty p) const;
  [[nodiscard]] double tolerance(MacroProperty p) const;
};

/// One stage: its free micro-parameters and its target properties (as many as parameters).
struct StageSpec {
  std::string name;  ///< "stiffness" | "strength" | "joint"
  std::vector<CalibratedParameter> parameters;
  std::vector<MacroProperty> properties;
};

/// The stages for these targets, in order (stiffness before strength); empty stages are left out.
[[nodiscard]] std::vector<StageSpec> plan_stages(const PropertyTargets& targets);

/// How one evaluation is run.
struct PropertySpec {
  dem::Mix mix;
  std::size_t seeds = 3;               ///< K packings per test and evaluation
  std::uint64_t first_seed = 1;
  dem::GenesisOptions genesis;         ///< the UCS specimen (also the direct-tension specimen); its
                                       ///< `contact` makes the packing (not the trial material's)
  dem::MaterialParams material;        ///< the start micro-parameters
  dem::lab::UniaxialOptions uniaxial;
  LabTest tensile_test = LabTest::DirectTension;  ///< DirectTension (same packings as the UCS) or Brazilian
  dem::lab::BrazilianOptions brazilian;
  dem::lab::DirectTensionOptions tension;
  std::filesystem::path cache_dir;     ///< packing cache; empty: genesis at every run
  Backend backend = Backend::Dem;
  StandInLaw standin;

  /// The Brazilian disc: a cylinder of the UCS specimen's width, half as thick, same resolution
  /// per volume (target particles scaled by the volume ratio when the UCS genesis names a count).
  [[nodiscard]] dem::GenesisOptions disc_genesis() const;
  /// The K UCS tasks at `trial`, then (with_tensile) the K tensile tasks.
  [[nodiscard]] std::vector<UcsTask> tasks(const dem::MaterialParams& trial, bool with_tensile) const;
  [[nodiscard]] std::vector<std::string> validate() const;
};

/// The four macro-properties (NaN: not measured).
struct MacroValues {
  double young_modulus_pa = 0.0, poisson_ratio = 0.0, ucs_pa = 0.0, tensile_pa = 0.0;
  [[nodiscard]] double value(MacroProperty p) const;
};

/// One evaluation: the stage's micro-parameters and the mean macro-properties over the K runs.
struct PropertyEvaluation : MacroValues {
  std::size_t stage = 0;               ///< index into PropertyCalibrationResult::stages
  std::size_t index = 0;               ///< 1-based within the stage
  std::string step;                    ///< "start" | "start (earlier evaluation)" (runs 0) | "prior Newton" | "fitted Newton" (joint) | "Broyden" | "cobyla"
  std::vector<double> parameters;      ///< the stage's parameters, SI
  dem::MaterialParams material;
  std::vector<double> rel_errors;      ///< per stage property: simulated / target - 1 (NaN: no usable run)
  std::size_t runs = 0, ok_runs = 0;
  double wall_seconds = 0.0;
  std::string messages;                ///< failed runs, "ucs seed 2: ..." joined with "; "
  bool within_tolerance = false;       ///< every stage property within its tolerance
};

struct StageResult {
  StageSpec spec;
  bool converged = false;
  std::string status;                  ///< "converged" | "evaluation budget spent" | NLopt's end | failure
  std::size_t evaluations = 0, runs = 0;
  double wall_seconds = 0.0;
  std::vector<double> start, best;     ///< parameters, SI
  std::size_t best_evaluation = 0;     ///< index into PropertyCalibrationResult::evaluations
  /// d ln(property_i) / d ln(parameter_j), least squares over the stage's usable evaluations (row
  /// major, properties x parameters); empty with fewer than n + 1 of them. Its condition number says
  /// how well the parameters are identified from these properties (1: independent; large: nearly
  /// the same direction).
  std::vector<double> jacobian;
  double jacobian_condition = 0.0;     ///< NaN when no Jacobian
};

struct PropertyCalibrationOptions {
  PropertySpec spec;
  PropertyTargets targets;
  std::size_t max_evaluations = 12;    ///< per stage
  double bounds_factor = 10.0;         ///< every parameter within [start / f, start * f]
  std::function<void(const PropertyEvaluation&, const StageSpec&)> on_evaluation;
  std::function<void(const StageSpec&, std::size_t seed_index, const UcsOutcome&)> on_run;
  [[nodiscard]] std::vector<std::string> validate() const;
};

/// MacroValues: the properties at `material` (the last stage's best evaluation; NaN where its tests
/// did not measure them).
struct PropertyCalibrationResult : MacroValues {
  std::string mix;
  PropertyTargets targets;
  dem::MaterialParams start_material, material;  ///< material: the calibrated micro-parameters
  std::vector<StageResult> stages;
  std::vector<PropertyEvaluation> evaluations;   ///< all stages, in order
  bool converged = false;              ///< every stage converged and every target within tolerance at `material`
  std::size_t total_evaluations = 0, total_runs = 0, failed_runs = 0;
  double wall_seconds = 0.0;
  [[nodiscard]] double rel_error(MacroProperty p) const;  ///< each target's error at `material`; NaN if not a target or not measured
};

/// Runs the stages. InputError for invalid options; failed DEM runs are data.
[[nodiscard]] PropertyCalibrationResult calibrate_properties(const PropertyCalibrationOptions& options,
                                                             Executor& executor);

}  // namespace calib

namespace calib {

/// HDF5 record of a multi-property calibration (layout "demcal/properties/1", README "HDF5 layout"),
/// written to a temporary and renamed (nothing half-written). Attributes on the root: schema, mix,
/// converged, totals, targets (target_<property> and tolerance_<property>; NaN: not a target) and the
/// result (<property> at the calibrated material, rel_error_<property>). Groups:
///   /material_start, /material  attributes: modulus_pa, stiffness_ratio, tensile_strength_pa, cohesion_pa
///   /stages/<i>                 attributes: name, parameters, properties (comma-separated), converged,
///                               status, evaluations, runs, wall_seconds, jacobian_condition;
///                               datasets: start, best (SI), jacobian (properties x parameters, if fitted)
///   /evaluations                one row per evaluation: stage, index, step (strings), modulus_pa,
///                               stiffness_ratio, tensile_strength_pa, cohesion_pa (the trial material),
///                               young_modulus_pa, poisson_ratio, ucs_pa, tensile_pa (NaN: not measured),
///                               runs, ok_runs, within_tolerance, wall_seconds
/// InputError when the file cannot be written.
void write_properties_h5(const std::filesystem::path& path, const PropertyCalibrationResult& result,
                         const std::string& command_line);

}  // namespace calib
