// SPDX-License-Identifier: MIT
#include "calib/properties_report.hpp"

#include <cmath>

#include "dem/bond/registry.hpp"
#include "dem/text.hpp"
#include "dem/units.hpp"

namespace calib {
namespace {

using dem::text::fixed;
using dem::text::pct;
using dem::units::kGPa;
using dem::units::kMPa;
using nlohmann::json;

json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

constexpr MacroProperty kAll[] = {MacroProperty::YoungModulus, MacroProperty::PoissonRatio,
                                  MacroProperty::CompressiveStrength, MacroProperty::TensileStrength};

}  // namespace

std::string show(MacroProperty p, double v) {
  if (!std::isfinite(v)) return "n/a";
  switch (p) {
    case MacroProperty::YoungModulus: return fixed(v / kGPa, 2) + " GPa";
    case MacroProperty::PoissonRatio: return fixed(v, 3);
    default: return fixed(v / kMPa, 3) + " MPa";
  }
}

std::string show(CalibratedParameter p, double v) {
  switch (p) {
    case CalibratedParameter::Modulus: return fixed(v / kGPa, 2) + " GPa";
    case CalibratedParameter::StiffnessRatio: return fixed(v, 3);
    default: return fixed(v / kMPa, 3) + " MPa";
  }
}

json properties_report_json(const PropertyCalibrationResult& r, const PropertiesReportContext& c) {
  json stages = json::array();
  for (const auto& st : r.stages) {
    json params = json::array(), props = json::array();
    for (auto p : st.spec.parameters) params.push_back(std::string(to_string(p)));
    for (auto p : st.spec.properties) props.push_back(std::string(to_string(p)));
    json jac = json::array();
    for (double v : st.jacobian) jac.push_back(v);
    stages.push_back({{"name", st.spec.name}, {"parameters", params}, {"properties", props}, {"converged", st.converged},
                      {"status", st.status}, {"evaluations", st.evaluations}, {"runs", st.runs},
                      {"wall_seconds", st.wall_seconds}, {"start_si", st.start}, {"best_si", st.best},
                      {"jacobian", jac}, {"jacobian_condition", jnum(st.jacobian_condition)}});
  }
  json evals = json::array();
  for (const auto& e : r.evaluations)
    evals.push_back({{"stage", r.stages[e.stage].spec.name}, {"index", e.index}, {"step", e.step},
                     {"modulus_gpa", get_parameter(e.material, CalibratedParameter::Modulus) / kGPa},
                     {"stiffness_ratio", get_parameter(e.material, CalibratedParameter::StiffnessRatio)},
                     {"tensile_strength_mpa", get_parameter(e.material, CalibratedParameter::TensileStrength) / kMPa},
                     {"cohesion_mpa", get_parameter(e.material, CalibratedParameter::Cohesion) / kMPa},
                     {"young_modulus_gpa", jnum(e.young_modulus_pa / kGPa)}, {"poisson_ratio", jnum(e.poisson_ratio)},
                     {"ucs_mpa", jnum(e.ucs_pa / kMPa)}, {"tensile_mpa", jnum(e.tensile_pa / kMPa)},
                     {"runs", e.runs}, {"ok_runs", e.ok_runs}, {"within_tolerance", e.within_tolerance},
                     {"wall_seconds", e.wall_seconds}, {"messages", e.messages}});
  json targets = json::object();
  for (auto p : kAll)
    if (auto v = r.targets.value(p))
      targets[std::string(to_string(p))] = {{"target_si", *v}, {"simulated_si", jnum(r.value(p))},
                                            {"rel_error", jnum(r.rel_error(p))}, {"tolerance", r.targets.tolerance(p)}};
  const auto param = [&](CalibratedParameter p) { return get_parameter(r.material, p); };
  return {{"mix", r.mix},
          {"converged", r.converged},
          {"tensile_test", c.tensile_test},
          {"seeds", c.seeds},
          {"resolution", c.resolution},
          {"backend", c.backend},
          {"targets", targets},
          {"bond_model", std::string(dem::bond::to_string(r.material.bond_model))},
          {"modulus_gpa", param(CalibratedParameter::Modulus) / kGPa},
          {"stiffness_ratio", param(CalibratedParameter::StiffnessRatio)},
          {"tensile_strength_mpa", param(CalibratedParameter::TensileStrength) / kMPa},
          {"cohesion_mpa", param(CalibratedParameter::Cohesion) / kMPa},
          {"young_modulus_gpa", jnum(r.young_modulus_pa / kGPa)},
          {"poisson_ratio", jnum(r.poisson_ratio)},
          {"ucs_mpa", jnum(r.ucs_pa / kMPa)},
          {"tensile_mpa", jnum(r.tensile_pa / kMPa)},
          {"total_evaluations", r.total_evaluations},
          {"total_runs", r.total_runs},
          {"failed_runs", r.failed_runs},
          {"wall_seconds", r.wall_seconds},
          {"h5", c.h5},
          {"stages", stages},
          {"evaluations", evals}};
}

std::string properties_report_text(const PropertyCalibrationResult& r) {
  dem::text::TextTable st{{"stage", "parameters", "evaluations", "runs", "status", "wall s", "Jacobian cond."}, {}};
  for (const auto& x : r.stages) {
    std::string params;
    for (std::size_t j = 0; j < x.spec.parameters.size(); ++j)
      params += (j ? ", " : "") + std::string(to_string(x.spec.parameters[j])) + " " + show(x.spec.parameters[j], x.start[j]) +
                " -> " + show(x.spec.parameters[j], x.best[j]);
    st.rows.push_back({x.spec.name, params, std::to_string(x.evaluations), std::to_string(x.runs), x.status,
                       fixed(x.wall_seconds, 1), std::isfinite(x.jacobian_condition) ? fixed(x.jacobian_condition, 2) : "n/a"});
  }
  dem::text::TextTable pt{{"property", "target", "simulated", "error", "tolerance"}, {}};
  for (auto p : kAll)
    if (auto v = r.targets.value(p))
      pt.rows.push_back({std::string(to_string(p)), show(p, *v), show(p, r.value(p)), pct(r.rel_error(p), kSignedPercent),
                         fixed(100.0 * r.targets.tolerance(p), 1) + " %"});
  return r.mix + ": " + (r.converged ? "converged" : "NOT converged") + " after " + std::to_string(r.total_evaluations) +
         " evaluations (" + std::to_string(r.total_runs) + " runs, " + std::to_string(r.failed_runs) + " failed), " +
         fixed(r.wall_seconds, 1) + " s\n" + st.render() + pt.render();
}

}  // namespace calib
