// SPDX-License-Identifier: MIT
/// `demcal simulate`: genesis + uniaxial compression of one specimen of a bundled (or given) mix.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>

#include "../commands.hpp"
#include "../output.hpp"
#include "bending.hpp"
#include "dem/config.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/uniaxial_h5.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace demcal::cli {
namespace {

struct SimulateFlags {
  std::string config, mix, data, resolution, shape, h5, packing_out;
  std::string test = "uniaxial";
  double pb_strength_mpa = NAN, sdev_fraction = NAN, strain_rate = NAN, width_mm = NAN, height_mm = NAN;
  double depth_mm = NAN, void_diameter_mm = NAN, span_mm = NAN, roller_radius_mm = NAN, fibre_rate = NAN;
  int void_count = -1;
  double target_particles = NAN;
  long long seed = -1;
  int threads = 0;
  bool json = false, quiet = false;
  std::string command_line;
  std::set<std::string> given;  ///< numeric flags present on the command line (NaN is a value, not "absent")
  [[nodiscard]] bool has(const char* flag) const { return given.count(flag) > 0; }
};

std::string scientific(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*e", digits - 1, v);
  return buf;
}

double positive_flag(double v, const char* flag) {
  if (!std::isfinite(v) || !(v > 0.0))
    throw dem::InputError(std::string(flag) + ": " + std::to_string(v) + " must be a finite number > 0");
  return v;
}

// Prints progress to stderr at most about once a second.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet) {}
  void line(const std::string& s) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(1000)) return;
    last_ = now;
    std::cerr << s << std::endl;
  }

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point last_{};
};

int run_simulate(const SimulateFlags& f) {
  dem::SimulationConfig cfg = f.config.empty() ? dem::default_simulation_config() : dem::load_simulation_config(f.config);
  if (!f.mix.empty()) cfg.mix = f.mix;
  if (!f.data.empty()) cfg.data = f.data;
  if (!cfg.mix) throw dem::InputError("simulate: no mix given (--mix NAME or `mix = ...` in the config file)");
  const auto table = dem::load_mix_table(cfg.data.value_or(dem::bundled_mix_table()));
  const dem::Mix& mix = table.find(*cfg.mix);
  if (f.has("--pb-strength-mpa")) cfg.pb_strength_pa = positive_flag(f.pb_strength_mpa, "--pb-strength-mpa") * dem::units::kMPa;
  if (!cfg.pb_strength_pa) {
    if (!mix.pb_strength_pa)
      throw dem::InputError("simulate: mix \"" + mix.name + "\" has no pb_strength_mpa in " + table.source.string() +
                            "; give --pb-strength-mpa");
    cfg.pb_strength_pa = *mix.pb_strength_pa;
  }
  if (f.seed >= 0) cfg.seed = static_cast<std::uint64_t>(f.seed);
  if (!f.resolution.empty()) {
    const auto r = dem::parse_resolution(f.resolution);
    if (!r) throw dem::InputError("--resolution: '" + f.resolution + "' is not coarse|normal|fine");
    cfg.genesis.resolution = *r;
  }
  if (!f.shape.empty()) {
    const auto shape = dem::parse_shape(f.shape);
    if (!shape) throw dem::InputError("--shape: '" + f.shape + "' is not cube|cylinder|prism|hollow-block");
    cfg.genesis.geometry.shape = *shape;
  }
  dem::SpecimenGeometry& geo = cfg.genesis.geometry;
  if (f.has("--width-mm")) geo.width_m = positive_flag(f.width_mm, "--width-mm") * dem::units::kMillimetre;
  if (f.has("--height-mm")) geo.height_m = positive_flag(f.height_mm, "--height-mm") * dem::units::kMillimetre;
  if (f.has("--depth-mm")) geo.depth_m = positive_flag(f.depth_mm, "--depth-mm") * dem::units::kMillimetre;
  if (f.void_count != -1) {
    if (f.void_count < 1 || f.void_count > 3) throw dem::InputError("--void-count: " + std::to_string(f.void_count) + " is not 1, 2 or 3");
    geo.void_count = f.void_count;
  }
  if (f.has("--void-diameter-mm"))
    geo.void_diameter_m = positive_flag(f.void_diameter_mm, "--void-diameter-mm") * dem::units::kMillimetre;
  if ((f.has("--depth-mm") && geo.shape != dem::Shape::Prism && geo.shape != dem::Shape::HollowBlock) ||
      ((f.void_count != -1 || f.has("--void-diameter-mm")) && geo.shape != dem::Shape::HollowBlock))
    throw dem::InputError("--depth-mm needs --shape prism|hollow-block, --void-count/--void-diameter-mm need --shape hollow-block");
  if (auto e = geo.validate(); !e.empty()) throw dem::InputError("--shape " + std::string(dem::to_string(geo.shape)) + ": " + e.front());
  if (f.test != "uniaxial" && f.test != "bending3" && f.test != "bending4")
    throw dem::InputError("--test: '" + f.test + "' is not uniaxial|bending3|bending4");
  const bool bending = f.test == "bending3" || f.test == "bending4";
  dem::lab::BendingOptions bend;
  if (bending) {
    if (geo.shape != dem::Shape::Prism)
      throw dem::InputError("--test " + f.test + ": needs --shape prism (beam along x: --width-mm length, --depth-mm b, --height-mm h)");
    bend.layout = f.test == "bending3" ? dem::lab::BendingLayout::ThreePoint : dem::lab::BendingLayout::FourPoint;
    if (f.has("--span-mm")) bend.span_m = positive_flag(f.span_mm, "--span-mm") * dem::units::kMillimetre;
    if (f.has("--roller-radius-mm")) bend.roller_radius_m = positive_flag(f.roller_radius_mm, "--roller-radius-mm") * dem::units::kMillimetre;
    if (f.has("--fibre-strain-rate-per-s")) bend.fibre_strain_rate_per_s = positive_flag(f.fibre_rate, "--fibre-strain-rate-per-s");
    const double span = bend.span_m > 0.0 ? bend.span_m : 3.0 * geo.height_m;
    if (span + 2.0 * bend.roller_radius_m > geo.width_m)
      throw dem::InputError("--span-mm: span " + fixed(span * 1e3, 1) + " mm + 2 roller radii does not fit the beam length --width-mm " +
                            fixed(geo.width_m * 1e3, 1) + " mm");
  } else if (f.has("--span-mm") || f.has("--roller-radius-mm") || f.has("--fibre-strain-rate-per-s")) {
    throw dem::InputError("--span-mm/--roller-radius-mm/--fibre-strain-rate-per-s need --test bending3|bending4");
  }
  if (f.has("--target-particles")) cfg.genesis.target_particles = positive_flag(f.target_particles, "--target-particles");
  if (f.has("--sdev-fraction")) {
    if (!std::isfinite(f.sdev_fraction) || f.sdev_fraction < 0.0)
      throw dem::InputError("--sdev-fraction: must be a finite number >= 0");
    cfg.material.bond.tensile_sdev_fraction = cfg.material.bond.cohesion_sdev_fraction = f.sdev_fraction;
  }
  if (f.has("--strain-rate-per-s")) cfg.test.strain_rate_per_s = positive_flag(f.strain_rate, "--strain-rate-per-s");
  if (f.threads < 0) throw dem::InputError("--threads: must be >= 0");
  cfg.material = dem::with_bond_strength(cfg.material, *cfg.pb_strength_pa);
  if (cfg.cohesion_ratio) cfg.material.bond.cohesion_pa = *cfg.cohesion_ratio * *cfg.pb_strength_pa;
  cfg.material.require_valid();
  if (!f.h5.empty()) dem::h5::AtomicPath probe(f.h5);  // fail early on an unwritable output
  if (!f.packing_out.empty()) dem::h5::AtomicPath probe(f.packing_out);

  Progress progress(f.quiet);
  cfg.genesis.seed = cfg.seed;
  cfg.genesis.threads = f.threads;
  cfg.genesis.contact = cfg.material.contact;
  cfg.genesis.progress = [&](const std::string& stage, double frac) {
    progress.line("[genesis] " + stage + " " + fixed(100.0 * frac, 0) + " %");
  };
  const dem::Packing packing = dem::generate_packing(mix.fractions, cfg.genesis);
  if (!f.packing_out.empty()) {
    std::string text = "# demcal packing: x_m y_m z_m radius_m; vessel " + std::to_string(packing.box_min_m.x) + " " +
                       std::to_string(packing.box_min_m.y) + " " + std::to_string(packing.box_min_m.z) + " .. " +
                       std::to_string(packing.box_max_m.x) + " " + std::to_string(packing.box_max_m.y) + " " +
                       std::to_string(packing.box_max_m.z) + "\n";
    char line[160];
    for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
      std::snprintf(line, sizeof(line), "%.17g %.17g %.17g %.17g\n", packing.position_m[i].x, packing.position_m[i].y,
                    packing.position_m[i].z, packing.radius_m[i]);
      text += line;
    }
    write_text_file(f.packing_out, text);
  }
  if (bending) {
    BendingRun run{&mix, &cfg.genesis, &packing, &cfg.material, bend, *cfg.pb_strength_pa, cfg.seed, f.h5,
                   f.command_line, f.json, [&](const std::string& line) { progress.line(line); }};
    run.options.bond_seed = cfg.seed;
    run.options.threads = f.threads;
    return run_bending_command(run);
  }
  cfg.test.bond_seed = cfg.seed;
  cfg.test.threads = f.threads;
  cfg.test.progress = [&](const dem::lab::UniaxialProgress& p) {
    progress.line("[loading] strain " + fixed(100.0 * p.strain, 4) + " %  stress " + fixed(p.stress_pa / 1e6, 2) +
                  " MPa  peak " + fixed(p.peak_stress_pa / 1e6, 2) + " MPa  broken bonds " + std::to_string(p.broken));
  };
  const dem::lab::UniaxialResult r = dem::lab::run_uniaxial(packing, mix.density_kg_m3, cfg.material, cfg.test);
  if (!r.ok) throw dem::RunError(r.message);
  if (!r.peak_found) std::cerr << "warning: " << r.message << '\n';
  if (!f.h5.empty()) {
    dem::io::UniaxialRecord rec{mix.name, f.command_line, cfg.seed, mix.density_kg_m3, &cfg.genesis, &packing,
                                &cfg.material, &cfg.test, &r};
    dem::io::write_uniaxial_h5(f.h5, rec);
  }
  const double total_s = r.wall_seconds + packing.wall_seconds;
  if (f.json) {
    nlohmann::json j{{"mix", mix.name},
                     {"pb_strength_mpa", *cfg.pb_strength_pa / 1e6},
                     {"peak_stress_mpa", r.peak_stress_pa / 1e6},
                     {"peak_stress_gross_mpa", r.peak_stress_gross_pa / 1e6},
                     {"cross_section_mm2", r.cross_section_m2 * 1e6},
                     {"gross_cross_section_mm2", r.gross_cross_section_m2 * 1e6},
                     {"shape", std::string(dem::to_string(packing.geometry.shape))},
                     {"strain_at_peak", r.strain_at_peak},
                     {"young_modulus_gpa", r.young_modulus_pa / 1e9},
                     {"poisson_ratio", r.poisson_ratio},
                     {"peak_found", r.peak_found},
                     {"platen_imbalance_at_peak", r.platen_imbalance_at_peak},
                     {"particles", r.particles},
                     {"bonds", r.bonds},
                     {"bonds_broken_tension", r.broken_tension},
                     {"bonds_broken_shear", r.broken_shear},
                     {"steps", r.steps},
                     {"relax_steps", r.relax_steps},
                     {"genesis_steps", packing.steps},
                     {"dt_s", r.dt_s},
                     {"resolution", std::string(dem::to_string(cfg.genesis.resolution))},
                     {"porosity", packing.porosity},
                     {"cutoff_mm", packing.cutoff_m * 1e3},
                     {"size_scale", packing.size_scale},
                     {"genesis_seconds", packing.wall_seconds},
                     {"test_seconds", r.wall_seconds},
                     {"wall_seconds", total_s},
                     {"threads", r.threads},
                     {"seed", cfg.seed}};
    if (!f.h5.empty()) j["h5"] = f.h5;
    print_json(j);
    return 0;
  }
  TextTable t;
  t.header = {"quantity", "value"};
  t.rows = {{"mix", mix.name},
            {"bond strength sigma_pb [MPa]", fixed(*cfg.pb_strength_pa / 1e6, 2)},
            {"particles / bonds", std::to_string(r.particles) + " / " + std::to_string(r.bonds)},
            {"porosity / cut-off [mm] / size scale", fixed(packing.porosity, 3) + " / " + fixed(packing.cutoff_m * 1e3, 2) +
                                                         " / " + fixed(packing.size_scale, 3)},
            {"peak stress = UCS [MPa] (net / gross area)",
             fixed(r.peak_stress_pa / 1e6, 2) + " / " + fixed(r.peak_stress_gross_pa / 1e6, 2)},
            {"strain at peak [%]", fixed(100.0 * r.strain_at_peak, 4)},
            {"Young's modulus [GPa]", fixed(r.young_modulus_pa / 1e9, 2)},
            {"Poisson's ratio [-]", fixed(r.poisson_ratio, 3)},
            {"bonds broken tension / shear", std::to_string(r.broken_tension) + " / " + std::to_string(r.broken_shear)},
            {"platen force imbalance at peak [%]", fixed(100.0 * r.platen_imbalance_at_peak, 2) +
                                                       (r.platen_imbalance_at_peak < 0.02 ? " (quasi-static)" : " (dynamic!)")},
            {"steps (genesis / test), dt [s]", std::to_string(packing.steps) + " / " + std::to_string(r.steps) + ", " +
                                                   scientific(r.dt_s, 3)},
            {"wall time [s] (threads)", fixed(total_s, 2) + " (" + std::to_string(r.threads) + ")"}};
  std::cout << t.render();
  if (!f.h5.empty()) std::cout << "results: " << f.h5 << '\n';
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app, CommandContext& ctx) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* sub = app.add_subcommand("simulate", "Genesis + uniaxial compression of one specimen");
  sub->add_option("--config", flags->config, "TOML configuration file (full control; flags override it)");
  sub->add_option("--mix", flags->mix, "mix name from the table, e.g. \"Gravel A\"");
  sub->add_option("--data", flags->data, "mix table CSV (default: datasets/no_fines_concrete.csv)");
  sub->add_option("--pb-strength-mpa", flags->pb_strength_mpa, "mean parallel-bond tensile strength [MPa]");
  sub->add_option("--sdev-fraction", flags->sdev_fraction, "bond strength standard deviation / mean (seed 001)");
  sub->add_option("--seed", flags->seed, "random seed of packing and bond strengths (default 1)");
  sub->add_option("--resolution", flags->resolution, "coarse (~2k) | normal (~20k) | fine (~100k particles, 150 mm cube)");
  sub->add_option("--target-particles", flags->target_particles, "particle count (overrides --resolution)");
  sub->add_option("--shape", flags->shape, "cube | cylinder | prism | hollow-block");
  sub->add_option("--width-mm", flags->width_mm, "cube edge, cylinder diameter, prism/block side along x [mm] (default 150)");
  sub->add_option("--height-mm", flags->height_mm, "specimen height (z, the loading axis) [mm] (default 150)");
  sub->add_option("--depth-mm", flags->depth_mm, "prism/block side along y [mm] (default 150)");
  sub->add_option("--void-count", flags->void_count, "hollow block: vertical cylindrical voids along x, 1-3 (default 2)");
  sub->add_option("--void-diameter-mm", flags->void_diameter_mm, "hollow block: void diameter [mm] (default 56)");
  sub->add_option("--test", flags->test, "uniaxial (default) | bending3 | bending4 (prism beam along x)");
  sub->add_option("--span-mm", flags->span_mm, "bending: support span [mm] (default 3 x height)");
  sub->add_option("--roller-radius-mm", flags->roller_radius_mm, "bending: roller radius [mm] (default 10)");
  sub->add_option("--fibre-strain-rate-per-s", flags->fibre_rate,
                  "bending: loading speed as extreme-fibre strain rate, v = rate L^2 / (6 h) (default 0.02)");
  sub->add_option("--strain-rate-per-s", flags->strain_rate, "platen strain rate [1/s] (default 0.5)");
  sub->add_option("--threads", flags->threads, "OpenMP threads (0 = all)");
  sub->add_option("--h5", flags->h5, "write results to this HDF5 file");
  sub->add_option("--packing-out", flags->packing_out, "also write the packing as text (x y z r in m) for other codes");
  sub->add_flag("--json", flags->json, "print one JSON object on stdout");
  sub->add_flag("--quiet", flags->quiet, "no progress on stderr");
  sub->callback([flags, sub, &ctx, &app] {
    for (const char* name : {"--pb-strength-mpa", "--width-mm", "--height-mm", "--target-particles", "--sdev-fraction",
                             "--strain-rate-per-s", "--depth-mm", "--void-diameter-mm", "--span-mm", "--roller-radius-mm",
                             "--fibre-strain-rate-per-s"})
      if (sub->get_option(name)->count() > 0) flags->given.insert(name);
    flags->command_line = "demcal simulate";
    for (const auto& s : app.remaining()) flags->command_line += " " + s;
    ctx.exit_code = run_simulate(*flags);
  });
}

}  // namespace demcal::cli
