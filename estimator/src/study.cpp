// SPDX-License-Identifier: MIT
#include "estimator/study.hpp"

#include <algorithm>
#include <array>
#include <string_view>
#include <utility>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "dem/error.hpp"
#include "dem/random.hpp"
#include "estimator/discover.hpp"
#include "estimator/synthetic.hpp"

namespace estimator {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The weak-effect scenario: a factor that moves sigma_pb by 2-8 % over the covariate's range,
/// comparable to the 1-3 % noise.
constexpr double kWeakRatioMin = 1.02, kWeakRatioMax = 1.08;

double share(std::size_t part, std::size_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : kNaN;
}

struct ScenarioSpec {
  std::string name;
  bool table2 = false;
  std::optional<EffectForm> form;  // unset: null
  bool weak = false;               // factor max/min 1.02-1.08 instead of ratio_min-ratio_max
  bool in_class = false;           // the factor acts in one class only (kClassChoices)
};

/// The classes a class-restricted hidden effect is planted in: gravel and crushed are 3/7 of the rows
/// each (levels the base model carries), a cement type about 1/3 (a level it does not carry).
constexpr std::array<std::pair<std::string_view, std::string_view>, 5> kClassChoices = {{
    {"aggregate", "gravel"}, {"aggregate", "crushed"}, {"cement_type", "CEM I"}, {"cement_type", "CEM II"},
    {"cement_type", "CEM III"}}};

ScenarioResult run_scenario(const ScenarioSpec& spec, const StudyOptions& o) {
  ScenarioResult res;
  res.name = spec.name;
  res.hidden = spec.form.has_value();
  res.draws = o.draws;
  res.min_rows = spec.table2 ? 7 : o.min_rows;
  res.max_rows = spec.table2 ? 7 : o.max_rows;
  std::ostringstream d;
  d << (spec.table2 ? "the seven Table 2 mixes" : std::to_string(o.min_rows) + "-" + std::to_string(o.max_rows) + " rows")
    << ", noise " << 100 * o.noise_min << "-" << 100 * o.noise_max << " %, ";
  const double ratio_min = spec.weak ? kWeakRatioMin : o.ratio_min;
  const double ratio_max = spec.weak ? kWeakRatioMax : o.ratio_max;
  if (spec.form)
    d << "hidden " << to_string(*spec.form) << " on one of w_c_ratio, age_days, specimen_mm, cement_kg_m3 (factor max/min "
      << ratio_min << "-" << ratio_max << ")"
      << (spec.in_class ? " inside one class: aggregate gravel|crushed or cement_type CEM I|II|III" : "");
  else
    d << "no hidden effect";
  res.description = d.str();

  for (std::size_t draw = 0; draw < o.draws; ++draw) {
    const std::uint64_t seed = o.seed + draw;
    dem::Rng rng(seed, "estimator/study/" + spec.name);
    SyntheticOptions so;
    so.seed = seed;
    so.table2_design = spec.table2;
    so.rows = spec.table2 ? 7 : o.min_rows + static_cast<std::size_t>(rng.next() % (o.max_rows - o.min_rows + 1));
    so.noise = rng.uniform(o.noise_min, o.noise_max);
    if (spec.form) {
      const auto& cov = kSyntheticCovariates[static_cast<std::size_t>(rng.next() % kSyntheticCovariates.size())];
      const double ratio = rng.uniform(ratio_min, ratio_max);
      const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
      so.hidden = HiddenEffect{std::string(cov.name), *spec.form, sign * coefficient_for_ratio(cov, *spec.form, ratio)};
      if (spec.in_class) {
        const auto& [col, level] = kClassChoices[static_cast<std::size_t>(rng.next() % kClassChoices.size())];
        so.hidden->within = ClassRestriction{std::string(col), std::string(level)};
      }
    }
    const SyntheticTable t = make_synthetic(so);
    DiscoverOptions dopt;
    dopt.alpha = o.alpha;
    dopt.min_loo_gain = o.min_loo_gain;
    dopt.permutations = o.permutations;
    dopt.seed = seed;
    dopt.class_effects = o.class_effects;
    dopt.refit_loo = false;  // the closed form is exact for this model (checked in the tests)
    const DiscoverReport r = discover(t.data, dopt);

    res.before_mean += r.before.mean_abs_rel_error;
    res.after_mean += r.after.mean_abs_rel_error;
    res.before_loo_mean += r.before.loo_mean_abs_rel_error.value_or(kNaN);
    res.after_loo_mean += r.after.loo_mean_abs_rel_error.value_or(kNaN);
    if (!r.effects.empty()) ++res.any_added;
    for (const auto& sc : r.steps.front().scores)
      if (sc.status == CandidateStatus::Testable && sc.p_adjusted <= o.alpha) {
        ++res.significant;
        break;
      }
    bool found = false, wrong = false;
    for (const auto& e : r.effects) {
      if (so.hidden && e.candidate.column == so.hidden->column) {
        found = true;
        const ClassRestriction* w = e.candidate.within();
        const bool same_class = so.hidden->within ? w && w->column == so.hidden->within->column &&
                                                        w->level == so.hidden->within->level
                                                  : !w;
        if (same_class) ++res.right_class;
        if (e.candidate.form == so.hidden->form && same_class) {
          ++res.right_form;
          res.recovered.push_back({so.hidden->coefficient, e.coefficient[0], e.ci95[0][0], e.ci95[0][1]});
        }
      } else {
        wrong = true;
        ++res.wrong_columns[e.candidate.column];
      }
    }
    if (found) ++res.detected;
    if (wrong) ++res.wrong_column;
  }
  const double n = static_cast<double>(o.draws);
  res.before_mean /= n;
  res.after_mean /= n;
  res.before_loo_mean /= n;
  res.after_loo_mean /= n;
  return res;
}

}  // namespace

double ScenarioResult::any_added_rate() const { return share(any_added, draws); }
double ScenarioResult::significant_rate() const { return share(significant, draws); }
double ScenarioResult::detection_rate() const { return hidden ? share(detected, draws) : kNaN; }
double ScenarioResult::wrong_column_rate() const { return share(wrong_column, draws); }
double ScenarioResult::right_form_rate() const { return share(right_form, detected); }
double ScenarioResult::right_class_rate() const { return share(right_class, detected); }

double ScenarioResult::coefficient_ratio_mean() const {
  if (recovered.empty()) return kNaN;
  double s = 0.0;
  for (const auto& r : recovered) s += r.estimate / r.truth;
  return s / static_cast<double>(recovered.size());
}

double ScenarioResult::coefficient_abs_rel_error_mean() const {
  if (recovered.empty()) return kNaN;
  double s = 0.0;
  for (const auto& r : recovered) s += std::abs(r.estimate - r.truth) / std::abs(r.truth);
  return s / static_cast<double>(recovered.size());
}

double ScenarioResult::ci95_coverage() const {
  std::size_t in = 0;
  for (const auto& r : recovered)
    if (r.ci_low <= r.truth && r.truth <= r.ci_high) ++in;
  return share(in, recovered.size());
}

StudyReport run_study(const StudyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyReport rep;
  const std::vector<ScenarioSpec> specs = {
      {"power_law", false, EffectForm::PowerLaw},
      {"exponential", false, EffectForm::Exponential},
      {"power_law_weak", false, EffectForm::PowerLaw, true},
      {"null", false, std::nullopt},
      {"power_law_table2", true, EffectForm::PowerLaw},
      {"null_table2", true, std::nullopt},
      {"class_power_law", false, EffectForm::PowerLaw, false, true},
  };
  for (const auto& name : o.scenarios)
    if (std::none_of(specs.begin(), specs.end(), [&](const ScenarioSpec& s) { return s.name == name; })) {
      std::string known;
      for (const auto& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      throw dem::InputError("unknown study scenario '" + name + "' (" + known + ")");
    }
  for (const auto& s : specs) {
    if (!o.scenarios.empty() && std::find(o.scenarios.begin(), o.scenarios.end(), s.name) == o.scenarios.end()) continue;
    const auto t1 = std::chrono::steady_clock::now();
    rep.scenarios.push_back(run_scenario(s, o));
    if (o.progress) {
      std::ostringstream line;
      line << "scenario " << s.name << ": " << o.draws << " draws in "
           << std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() << " s";
      o.progress(line.str());
    }
  }
  rep.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace estimator
