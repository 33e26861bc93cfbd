// SPDX-License-Identifier: MIT
#include "calib/study/runs.hpp"

#include <cmath>
#include <mutex>
#include <set>

#include "dem/error.hpp"

namespace calib::study {
namespace {

struct MeanSdev {
  double mean = 0.0, sdev = 0.0;
};

// Two-pass sample mean and standard deviation in a fixed order (bit-identical for the same inputs).
MeanSdev mean_sdev(const std::vector<double>& v) {
  if (v.empty()) return {std::nan(""), std::nan("")};
  double s = 0.0;
  for (double x : v) s += x;
  const double mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return {mean, std::nan("")};  // a sample sdev needs two values: undefined, not 0
  double q = 0.0;
  for (double x : v) q += (x - mean) * (x - mean);
  return {mean, std::sqrt(q / static_cast<double>(v.size() - 1))};
}

}  // namespace

std::vector<UcsTask> StudyBase::tasks(const dem::MaterialParams& m, const dem::GenesisOptions& g) const {
  UcsTask t = task_for_mix(mix);
  t.genesis = g;
  t.material = m;
  t.uniaxial = uniaxial;
  t.cache_dir = cache_dir;
  t.backend = Backend::Dem;
  return seeded_tasks(t, first_seed, seeds);
}

std::vector<std::string> StudyBase::validate() const { return batch_problems(mix, seeds, material, genesis); }

PointStats summarize(const std::vector<UcsOutcome>& runs, std::uint64_t first_seed) {
  PointStats s;
  s.runs = runs.size();
  std::vector<double> peak, strain, modulus, nu, particles, bonds, tension, shear;
  double broken_t = 0.0, broken_all = 0.0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const UcsOutcome& r = runs[k];
    if (!r.ok) {
      s.messages += (s.messages.empty() ? "" : "; ") + ("seed " + std::to_string(first_seed + k) + ": " + r.message);
      continue;
    }
    ++s.ok_runs;
    peak.push_back(r.peak_stress_pa);
    strain.push_back(r.strain_at_peak);
    modulus.push_back(r.young_modulus_pa);
    nu.push_back(r.poisson_ratio);
    particles.push_back(static_cast<double>(r.particles));
    bonds.push_back(static_cast<double>(r.bonds));
    tension.push_back(static_cast<double>(r.broken_tension));
    shear.push_back(static_cast<double>(r.broken_shear));
    broken_t += static_cast<double>(r.broken_tension);
    broken_all += static_cast<double>(r.broken_tension + r.broken_shear);
  }
  const auto p = mean_sdev(peak), e = mean_sdev(strain), m = mean_sdev(modulus);
  s.mean_peak_pa = p.mean;
  s.sdev_peak_pa = p.sdev;
  s.mean_strain_at_peak = e.mean;
  s.sdev_strain_at_peak = e.sdev;
  s.mean_young_modulus_pa = m.mean;
  s.sdev_young_modulus_pa = m.sdev;
  s.mean_poisson_ratio = mean_sdev(nu).mean;
  s.mean_particles = mean_sdev(particles).mean;
  s.mean_bonds = mean_sdev(bonds).mean;
  s.mean_broken_tension = mean_sdev(tension).mean;
  s.mean_broken_shear = mean_sdev(shear).mean;
  s.tension_fraction = broken_all > 0.0 ? broken_t / broken_all : std::nan("");
  return s;
}

std::vector<UcsOutcome> run_points(const std::vector<UcsTask>& tasks, const std::vector<std::string>& labels,
                                   Executor& executor, const RunProgress& progress) {
  DEM_ASSERT(labels.size() == tasks.size(), "one label per task");
  // Split: the first task of each packing (priming), then the rest.
  std::vector<std::size_t> first, rest;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const bool shares_cache = !tasks[i].cache_dir.empty();
    const std::string key = tasks[i].cache_dir.string() + "|" + task_packing_key(tasks[i]);
    if (!shares_cache || seen.insert(key).second)
      first.push_back(i);
    else
      rest.push_back(i);
  }
  std::vector<UcsOutcome> out(tasks.size());
  std::mutex m;
  std::size_t done = 0;
  for (const auto* part : {&first, &rest}) {
    if (part->empty()) continue;
    std::vector<UcsTask> batch;
    batch.reserve(part->size());
    for (std::size_t i : *part) batch.push_back(tasks[i]);
    const auto& index = *part;
    auto results = executor.run(batch, [&](std::size_t j, const UcsOutcome& o) {
      if (!progress) return;
      std::lock_guard lock(m);
      const std::size_t i = index[j];
      progress(RunReport{i, ++done, tasks.size(), &labels[i], &tasks[i], &o});
    });
    for (std::size_t j = 0; j < results.size(); ++j) out[index[j]] = std::move(results[j]);
  }
  return out;
}

std::size_t packings_generated(const std::vector<UcsOutcome>& runs) {
  std::size_t n = 0;
  for (const auto& r : runs) n += (r.genesis_seconds > 0.0 && !r.packing_from_cache) ? 1 : 0;
  return n;
}

std::size_t failed_count(const std::vector<UcsOutcome>& runs) {
  std::size_t n = 0;
  for (const auto& r : runs) n += r.ok ? 0 : 1;
  return n;
}

std::vector<UcsOutcome> point_runs(const std::vector<UcsOutcome>& runs, std::size_t i, std::size_t k) {
  return {runs.begin() + static_cast<std::ptrdiff_t>(i * k), runs.begin() + static_cast<std::ptrdiff_t>((i + 1) * k)};
}

void throw_if_invalid(const std::string& study, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string m = study + ":";
  for (const auto& p : problems) m += "\n  " + p;
  throw dem::InputError(m);
}

}  // namespace calib::study
