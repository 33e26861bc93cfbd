// SPDX-License-Identifier: MIT
/// `demcal validate`: the calibrated DEM through the lab tests that have measured values, DEM vs
/// lab per property and mix, and the residual analysis of discover over the mix descriptors and
/// micro-parameters (calib/validate.hpp). Progress per run on stderr; text, or one JSON object with
/// --json, on stdout; an HDF5 record with --h5.
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "../commands.hpp"
#include "../output.hpp"
#include "calib/executor.hpp"
#include "calib/validate.hpp"
#include "dem/config.hpp"
#include "dem/csv.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/mix.hpp"
#include "dem/schema/records.hpp"
#include "estimator/model.hpp"

namespace demcal::cli {
namespace {

struct ValidateArgs {
  std::vector<std::string> properties;
  std::string lab, mixes, calibrated, config, h5, resolution = "coarse", backend = "dem", cache_dir;
  double particles = 0;
  std::size_t seeds = 1, permutations = 999;
  std::uint64_t first_seed = 1;
  int threads = 0;
  bool json = false, class_effects = false;
  std::string command_line;
};

/// What a calibrated CSV gives per mix: sigma_pb and, in columns named by the TOML name of a material
/// parameter ("flat_joint.cohesion_mpa", "flat_joint.effective_modulus_gpa"), the micro-parameters the
/// calibration moved besides it.
struct Calibrated {
  std::vector<double> pb_pa;
  std::vector<dem::MaterialParams> materials;  ///< empty without material columns
  std::vector<std::string> keys;               ///< the material columns
};

// Every number checked with file, line and column; a dotted column that names no parameter is an error.
Calibrated read_calibrated(const std::filesystem::path& path, const std::vector<dem::Mix>& mixes,
                           const dem::MaterialParams& base) {
  const dem::CsvTable t = dem::read_csv(path);
  auto name = t.column("name");
  if (!name) name = t.column("mix");
  if (!name) throw dem::InputError(dem::location(path, t.header_line, "name") + ": --calibrated needs a name (or mix) column");
  const std::size_t pb = t.require_column("pb_strength_mpa");
  std::vector<std::size_t> material_cols;
  Calibrated out;
  std::set<std::string> sections;  // the TOML sections of the material: contact, bond, flat_joint, wall, test
  auto add = [&](auto table) {
    for (const auto& f : table) sections.insert(std::string(f.section()));
  };
  add(dem::schema::contact_fields());
  add(dem::schema::bond_fields());
  add(dem::schema::flat_joint_fields());
  add(dem::schema::wall_fields());
  add(dem::schema::material_fields());
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::size_t dot = t.header[c].find('.');
    // other columns (aggregate, frac_0.5_4, notes) are not read
    if (dot == std::string::npos || !sections.count(t.header[c].substr(0, dot))) continue;
    dem::MaterialParams probe = base;
    if (!dem::schema::set_material_value(probe, t.header[c], 1.0))
      throw dem::InputError(dem::location(path, t.header_line, t.header[c]) +
                            ": no material parameter of this name (a [section] key of the configuration, e.g. "
                            "flat_joint.cohesion_mpa; see docs/configuration.md)");
    material_cols.push_back(c);
    out.keys.push_back(t.header[c]);
  }
  for (const auto& m : mixes) {
    std::optional<std::size_t> row;
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      if (t.text(r, *name) == m.name) row = r;
    if (!row) throw dem::InputError(dem::location(path, 0) + ": --calibrated has no row for mix '" + m.name + "'");
    out.pb_pa.push_back(t.positive(*row, pb) * 1e6);
    if (material_cols.empty()) continue;
    dem::MaterialParams mat = dem::with_bond_strength(base, out.pb_pa.back());  // the row's own c/sigma ratio below
    for (std::size_t c : material_cols)
      if (const auto why = dem::schema::set_material_value(mat, t.header[c], t.number(*row, c)); why && !why->empty())
        t.fail(*row, c, *why);
    for (const auto& problem : mat.validate()) t.fail(*row, material_cols.front(), problem);
    out.materials.push_back(mat);
  }
  return out;
}

int run(const ValidateArgs& a) {
  calib::ValidateSpec s;
  s.lab = calib::load_lab_table(a.lab);
  if (!a.properties.empty()) {  // compare only these (the others' values are dropped, their tests not run)
    for (std::size_t k = 0; k < calib::kLabProperties.size(); ++k) {
      bool keep = false;
      for (const auto& p : a.properties) keep = keep || p == calib::to_string(calib::kLabProperties[k]);
      if (!keep)
        for (auto& row : s.lab.rows) row.value[k].reset();
    }
  }
  const dem::MixTable table = dem::load_mix_table(a.mixes.empty() ? dem::bundled_mix_table() : std::filesystem::path(a.mixes));
  for (const auto& row : s.lab.rows) s.mixes.push_back(table.find(row.mix));
  if (a.calibrated.empty()) {
    // The estimator ([GyurkoNemes2018] Table 3) at the lab fc, or the mix table's fc when the lab gives none.
    for (std::size_t i = 0; i < s.mixes.size(); ++i) {
      const auto& m = s.mixes[i];
      const auto& fc = s.lab.rows[i].value[0];
      s.pb_strength_pa.push_back(estimator::predict_pb_pa(
          estimator::kPaperTable3, {m.aggregate, m.grading, m.density_kg_m3, fc ? *fc : m.fc_pa}));
    }
    s.pb_source = "the estimator (Gyurko & Nemes 2018 Table 3) at the lab fc";
  }
  const dem::SimulationConfig cfg = a.config.empty() ? dem::default_simulation_config() : dem::load_simulation_config(a.config);
  s.material = cfg.material;
  s.bond_model = std::string(dem::bond::to_string(cfg.material.bond_model));
  if (!a.calibrated.empty()) {
    Calibrated c = read_calibrated(a.calibrated, s.mixes, cfg.material);
    s.pb_strength_pa = std::move(c.pb_pa);
    s.mix_materials = std::move(c.materials);
    s.mix_material_keys = std::move(c.keys);
    s.pb_source = a.calibrated;
  }
  s.genesis = cfg.genesis;
  s.genesis.resolution = *dem::parse_resolution(a.resolution);
  if (a.particles > 0) s.genesis.target_particles = a.particles;
  s.seeds = a.seeds;
  s.first_seed = a.first_seed;
  s.backend = *calib::parse_backend(a.backend);
  s.search.permutations = a.permutations;
  s.search.class_effects = a.class_effects;
  if (!a.h5.empty()) dem::h5::AtomicPath probe(a.h5);  // fail early on an unwritable output
  const auto out_dir = a.h5.empty() ? std::filesystem::path(".") : std::filesystem::path(a.h5).parent_path();
  s.cache_dir = a.cache_dir.empty() ? (out_dir.empty() ? std::filesystem::path(".") : out_dir) / ".demcal_cache"
                                    : std::filesystem::path(a.cache_dir);
  const auto tasks = s.tasks();
  std::mutex io;
  std::size_t done = 0;
  const auto on_done = [&](std::size_t k, const calib::UcsOutcome& o) {
    std::lock_guard lock(io);
    std::cerr << "[" << ++done << "/" << tasks.size() << "] " << tasks[k].mix << " " << calib::to_string(o.test)
              << ": " << (o.ok ? fixed(o.peak_stress_pa / 1e6, 3) + " MPa" : "failed: " + o.message) << ", "
              << o.particles << " particles, " << fixed(o.wall_seconds, 1) << " s\n";
  };
  calib::LocalExecutor executor(a.threads > 0 ? a.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  const calib::ValidateReport r = calib::run_validation(s, executor, on_done);
  if (!a.h5.empty()) calib::write_validation_h5(a.h5, r, a.command_line);
  if (a.json) std::cout << calib::validation_json(r) << '\n';
  else std::cout << calib::validation_text(r);
  return 0;
}

}  // namespace

void add_validate_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<ValidateArgs>();
  auto* cmd = app.add_subcommand(
      "validate", "Run the calibrated DEM through the lab tests with measured values; DEM vs lab and its residual analysis");
  cmd->add_option("lab", a->lab, "lab CSV: mix and any of fc_mpa, tensile_mpa, splitting_mpa, flexural_mpa, young_gpa, poisson")
      ->required();
  cmd->add_option("--properties", a->properties, "only these: fc,tensile,splitting,flexural,young,poisson (default: all given)")
      ->delimiter(',')
      ->check(CLI::IsMember({"fc", "tensile", "splitting", "flexural", "young", "poisson"}));
  cmd->add_option("--mixes", a->mixes, "mix table with the gradings and densities (default: bundled Gyurko & Nemes 2018 Table 1-2)");
  cmd->add_option("--calibrated", a->calibrated,
                  "CSV with name,pb_strength_mpa per mix (e.g. datasets/dem_table2_coarse.csv), and any micro-parameter the "
                  "calibration moved per mix as a column named section.key (flat_joint.cohesion_mpa); default: the estimator");
  cmd->add_option("--config", a->config, "TOML configuration: the material (bond model and micro-parameters) and genesis");
  cmd->add_option("--resolution", a->resolution, "coarse|normal|fine (default coarse)")
      ->check(CLI::IsMember({"coarse", "normal", "fine"}));
  cmd->add_option("--particles", a->particles, "particles per 150 mm cube (overrides --resolution)");
  cmd->add_option("--seeds", a->seeds, "packings per test and mix (default 1)")->check(CLI::Range(1, 100));
  cmd->add_option("--first-seed", a->first_seed, "first packing seed (default 1)");
  cmd->add_option("--backend", a->backend, "dem (default) or standin")->check(CLI::IsMember({"dem", "standin"}));
  cmd->add_option("--cache-dir", a->cache_dir, "packing cache folder (default: .demcal_cache next to the output)");
  cmd->add_option("--threads", a->threads, "runs at once (default: all cores)")->check(CLI::Range(0, 1024));
  cmd->add_option("--permutations", a->permutations, "Monte Carlo permutations of the residual analysis")
      ->check(CLI::Range(19, 1000000));
  cmd->add_flag("--class-effects", a->class_effects, "also search effects confined to one class");
  cmd->add_option("--h5", a->h5, "write the record (demcal/validate/1) to this HDF5 file");
  cmd->add_flag("--json", a->json, "print exactly one JSON object to stdout");
  cmd->callback([a, cmd, &ctx] {
    a->command_line = "demcal validate";
    for (const CLI::Option* opt : cmd->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      a->command_line += " " + opt->get_name();
      for (const auto& v : opt->results()) a->command_line += " \"" + v + "\"";
    }
    ctx.exit_code = run(*a);
  });
}

}  // namespace demcal::cli
