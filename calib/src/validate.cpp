// SPDX-License-Identifier: MIT
// `demcal validate`: the calibrated DEM against lab values per property and mix, and the residual
// analysis of discover over mix descriptors and micro-parameters (validate.hpp).
#include "calib/validate.hpp"
#include "dem/text.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dem/csv.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/schema_h5.hpp"
#include "dem/schema/records.hpp"
#include "estimator/dataset.hpp"
#include "estimator/descriptors.hpp"

namespace calib {
namespace {

using nlohmann::json;
constexpr double kMPa = 1e6, kGPa = 1e9;

std::size_t index_of(LabProperty p) { return static_cast<std::size_t>(p); }

// SI per unit of the lab column.
double unit_of(LabProperty p) {
  switch (p) {
    case LabProperty::Young: return kGPa;
    case LabProperty::Poisson: return 1.0;
    default: return kMPa;
  }
}

std::string unit_name(LabProperty p) {
  switch (p) {
    case LabProperty::Young: return "GPa";
    case LabProperty::Poisson: return "-";
    default: return "MPa";
  }
}

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

constexpr dem::text::PercentStyle kPct{1, "n/a"};
using dem::text::pct;

// The DEM value of a property from one outcome of its test.
double dem_value(LabProperty p, const UcsOutcome& o) {
  switch (p) {
    case LabProperty::Young: return o.young_modulus_pa;
    case LabProperty::Poisson: return o.poisson_ratio;
    default: return o.peak_stress_pa;
  }
}

json errors_json(const estimator::ErrorSummary& e) {
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return {{"free_parameters", e.free_parameters},
          {"mean_abs_rel_error", e.mean_abs_rel_error},
          {"max_abs_rel_error", e.max_abs_rel_error},
          {"loo_mean_abs_rel_error", opt(e.loo_mean_abs_rel_error)},
          {"loo_max_abs_rel_error", opt(e.loo_max_abs_rel_error)},
          {"loo_rows", e.loo_rows}};
}

json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::string_view to_string(LabProperty p) {
  switch (p) {
    case LabProperty::Compressive: return "fc";
    case LabProperty::Tensile: return "tensile";
    case LabProperty::Splitting: return "splitting";
    case LabProperty::Flexural: return "flexural";
    case LabProperty::Young: return "young";
    case LabProperty::Poisson: return "poisson";
  }
  return "?";
}

std::string_view column_of(LabProperty p) {
  switch (p) {
    case LabProperty::Compressive: return "fc_mpa";
    case LabProperty::Tensile: return "tensile_mpa";
    case LabProperty::Splitting: return "splitting_mpa";
    case LabProperty::Flexural: return "flexural_mpa";
    case LabProperty::Young: return "young_gpa";
    case LabProperty::Poisson: return "poisson";
  }
  return "?";
}

LabTest test_of(LabProperty p) {
  switch (p) {
    case LabProperty::Tensile: return LabTest::DirectTension;
    case LabProperty::Splitting: return LabTest::Brazilian;
    case LabProperty::Flexural: return LabTest::Bending;
    default: return LabTest::Uniaxial;
  }
}

LabTable load_lab_table(const std::filesystem::path& path) {
  const dem::CsvTable t = dem::read_csv(path);
  LabTable lab;
  lab.source = path;
  auto mix_col = t.column("mix");
  if (!mix_col) mix_col = t.column("name");
  if (!mix_col)
    throw dem::InputError(dem::location(path, t.header_line, "mix") + ": the lab table needs a 'mix' (or 'name') column");
  std::vector<std::optional<std::size_t>> cols;
  bool any = false;
  for (const LabProperty p : kLabProperties) {
    cols.push_back(t.column(column_of(p)));
    any = any || cols.back().has_value();
  }
  if (!any)
    throw dem::InputError(dem::location(path, t.header_line) +
                          ": no property column (fc_mpa, tensile_mpa, splitting_mpa, flexural_mpa, young_gpa, poisson)");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    LabRow row;
    row.mix = t.text(r, *mix_col);
    row.line = t.line_numbers[r];
    if (row.mix.find_first_not_of(" \t") == std::string::npos) t.fail(r, *mix_col, "empty mix name");
    for (const auto& other : lab.rows)
      if (other.mix == row.mix)
        t.fail(r, *mix_col, "mix '" + row.mix + "' already given on line " + std::to_string(other.line));
    for (std::size_t k = 0; k < kLabProperties.size(); ++k) {
      if (!cols[k]) continue;
      const std::string& s = t.text(r, *cols[k]);
      if (s.find_first_not_of(" \t") == std::string::npos) continue;  // not measured
      const double v = t.positive(r, *cols[k]);
      if (kLabProperties[k] == LabProperty::Poisson && !(v < 0.5)) t.fail(r, *cols[k], "Poisson's ratio must be < 0.5");
      row.value[k] = v * unit_of(kLabProperties[k]);
    }
    lab.rows.push_back(std::move(row));
  }
  return lab;
}

std::vector<std::string> ValidateSpec::validate() const {
  std::vector<std::string> e;
  if (lab.rows.empty()) e.push_back("lab table: no rows");
  if (mixes.size() != lab.rows.size() || pb_strength_pa.size() != lab.rows.size())
    e.push_back("one mix and one sigma_pb per lab row");
  if (!mix_materials.empty() && mix_materials.size() != lab.rows.size()) e.push_back("one material per lab row, or none");
  for (std::size_t i = 0; i < mix_materials.size(); ++i)
    if (mix_materials[i].bond_model != material.bond_model)
      e.push_back("mix " + std::to_string(i + 1) + ": another bond model than the configuration's");
  if (bond_model != dem::bond::to_string(material.bond_model))
    e.push_back("bond_model '" + bond_model + "' is not the material's (" + std::string(dem::bond::to_string(material.bond_model)) + ")");
  for (std::size_t i = 0; i < mixes.size() && i < pb_strength_pa.size() && (mix_materials.empty() || i < mix_materials.size());
       ++i) {
    for (auto& m : batch_problems(mixes[i], seeds, dem::with_bond_strength(material_of(i), pb_strength_pa[i]), genesis))
      e.push_back(mixes[i].name + ": " + m);
    if (!(pb_strength_pa[i] > 0.0)) e.push_back(mixes[i].name + ": sigma_pb must be > 0");
  }
  for (auto& m : beam.validate()) e.push_back("beam: " + m);
  return e;
}

std::vector<UcsTask> ValidateSpec::tasks() const {
  std::vector<UcsTask> out;
  for (std::size_t i = 0; i < lab.rows.size(); ++i) {
    std::vector<LabTest> tests;
    for (std::size_t k = 0; k < kLabProperties.size(); ++k)
      if (lab.rows[i].value[k]) {
        const LabTest t = test_of(kLabProperties[k]);
        if (std::find(tests.begin(), tests.end(), t) == tests.end()) tests.push_back(t);
      }
    for (const LabTest test : tests) {
      UcsTask t = task_for_mix(mixes[i]);
      t.genesis = genesis;
      t.material = dem::with_bond_strength(material_of(i), pb_strength_pa[i]);  // the bond model passes through
      t.test = test;
      t.cache_dir = cache_dir;
      t.backend = backend;
      if (backend == Backend::StandIn) t.standin = standin_for_mix(mixes[i], pb_strength_pa[i]);
      if (test == LabTest::Brazilian) {  // a disc D x D/2 of the cube's particle size
        const double v0 = genesis.geometry.volume_m3();
        t.genesis.geometry.shape = dem::Shape::Cylinder;
        t.genesis.geometry.height_m = 0.5 * t.genesis.geometry.width_m;
        if (t.genesis.target_particles)
          *t.genesis.target_particles = std::max(2.0, *t.genesis.target_particles * t.genesis.geometry.volume_m3() / v0);
      }
      if (test == LabTest::Bending) {
        const double v0 = genesis.geometry.volume_m3();
        t.genesis.geometry = beam;
        if (t.genesis.target_particles)
          *t.genesis.target_particles = std::max(2.0, *t.genesis.target_particles * beam.volume_m3() / v0);
        t.bending.layout = dem::lab::BendingLayout::ThreePoint;
      }
      for (UcsTask& x : seeded_tasks(t, first_seed, seeds)) out.push_back(std::move(x));
    }
  }
  return out;
}

ValidateReport run_validation(const ValidateSpec& spec, Executor& executor, const TaskDone& on_done) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto problems = spec.validate();
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
    throw dem::InputError("validate: " + all);
  }
  ValidateReport rep;
  rep.pb_source = spec.pb_source;
  rep.bond_model = spec.bond_model;
  rep.resolution = std::string(dem::to_string(spec.genesis.resolution));
  rep.seeds = spec.seeds;
  rep.tasks = spec.tasks();
  rep.outcomes = executor.run(rep.tasks, on_done);

  for (const LabProperty p : kLabProperties) {
    for (std::size_t i = 0; i < spec.lab.rows.size(); ++i) {
      const auto& lab = spec.lab.rows[i].value[index_of(p)];
      if (!lab) continue;
      Comparison c;
      c.property = p;
      c.mix = spec.mixes[i].name;
      c.lab = *lab;
      std::vector<double> v;
      for (std::size_t k = 0; k < rep.tasks.size(); ++k) {
        if (rep.tasks[k].mix != c.mix || rep.tasks[k].test != test_of(p)) continue;
        const UcsOutcome& o = rep.outcomes[k];
        const double x = dem_value(p, o);
        if (o.ok && std::isfinite(x) && x > 0.0) v.push_back(x);
        else ++c.failed;
      }
      c.runs = v.size();
      if (!v.empty()) {
        for (const double x : v) c.dem += x / static_cast<double>(v.size());
        double ss = 0.0;
        for (const double x : v) ss += (x - c.dem) * (x - c.dem);
        c.dem_sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
      } else {
        c.dem = std::nan("");
      }
      rep.comparisons.push_back(c);
    }
  }

  for (const LabProperty p : kLabProperties) {
    PropertyAnalysis a;
    a.property = p;
    std::vector<double> r;
    for (const auto& c : rep.comparisons)
      if (c.property == p && c.runs > 0) {
        a.mixes.push_back(c.mix);
        r.push_back(std::log(c.ratio()));
      }
    if (a.mixes.empty()) continue;
    if (a.mixes.size() < 4) {
      a.note = std::to_string(a.mixes.size()) + " mix(es) with a DEM value: at least 4 are needed for the residual analysis";
    } else {
      try {
        const estimator::Dataset d =
            estimator::with_grading_descriptors(estimator::parse_dataset(analysis_csv(spec, rep, p), "validate/" +
                                                                         std::string(to_string(p))))
                .data;
        a.search = estimator::search_residuals(d, r, spec.search);
      } catch (const dem::InputError& e) {
        a.note = std::string("no residual analysis: ") + e.what();
      }
    }
    rep.analyses.push_back(std::move(a));
  }
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::string analysis_csv(const ValidateSpec& spec, const ValidateReport& rep, LabProperty p) {
  std::ostringstream csv;
  csv.precision(12);
  std::vector<std::string> fraction_names;
  if (!spec.mixes.empty())
    for (const auto& f : spec.mixes.front().fractions) {
      std::ostringstream n;
      n << "frac_" << f.lower_m * 1e3 << "_" << f.upper_m * 1e3;
      fraction_names.push_back(n.str());
    }
  // The base-model columns are not candidates in discover; their copies are.
  csv << "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa,sigma_pb_mpa,lab_fc_mpa,mix_density_kg_m3,"
         "mix_aggregate,mix_grading,bond_model";
  // Per-mix micro-parameters as candidates; a column equal to an earlier one in every mix (E_c = E_bar = E*
  // when a calibration moves them together) adds no candidate and is left out.
  std::vector<std::string> keys;
  for (const auto& k : spec.mix_material_keys) {
    auto same = [&](const std::string& other) {
      for (std::size_t i = 0; i < spec.mixes.size(); ++i)
        if (dem::schema::get_material_value(spec.material_of(i), k) != dem::schema::get_material_value(spec.material_of(i), other))
          return false;
      return true;
    };
    if (std::none_of(keys.begin(), keys.end(), same)) keys.push_back(k);
  }
  for (const auto& k : keys) {
    std::string column = k;
    std::replace(column.begin(), column.end(), '.', '_');
    csv << ',' << column;
  }
  for (const auto& n : fraction_names) csv << ',' << n;
  csv << '\n';
  for (const auto& c : rep.comparisons) {
    if (c.property != p || c.runs == 0) continue;
    std::size_t i = 0;
    while (spec.mixes[i].name != c.mix) ++i;
    const dem::Mix& m = spec.mixes[i];
    const auto& fc = spec.lab.rows[i].value[index_of(LabProperty::Compressive)];
    const double fc_mpa = (fc ? *fc : m.fc_pa) / kMPa;
    csv << m.name << ',' << dem::to_string(m.aggregate) << ',' << dem::to_string(m.grading) << ',' << m.density_kg_m3
        << ',' << fc_mpa << ',' << spec.pb_strength_pa[i] / kMPa << ',' << spec.pb_strength_pa[i] / kMPa << ',' << fc_mpa
        << ',' << m.density_kg_m3 << ',' << dem::to_string(m.aggregate) << ',' << dem::to_string(m.grading) << ','
        << spec.bond_model;
    for (const auto& k : keys) csv << ',' << dem::schema::get_material_value(spec.material_of(i), k).value_or(std::nan(""));
    // The mix's fractions in the first mix's sieve layout (0 where it has none).
    for (const auto& f0 : spec.mixes.front().fractions) {
      double share = 0.0;
      for (const auto& f : m.fractions)
        if (std::abs(f.lower_m - f0.lower_m) < 1e-9 && std::abs(f.upper_m - f0.upper_m) < 1e-9) share = f.mass_percent;
      csv << ',' << share;
    }
    csv << '\n';
  }
  return csv.str();
}

std::string validation_text(const ValidateReport& r) {
  std::ostringstream os;
  os << "DEM vs lab: sigma_pb from " << r.pb_source << "; bond model " << r.bond_model << "; resolution " << r.resolution
     << "; " << r.seeds << " seed(s) per test; " << r.outcomes.size() << " runs in " << num(r.wall_seconds, 3) << " s\n\n";
  os << "| property | mix | lab | DEM | DEM sd | DEM/lab | runs |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.comparisons) {
    const double u = unit_of(c.property);
    os << "| " << to_string(c.property) << " (" << unit_name(c.property) << ") | " << c.mix << " | " << num(c.lab / u)
       << " | " << num(c.dem / u) << " | " << num(c.dem_sd / u, 2) << " | " << num(c.ratio(), 3) << " | " << c.runs
       << (c.failed ? " (" + std::to_string(c.failed) + " failed)" : "") << " |\n";
  }
  for (const auto& a : r.analyses) {
    os << "\nResidual analysis of " << to_string(a.property) << ": r = ln(DEM/lab) over " << a.mixes.size() << " mixes\n";
    if (!a.search) {
      os << a.note << '\n';
      continue;
    }
    const auto& s = *a.search;
    const auto& cands = s.candidates.candidates;
    os << "| model | free params | mean |err| % | max |err| % | LOO mean % |\n|---|---|---|---|---|\n";
    auto line = [&](const std::string& label, const estimator::ErrorSummary& e) {
      os << "| " << label << " | " << e.free_parameters << " | " << pct(e.mean_abs_rel_error, kPct) << " | "
         << pct(e.max_abs_rel_error, kPct) << " | "
         << (e.loo_mean_abs_rel_error ? pct(*e.loo_mean_abs_rel_error, kPct) : std::string("-")) << " |\n";
    };
    line("DEM as calibrated", s.raw);
    line("DEM x one scale " + num(s.scale, 3), s.scaled);
    line(s.added ? "DEM x scale x " + cands[*s.added].label() : "(no effect added)", s.with_effect);
    os << "best candidates (family-wise permutation p over " << s.step.permutations
       << (s.step.exact_permutations ? " orderings, exact" : " orderings") << "):\n";
    std::size_t shown = 0;
    for (const auto& sc : s.step.scores) {
      if (sc.status != estimator::CandidateStatus::Testable || sc.same_fit_as || shown == 5) continue;
      ++shown;
      std::string coef;
      for (const double v : sc.coefficient) coef += (coef.empty() ? "" : " ") + num(v, 3);
      os << "  " << cands[sc.candidate].label() << ": coef " << coef << ", p_F " << num(sc.p_f, 3) << ", p perm "
         << num(sc.p_adjusted, 3) << ", LOO gain " << pct(sc.loo_gain, kPct) << " %\n";
    }
    os << s.step.decision << '\n';
    if (!s.step.ambiguity.empty()) os << "AMBIGUOUS: " << s.step.ambiguity << '\n';
    for (const auto& rv : s.step.rivals) os << "  rival " << cands[rv.candidate].label() << ": " << rv.advice << '\n';
  }
  return os.str();
}

std::string validation_json(const ValidateReport& r) {
  json j;
  j["sigma_pb_source"] = r.pb_source;
  j["bond_model"] = r.bond_model;
  j["resolution"] = r.resolution;
  j["seeds"] = r.seeds;
  j["runs"] = r.outcomes.size();
  j["wall_seconds"] = r.wall_seconds;
  json comps = json::array();
  for (const auto& c : r.comparisons) {
    const double u = unit_of(c.property);
    comps.push_back({{"property", std::string(to_string(c.property))},
                     {"unit", unit_name(c.property)},
                     {"mix", c.mix},
                     {"lab", c.lab / u},
                     {"dem", jnum(c.dem / u)},
                     {"dem_sd", jnum(c.dem_sd / u)},
                     {"ratio", jnum(c.ratio())},
                     {"runs", c.runs},
                     {"failed", c.failed}});
  }
  j["comparisons"] = comps;
  json an = json::array();
  for (const auto& a : r.analyses) {
    json x = {{"property", std::string(to_string(a.property))}, {"mixes", a.mixes}, {"note", a.note}};
    if (a.search) {
      const auto& s = *a.search;
      const auto& cands = s.candidates.candidates;
      x["raw"] = errors_json(s.raw);
      x["scaled"] = errors_json(s.scaled);
      x["with_effect"] = errors_json(s.with_effect);
      x["scale"] = s.scale;
      x["added"] = s.added ? json(cands[*s.added].label()) : json(nullptr);
      x["decision"] = s.step.decision;
      x["permutations"] = s.step.permutations;
      x["ambiguity"] = s.step.ambiguity;
      json list = json::array();
      for (const auto& sc : s.step.scores)
        list.push_back({{"label", cands[sc.candidate].label()},
                        {"column", cands[sc.candidate].column},
                        {"status", std::string(estimator::to_string(sc.status))},
                        {"p_f", jnum(sc.p_f)},
                        {"p_adjusted", jnum(sc.p_adjusted)},
                        {"loo_gain", jnum(sc.loo_gain)},
                        {"coefficient", sc.coefficient}});
      x["candidates"] = list;
      json rivals = json::array();
      for (const auto& rv : s.step.rivals)
        rivals.push_back({{"label", cands[rv.candidate].label()}, {"t", jnum(rv.t)}, {"advice", rv.advice}});
      x["rivals"] = rivals;
    }
    an.push_back(x);
  }
  j["analyses"] = an;
  return j.dump(2);
}

void write_validation_h5(const std::filesystem::path& path, const ValidateReport& r, const std::string& command_line) {
  namespace h5 = dem::h5;
  h5::AtomicPath out(path);
  {
    const h5::Handle f = h5::create_file(out.tmp());
    const hid_t id = f.id();
    dem::io::write_root_attrs(id, "demcal/validate/1", command_line);
    h5::write_attr(id, "sigma_pb_source", r.pb_source);
    h5::write_attr(id, "bond_model", r.bond_model);
    h5::write_attr(id, "resolution", r.resolution);
    h5::write_attr(id, "seeds", static_cast<std::int64_t>(r.seeds));
    h5::write_attr(id, "wall_seconds", r.wall_seconds);
    {
      const h5::Handle g = h5::create_group(id, "comparisons");
      std::vector<std::string> prop, mix;
      std::vector<double> lab, dem, sd, ratio;
      std::vector<std::int64_t> runs;
      for (const auto& c : r.comparisons) {
        prop.emplace_back(to_string(c.property));
        mix.push_back(c.mix);
        lab.push_back(c.lab);
        dem.push_back(c.dem);
        sd.push_back(c.dem_sd);
        ratio.push_back(c.ratio());
        runs.push_back(static_cast<std::int64_t>(c.runs));
      }
      h5::write_strings(g.id(), "property", prop);
      h5::write_strings(g.id(), "mix", mix);
      h5::write_vector(g.id(), "lab", lab, "SI (Pa; 1 for poisson)");
      h5::write_vector(g.id(), "dem", dem, "SI (Pa; 1 for poisson)");
      h5::write_vector(g.id(), "dem_sd", sd, "SI (Pa; 1 for poisson)");
      h5::write_vector(g.id(), "ratio", ratio, "1");
      h5::write_vector(g.id(), "runs", runs, "");
    }
    const h5::Handle g = h5::create_group(id, "analyses");
    for (const auto& a : r.analyses) {
      const h5::Handle p = h5::create_group(g.id(), std::string(to_string(a.property)));
      h5::write_strings(p.id(), "mixes", a.mixes);
      h5::write_attr(p.id(), "note", a.note);
      if (!a.search) continue;
      const auto& s = *a.search;
      h5::write_attr(p.id(), "scale", s.scale);
      h5::write_attr(p.id(), "decision", s.step.decision);
      h5::write_attr(p.id(), "added", s.added ? s.candidates.candidates[*s.added].label() : std::string());
      h5::write_attr(p.id(), "ambiguity", s.step.ambiguity);
      h5::write_attr(p.id(), "raw_mean_abs_rel_error", s.raw.mean_abs_rel_error);
      h5::write_attr(p.id(), "scaled_mean_abs_rel_error", s.scaled.mean_abs_rel_error);
      h5::write_attr(p.id(), "with_effect_mean_abs_rel_error", s.with_effect.mean_abs_rel_error);
      h5::write_attr(p.id(), "scaled_loo_mean_abs_rel_error", s.scaled.loo_mean_abs_rel_error.value_or(std::nan("")));
      h5::write_attr(p.id(), "with_effect_loo_mean_abs_rel_error",
                     s.with_effect.loo_mean_abs_rel_error.value_or(std::nan("")));
    }
  }
  out.commit();
}

}  // namespace calib
