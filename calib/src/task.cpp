// SPDX-License-Identifier: MIT
#include "calib/task.hpp"
#include "calib/task_fields.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

#include "dem/error.hpp"
#include "dem/file_lock.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/packing_io.hpp"
#include "dem/lab/lab_tests.hpp"
#include "dem/random.hpp"
#include "dem/schema/json.hpp"
#include "dem/schema/records.hpp"
#include "dem/units.hpp"
#include "dem/validate.hpp"

namespace calib {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ---- JSON of the core's option structs (every field; keep in step with the headers) ----

json fractions_json(const std::vector<dem::SieveFraction>& fr) {
  json a = json::array();
  for (const auto& f : fr) a.push_back({{"lower_m", f.lower_m}, {"upper_m", f.upper_m}, {"mass_percent", f.mass_percent}});
  return a;
}

std::vector<dem::SieveFraction> fractions_from(const json& a) {
  std::vector<dem::SieveFraction> fr;
  for (const auto& f : a) fr.push_back({f.at("lower_m").get<double>(), f.at("upper_m").get<double>(),
                                        f.at("mass_percent").get<double>()});
  return fr;
}

// The option structs by their field tables (dem/schema/records.hpp): every field, SI keys.

json material_json(const dem::MaterialParams& m) {
  json j = dem::schema::to_json(dem::schema::material_fields(), m);
  dem::schema::to_json(dem::schema::contact_fields(), m.contact, j);
  dem::schema::to_json(dem::schema::bond_fields(), m.bond, j);
  dem::schema::to_json(dem::schema::flat_joint_fields(), m.flat_joint, j);
  dem::schema::to_json(dem::schema::wall_fields(), m.wall, j);
  return j;
}

dem::MaterialParams material_from(const json& j) {
  dem::MaterialParams m;
  dem::schema::from_json(dem::schema::material_fields(), j, m, "task JSON material");  // bond_model may be absent
  dem::schema::from_json(dem::schema::contact_fields(), j, m.contact, "task JSON material");
  dem::schema::from_json(dem::schema::bond_fields(), j, m.bond, "task JSON material");
  // Task files written before the bond-model registry have no flat_joint object: the defaults.
  if (j.contains("flat_joint")) dem::schema::from_json(dem::schema::flat_joint_fields(), j, m.flat_joint, "task JSON material");
  dem::schema::from_json(dem::schema::wall_fields(), j, m.wall, "task JSON material");
  return m;
}

json genesis_json(const dem::GenesisOptions& g) {
  json j = dem::schema::to_json(dem::schema::genesis_fields(), g);
  dem::schema::to_json(dem::schema::contact_fields(), g.contact, j);
  return j;
}

dem::GenesisOptions genesis_from(const json& j) {
  dem::GenesisOptions g;
  dem::schema::from_json(dem::schema::genesis_fields(), j, g, "task JSON genesis");
  dem::schema::from_json(dem::schema::contact_fields(), j, g.contact, "task JSON genesis");
  return g;
}

template <class R>
json options_json(dem::schema::Table<R> table, const R& r) {
  return dem::schema::to_json(table, r);
}

template <class R>
R options_from(dem::schema::Table<R> table, const json& j, const char* where) {
  R r;
  dem::schema::from_json(table, j, r, where);
  return r;
}

json uniaxial_json(const dem::lab::UniaxialOptions& u) { return options_json(dem::schema::uniaxial_option_fields(), u); }

LabTest lab_test_from(const json& j) {
  const auto t = parse_lab_test(j.get<std::string>());
  if (!t) throw dem::InputError("task JSON: unknown test '" + j.get<std::string>() + "'");
  return *t;
}

json standin_json(const StandInLaw& s) { return dem::schema::to_json(standin_fields(), s); }

StandInLaw standin_from(const json& j) {
  StandInLaw s;
  dem::schema::from_json(standin_fields(), j, s, "task JSON standin");
  return s;
}

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json parse(std::string_view text, const char* what) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw dem::InputError(std::string(what) + " JSON: " + e.what());
  }
}

// ---- packings ----

// Synthetic packing of the stand-in: `n` spheres at random places in the vessel.
dem::Packing standin_packing(const UcsTask& t) {
  dem::Packing p;
  p.geometry = t.genesis.geometry;
  p.box_max_m = {p.geometry.width_m, p.geometry.width_m, p.geometry.height_m};
  p.seed = t.genesis.seed;
  dem::Rng rng(t.genesis.seed, "standin-packing");
  const double r = 0.05 * p.geometry.width_m;
  for (int i = 0; i < t.standin.particles; ++i) {
    p.position_m.push_back({rng.uniform(r, p.box_max_m.x - r), rng.uniform(r, p.box_max_m.y - r),
                            rng.uniform(r, p.box_max_m.z - r)});
    p.radius_m.push_back(r * rng.uniform(0.5, 1.0));
  }
  p.vessel_volume_m3 = p.geometry.volume_m3();
  for (double ri : p.radius_m) p.solid_volume_m3 += 4.0 / 3.0 * dem::units::kPi * ri * ri * ri;
  p.porosity = 1.0 - p.solid_volume_m3 / p.vessel_volume_m3;
  p.key = task_packing_key(t);
  return p;
}

// The stand-in's per-packing factor u in [-1, 1]: a fixed function of the stored geometry, so a
// packing read back from the cache gives exactly the strength of the freshly made one.
double standin_packing_factor(const dem::Packing& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.position_m.size(); ++i)
    s += p.position_m[i].x * 1.3 + p.position_m[i].y * 0.7 + p.position_m[i].z * 1.1 + p.radius_m[i];
  const double frac = s / p.geometry.width_m * 7.0 - std::floor(s / p.geometry.width_m * 7.0);
  return 2.0 * frac - 1.0;
}

struct PackingLookup {
  dem::Packing packing;
  bool from_cache = false;
  double genesis_seconds = 0.0;
  std::string warning;
};

// Reads the packing from the cache, or makes it and stores it (atomically) for the next run.
// A cache file that cannot be read (corrupt, other key) is regenerated and replaced.
PackingLookup find_or_make_packing(const UcsTask& t, int threads) {
  PackingLookup out;
  const std::string key = task_packing_key(t);
  std::filesystem::path file;
  std::optional<dem::FileLock> lock;  // two runs on one cache: the second waits, then reads the packing
  if (!t.cache_dir.empty()) {
    file = dem::io::packing_cache_path(t.cache_dir, t.mix, key);
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    try {
      lock.emplace(file, "cached packing");
    } catch (const dem::ResourceError& e) {  // an unwritable cache: run uncached, as before
      out.warning = std::string("cache not locked: ") + e.what();
    }
    if (std::filesystem::exists(file, ec)) {
      try {
        out.packing = dem::io::load_packing(file, key);
        out.from_cache = true;
        return out;
      } catch (const std::exception& e) {
        out.warning = std::string("unreadable cached packing regenerated: ") + e.what();
      }
    }
  }
  // Genesis is deterministic, so a failure would repeat at every evaluation: it is cached too.
  const std::filesystem::path failed = file.empty() ? file : std::filesystem::path(file.string() + ".failed");
  if (!failed.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(failed, ec)) {
      std::ifstream in(failed);
      std::string why((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      throw dem::RunError(why + " (genesis failed before; remove " + failed.string() + " to retry)");
    }
  }
  const auto t0 = Clock::now();
  try {
    if (t.backend == Backend::StandIn) {
      if (t.standin.fail_genesis_seed != 0 && t.standin.fail_genesis_seed == t.genesis.seed)
        throw dem::RunError("stand-in: genesis failed (fail_genesis_seed)");
      out.packing = standin_packing(t);
    } else {
      dem::GenesisOptions g = t.genesis;
      g.threads = threads;
      g.progress = nullptr;
      out.packing = dem::generate_packing(t.fractions, g);
    }
  } catch (const dem::RunError& e) {
    if (!failed.empty()) {
      try {
        std::filesystem::create_directories(t.cache_dir);
        dem::h5::AtomicPath marker(failed);
        { std::ofstream(marker.tmp()) << e.what(); }
        marker.commit();
      } catch (const std::exception&) {
        // not cached: the next evaluation tries again
      }
    }
    throw;
  }
  out.genesis_seconds = seconds_since(t0);
  out.packing.wall_seconds = out.genesis_seconds;
  if (!file.empty()) {
    try {
      std::filesystem::create_directories(t.cache_dir);
      dem::io::save_packing(out.packing, file, t.mix);
    } catch (const std::exception& e) {
      out.warning += (out.warning.empty() ? "" : "; ") + std::string("packing not cached: ") + e.what();
    }
  }
  return out;
}

// The stand-in laws (StandInLaw in task.hpp).
void run_standin(const UcsTask& t, const dem::Packing& packing, UcsOutcome& out) {
  const StandInLaw& law = t.standin;
  const auto& b = t.material.bond;
  if (law.delay_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(law.delay_s));
  if (b.tensile_strength_pa < law.fail_below_pa) {
    out.ok = false;
    out.message = "stand-in: simulated divergence (sigma_pb below fail_below_pa)";
    return;
  }
  const double f = 1.0 + law.packing_spread * standin_packing_factor(packing);
  const double bond_ratio = b.tensile_strength_pa / law.reference_bond_pa;
  const double strength = std::pow(bond_ratio, law.exponent);
  const double rho = b.cohesion_pa / b.tensile_strength_pa / law.reference_cohesion_ratio;
  const double kappa = b.stiffness_ratio / law.reference_stiffness_ratio;
  // The compressive law for a test whose strength is compressive, else the tensile one; E and nu
  // where the test's result has them.
  dem::lab::visit(t.test, [&]<class T>() {
    const auto results = T::result_fields();
    if (T::compressive)
      out.peak_stress_pa = law.reference_peak_pa * strength * std::pow(rho, law.cohesion_exponent) *
                           std::pow(kappa, law.ucs_stiffness_exponent) * f;
    else
      out.peak_stress_pa = law.reference_tensile_pa * strength * std::pow(rho, law.tensile_cohesion_exponent) * f;
    if (dem::schema::find(results, "young_modulus_pa"))
      out.young_modulus_pa = law.reference_young_pa * (b.effective_modulus_pa / law.reference_modulus_pa) *
                             std::pow(kappa, law.young_ratio_exponent) * f;
    if (dem::schema::find(results, "poisson_ratio"))
      out.poisson_ratio = law.reference_poisson * std::pow(kappa, law.poisson_ratio_exponent) *
                          std::pow(bond_ratio, law.poisson_strength_exponent) *
                          std::pow(rho, law.poisson_cohesion_exponent) * f;
  });
  out.ok = std::isfinite(out.peak_stress_pa) && out.peak_stress_pa > 0.0 && std::isfinite(out.young_modulus_pa);
  out.peak_found = out.ok;
  if (!out.ok) out.message = "stand-in: non-finite strength";
}

// Copies what every lab result has (ok, message, counts) into the outcome.
template <class Result>
void copy_common(const Result& r, double strength_pa, UcsOutcome& out) {
  out.ok = r.ok && std::isfinite(strength_pa) && strength_pa > 0.0;
  out.message = r.message;
  if (r.ok && !out.ok) out.message = "no positive peak stress (" + std::to_string(strength_pa) + " Pa)";
  out.peak_stress_pa = strength_pa;
  out.peak_found = r.peak_found;
  out.particles = r.particles;
  out.bonds = r.bonds;
  out.broken_tension = r.broken_tension;
  out.broken_shear = r.broken_shear;
  out.steps = r.steps;
}

/// Every k-th point of a curve (and the last), at most kOutcomeCurvePoints.
void keep_curve(const std::vector<double>& x, const std::vector<double>& y, UcsOutcome& out) {
  const std::size_t n = std::min(x.size(), y.size());
  const std::size_t every = n > kOutcomeCurvePoints ? (n + kOutcomeCurvePoints - 2) / (kOutcomeCurvePoints - 1) : 1;
  for (std::size_t i = 0; i < n; i += every) {
    out.curve_x.push_back(x[i]);
    out.curve_y.push_back(y[i]);
  }
  if (n > 0 && (n - 1) % every != 0) {
    out.curve_x.push_back(x[n - 1]);
    out.curve_y.push_back(y[n - 1]);
  }
}

/// Runs the task's test T on the DEM and fills the outcome from its result, through its traits
/// and result fields (dem/lab/lab_tests.hpp).
template <class T>
void run_dem(const UcsTask& t, const dem::Packing& packing, int threads, UcsOutcome& out) {
  typename T::Options o = t.*T::member;
  o.threads = threads;
  o.progress = nullptr;
  o.keep_final_state = false;
  const typename T::Result r = T::run(packing, t.density_kg_m3, t.material, o);
  copy_common(r, dem::lab::strength_pa<T>(r), out);
  out.strain_at_peak = T::nominal_strain_at_peak(r);
  const auto results = T::result_fields();
  if (dem::schema::find(results, "young_modulus_pa"))
    out.young_modulus_pa = dem::lab::field_value(results, "young_modulus_pa", r);
  if (dem::schema::find(results, "poisson_ratio")) out.poisson_ratio = dem::lab::field_value(results, "poisson_ratio", r);
  if (T::axes.in_outcome) keep_curve(dem::lab::curve_column<T>(r, T::axes.x), dem::lab::curve_column<T>(r, T::axes.y), out);
}

}  // namespace

std::optional<Backend> parse_backend(std::string_view s) {
  if (s == "dem") return Backend::Dem;
  if (s == "standin") return Backend::StandIn;
  return std::nullopt;
}

std::string_view to_string(Backend b) { return b == Backend::Dem ? "dem" : "standin"; }

std::vector<std::string> StandInLaw::validate() const {
  std::vector<std::string> e;
  auto positive = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0)) e.push_back(std::string("standin.") + name + " = " + std::to_string(v) + " must be > 0");
  };
  positive("reference_bond_pa", reference_bond_pa);
  positive("reference_peak_pa", reference_peak_pa);
  positive("exponent", exponent);
  positive("reference_cohesion_ratio", reference_cohesion_ratio);
  positive("reference_tensile_pa", reference_tensile_pa);
  positive("reference_modulus_pa", reference_modulus_pa);
  positive("reference_stiffness_ratio", reference_stiffness_ratio);
  positive("reference_young_pa", reference_young_pa);
  positive("reference_poisson", reference_poisson);
  for (const auto& [name, v] : {std::pair<const char*, double>{"cohesion_exponent", cohesion_exponent},
                                {"tensile_cohesion_exponent", tensile_cohesion_exponent},
                                {"young_ratio_exponent", young_ratio_exponent},
                                {"poisson_ratio_exponent", poisson_ratio_exponent},
                                {"poisson_strength_exponent", poisson_strength_exponent},
                                {"poisson_cohesion_exponent", poisson_cohesion_exponent},
                                {"ucs_stiffness_exponent", ucs_stiffness_exponent}})
    if (!(std::isfinite(v) && std::fabs(v) <= 5.0)) e.push_back(std::string("standin.") + name + " must be in [-5, 5]");
  if (!(packing_spread >= 0.0 && packing_spread <= 0.5))
    e.push_back("standin.packing_spread = " + std::to_string(packing_spread) + " outside [0, 0.5]");
  if (!(fail_below_pa >= 0.0)) e.push_back("standin.fail_below_pa must be >= 0");
  if (!(delay_s >= 0.0 && delay_s < 3600.0)) e.push_back("standin.delay_s outside [0, 3600)");
  if (particles < 1) e.push_back("standin.particles must be >= 1");
  return e;
}

StandInLaw standin_for_mix(const dem::Mix& mix, double fallback_pb_pa) {
  StandInLaw s;
  s.reference_bond_pa = mix.pb_strength_pa.value_or(fallback_pb_pa);
  s.reference_peak_pa = mix.fc_pa;
  return s;
}

std::vector<std::string> batch_problems(const dem::Mix& mix, std::size_t seeds, const dem::MaterialParams& material,
                                        const dem::GenesisOptions& genesis) {
  std::vector<std::string> e;
  if (mix.fractions.empty()) e.push_back("mix '" + mix.name + "' has no grading");
  if (!(std::isfinite(mix.density_kg_m3) && mix.density_kg_m3 > 0.0))
    e.push_back("mix density = " + std::to_string(mix.density_kg_m3) + " kg/m^3 must be > 0");
  if (seeds < 1 || seeds > 1000) e.push_back("seeds = " + std::to_string(seeds) + " outside [1, 1000]");
  for (auto& m : material.validate()) e.push_back("material: " + m);
  if (!(genesis.geometry.width_m > 0.0 && genesis.geometry.height_m > 0.0)) e.push_back("specimen size must be > 0");
  if (genesis.target_particles && !(*genesis.target_particles >= 2.0)) e.push_back("target particles must be >= 2");
  return e;
}

UcsTask task_for_mix(const dem::Mix& mix) {
  UcsTask t;
  t.mix = mix.name;
  t.fractions = mix.fractions;
  t.density_kg_m3 = mix.density_kg_m3;
  return t;
}

std::vector<UcsTask> seeded_tasks(const UcsTask& prototype, std::uint64_t first_seed, std::size_t count) {
  dem::validate::seed_span(first_seed, count, "first seed");
  std::vector<UcsTask> out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    UcsTask t = prototype;
    t.genesis.seed = first_seed + k;
    t.genesis.threads = 1;
    t.genesis.progress = nullptr;
    dem::lab::for_each_test([&]<class T>() {
      auto& o = t.*T::member;
      o.bond_seed = first_seed + k;
      o.threads = 1;
      o.progress = nullptr;
    });
    out.push_back(std::move(t));
  }
  return out;
}

std::string task_packing_key(const UcsTask& t) {
  const std::string key = dem::packing_key(t.fractions, t.genesis);
  if (t.backend == Backend::Dem) return key;
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx",
                static_cast<unsigned long long>(dem::stream_id("standin|" + key + "|" + std::to_string(t.standin.particles))));
  return std::string("s") + (buf + 1);  // 16 characters, starting with 's' (never a hex digit)
}

UcsOutcome run_lab_task(const UcsTask& t, int threads) {
  const auto t0 = Clock::now();
  UcsOutcome out;
  try {
    PackingLookup found = find_or_make_packing(t, threads);
    out.packing_key = found.packing.key;
    out.packing_from_cache = found.from_cache;
    out.genesis_seconds = found.genesis_seconds;
    out.packing_genesis_seconds = found.packing.wall_seconds;
    out.particles = found.packing.radius_m.size();
    const auto t1 = Clock::now();
    out.test = t.test;
    if (t.backend == Backend::StandIn) {
      run_standin(t, found.packing, out);
    } else {
      dem::lab::visit(t.test, [&]<class T>() { run_dem<T>(t, found.packing, threads, out); });
    }
    out.ucs_seconds = seconds_since(t1);
    if (!found.warning.empty()) out.message += (out.message.empty() ? "" : "; ") + found.warning;
  } catch (const dem::RunError& e) {  // numerical failure: a penalised trial; anything else propagates
    out.ok = false;
    out.message = e.what();
  }
  out.wall_seconds = seconds_since(t0);
  return out;
}

std::string to_json(const UcsTask& t) {
  json j{{"mix", t.mix},
               {"fractions", fractions_json(t.fractions)},
               {"density_kg_m3", t.density_kg_m3},
               {"genesis", genesis_json(t.genesis)},
               {"material", material_json(t.material)},
               {"test", std::string(to_string(t.test))},
               {"cache_dir", t.cache_dir.string()},
               {"backend", std::string(to_string(t.backend))},
               {"standin", standin_json(t.standin)}};
  // One object of options per lab test, named as in the registry ("uniaxial", "brazilian", ...).
  dem::lab::for_each_test([&]<class T>() {
    j[std::string(dem::lab::info(T::test).name)] = options_json(T::option_fields(), t.*T::member);
  });
  return dump(j);
}

UcsTask task_from_json(std::string_view text) {
  const json j = parse(text, "task");
  try {
    UcsTask t;
    t.mix = j.at("mix");
    t.fractions = fractions_from(j.at("fractions"));
    t.density_kg_m3 = j.at("density_kg_m3");
    t.genesis = genesis_from(j.at("genesis"));
    t.material = material_from(j.at("material"));
    t.test = lab_test_from(j.at("test"));
    dem::lab::for_each_test([&]<class T>() {  // a test newer than the file: its defaults
      const std::string name(dem::lab::info(T::test).name);
      if (j.contains(name)) t.*T::member = options_from(T::option_fields(), j.at(name), ("task JSON " + name).c_str());
    });
    t.cache_dir = j.at("cache_dir").get<std::string>();
    const auto b = parse_backend(j.at("backend").get<std::string>());
    if (!b) throw dem::InputError("task JSON: unknown backend");
    t.backend = *b;
    t.standin = standin_from(j.at("standin"));
    return t;
  } catch (const json::exception& e) {
    throw dem::InputError(std::string("task JSON: ") + e.what());
  }
}

std::string to_json(const UcsOutcome& o) {
  json j = dem::schema::to_json(outcome_fields(), o);
  j["curve_x"] = o.curve_x;
  j["curve_y"] = o.curve_y;
  return dump(j);
}

UcsOutcome outcome_from_json(std::string_view text) {
  const json j = parse(text, "outcome");
  try {
    UcsOutcome o;
    dem::schema::from_json(outcome_fields(), j, o, "outcome JSON");
    if (j.contains("curve_x")) o.curve_x = j.at("curve_x").get<std::vector<double>>();
    if (j.contains("curve_y")) o.curve_y = j.at("curve_y").get<std::vector<double>>();
    return o;
  } catch (const json::exception& e) {
    throw dem::InputError(std::string("outcome JSON: ") + e.what());
  }
}

std::string canonical_json(const dem::MaterialParams& m) { return dump(material_json(m)); }
std::string canonical_json(const dem::GenesisOptions& g) { return dump(genesis_json(g)); }
std::string canonical_json(const dem::lab::UniaxialOptions& u) { return dump(uniaxial_json(u)); }

}  // namespace calib
