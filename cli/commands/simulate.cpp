// SPDX-License-Identifier: MIT
/// `demcal simulate`: genesis + one virtual lab test of the registry (dem/lab/registry.hpp) on one
/// specimen of a bundled (or given) mix. Written once for every test: the test's options come from
/// its traits and its field tables (dem/lab/lab_tests.hpp), the flags set option fields by key, and
/// the JSON, the table, the HDF5 record and the plot are generated from the field tables.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>

#include "../commands.hpp"
#include "../output.hpp"
#include "../validators.hpp"
#include "bond_model_args.hpp"
#include "calib/curve_plots.hpp"
#include "dem/config.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/lab_h5.hpp"
#include "dem/lab/lab_tests.hpp"
#include "dem/lab/registry.hpp"
#include "dem/schema/json.hpp"
#include "dem/mix.hpp"
#include "dem/resources.hpp"
#include "dem/units.hpp"
#include "dem/validate.hpp"

namespace demcal::cli {
namespace {

struct SimulateFlags {
  std::string config, mix, data, resolution, shape, h5, packing_out;
  std::string plot;   ///< --plot FILE.png: the test's curve
  int snapshots = 0;  ///< --snapshots N: states over the test in the HDF5
  std::string test = "uniaxial";  ///< a `--test` value of the registry (uniaxial | bending3 | ...)
  std::vector<std::string> test_options;  ///< --test-option KEY=VALUE
  int measure_spheres = 0;        ///< measurement spheres across the mid-section (0 = none)
  double pb_strength_mpa = NAN, sdev_fraction = NAN, strain_rate = NAN, width_mm = NAN, height_mm = NAN;
  double depth_mm = NAN, void_diameter_mm = NAN, span_mm = NAN, roller_radius_mm = NAN, fibre_rate = NAN;
  int void_count = -1;
  double target_particles = NAN, jaw_radius_ratio = NAN;
  std::uint64_t seed = 1;
  int threads = 0;
  bool json = false, quiet = false, force = false;
  std::string command_line;
  BondModelArgs bond_model;
  std::set<std::string> given;  ///< numeric flags present on the command line (NaN is a value, not "absent")
  [[nodiscard]] bool has(const char* flag) const { return given.count(flag) > 0; }
};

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

// For an embedding caller (the Python module): the packing (mm) and, for the uniaxial test, the
// stress-strain curve (MPa) and the final positions (mm).
void emit_packing(const dem::Packing& p) {
  if (!capturing()) return;
  std::vector<double> xyz, r;
  for (std::size_t i = 0; i < p.radius_m.size(); ++i) {
    xyz.insert(xyz.end(), {p.position_m[i].x * 1e3, p.position_m[i].y * 1e3, p.position_m[i].z * 1e3});
    r.push_back(p.radius_m[i] * 1e3);
  }
  emit_array("position_mm", std::move(xyz), {r.size(), 3});
  emit_array("radius_mm", std::move(r), {p.radius_m.size()});
}

// The run's curve columns (display units) and final positions (mm), for an embedding caller.
template <class T>
void emit_curve(const typename T::Result& r) {
  if (!capturing()) return;
  const std::size_t n = r.curve.size();
  for (const auto& f : T::curve_fields()) {
    if (!f.numeric() || f.has(dem::schema::kNoH5)) continue;
    std::vector<double> col;
    col.reserve(n);
    for (const auto& p : r.curve) col.push_back(dem::schema::as_double(dem::schema::display_value(f, p)));
    emit_array(std::string(f.shown_key()), std::move(col), {n});
  }
  std::vector<double> broken, xyz;
  for (const auto& p : r.curve) broken.push_back(static_cast<double>(p.broken_tension + p.broken_shear));
  emit_array("broken_bonds", std::move(broken), {n});
  for (const auto& x : r.final_position_m) xyz.insert(xyz.end(), {x.x * 1e3, x.y * 1e3, x.z * 1e3});
  emit_array("final_position_mm", std::move(xyz), {r.final_position_m.size(), 3});
}

/// A flag that sets one option field of the test: its name, the field's key (display or SI) and the value.
struct OptionFlag {
  std::string flag, key, value;
};

/// The option flags given, for a test whose `--strain-rate-per-s` is `rate_key`.
std::vector<OptionFlag> option_flags(const SimulateFlags& f, std::string_view rate_key) {
  std::vector<OptionFlag> out;
  const auto number = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  if (f.has("--strain-rate-per-s")) out.push_back({"--strain-rate-per-s", std::string(rate_key), number(f.strain_rate)});
  if (f.has("--jaw-radius-ratio")) out.push_back({"--jaw-radius-ratio", "jaw_radius_ratio", number(f.jaw_radius_ratio)});
  if (f.has("--span-mm")) out.push_back({"--span-mm", "span_mm", number(f.span_mm)});
  if (f.has("--roller-radius-mm")) out.push_back({"--roller-radius-mm", "roller_radius_mm", number(f.roller_radius_mm)});
  if (f.has("--fibre-strain-rate-per-s"))
    out.push_back({"--fibre-strain-rate-per-s", "fibre_strain_rate_per_s", number(f.fibre_rate)});
  for (const std::string& kv : f.test_options) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw dem::InputError("--test-option: '" + kv + "' is not KEY=VALUE (a key of the test's options)");
    out.push_back({"--test-option " + kv.substr(0, eq), kv.substr(0, eq), kv.substr(eq + 1)});
  }
  return out;
}

/// The option field of `table` named `key` (display key first, then SI key).
template <class O>
const dem::schema::Field<O>* option_field(dem::schema::Table<O> table, std::string_view key) {
  for (const auto& f : table)
    if (f.shown_key() == key) return &f;
  return dem::schema::find(table, key);
}

/// "bending3|bending4": the `--test` values whose options have the field `key`.
std::string tests_with_option(std::string_view key) {
  std::string names;
  dem::lab::for_each_test([&]<class T>() {
    if (!option_field(T::option_fields(), key)) return;
    for (const auto& v : dem::lab::info(T::test).variants) {
      if (v.name.empty()) continue;
      if (!names.empty()) names += '|';
      names += v.name;
    }
  });
  return names;
}

/// Sets the field `of.key` of `o` from the flag (value in the field's display unit), range checked.
template <class O>
void set_option(dem::schema::Table<O> table, const OptionFlag& of, std::string_view test_title, O& o) {
  const auto* field = option_field(table, of.key);
  if (!field || !field->set) {
    const std::string others = tests_with_option(of.key);
    throw dem::InputError(of.flag + ": '" + of.key + "' is no option of the " + std::string(test_title) + " test" +
                          (others.empty() ? std::string() : " (it is one of --test " + others + ")"));
  }
  dem::schema::Value v;
  if (field->type == dem::schema::Type::Text) {
    v = of.value;
  } else {
    char* end = nullptr;
    const double d = std::strtod(of.value.c_str(), &end);
    if (of.value.empty() || *end != '\0')
      throw dem::InputError(of.flag + ": '" + of.value + "' is not a number");
    v = d * field->scale;  // display unit x scale = SI
  }
  if (std::string why = dem::schema::check(*field, v); !why.empty())
    throw dem::InputError(of.flag + ": " + why);
  if (!field->set(o, v))
    throw dem::InputError(of.flag + ": '" + of.value + "' does not fit " + field->qualified() +
                          (field->choices.empty() ? std::string() : " (one of " + std::string(field->choices) + ")"));
}

/// The options of test T for this run: its traits' defaults from the TOML [test] and the variant,
/// the option flags, the run control; checked before any genesis.
template <class T>
typename T::Options test_options(const SimulateFlags& f, const dem::SimulationConfig& cfg, std::size_t variant) {
  const auto& inf = dem::lab::info(T::test);
  typename T::Options o = T::simulate_options(cfg.test, variant);
  const auto flags = option_flags(f, T::rate_key);
  for (const OptionFlag& of : flags) set_option(T::option_fields(), of, inf.title, o);
  if constexpr (requires { o.validate(); }) {
    if (const auto e = o.validate(); !e.empty()) {
      std::string flag = "--test " + f.test;  // the flag whose field the problem names, else the test
      for (const OptionFlag& of : flags) {
        const auto* field = option_field(T::option_fields(), of.key);
        if (field && e.front().find(field->key) != std::string::npos) flag = of.flag;
      }
      throw dem::InputError(flag + ": " + e.front());
    }
  }
  if constexpr (requires { T::check_specimen(o, cfg.genesis.geometry); })
    if (const std::string why = T::check_specimen(o, cfg.genesis.geometry); !why.empty())
      throw dem::InputError("--test " + f.test + ": " + why);
  o.bond_seed = cfg.seed;
  o.threads = f.threads;
  o.measure_spheres = f.measure_spheres;
  o.snapshots = static_cast<std::size_t>(f.snapshots);
  return o;
}

/// Genesis of the specimen (and --packing-out).
dem::Packing make_packing(const SimulateFlags& f, dem::SimulationConfig& cfg, const dem::Mix& mix, Progress& progress) {
  cfg.genesis.seed = cfg.seed;
  cfg.genesis.threads = f.threads;
  cfg.genesis.contact = cfg.material.contact;
  cfg.genesis.progress = [&](const std::string& stage, double frac) {
    progress.line("[genesis] " + stage + " " + fixed(100.0 * frac, 0) + " %");
  };
  dem::Packing packing = dem::generate_packing(mix.fractions, cfg.genesis);
  cfg.genesis.progress = nullptr;
  emit_packing(packing);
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
  return packing;
}

/// A report value as table text: 6 significant digits, counts as they are, flags yes/no.
std::string cell(const dem::schema::Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return dem::text::sig(*d, 6);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "yes" : "no";
  if (const auto* s = std::get_if<std::string>(&v)) return s->empty() ? "-" : *s;
  return dem::schema::to_text(v);
}

/// Prints the report of a run: one JSON object (--json) or the table. Rows: the context, then the
/// test's parameters, results, loading options and extra rows (dem/lab/lab_tests.hpp).
template <class T>
void print_report(const SimulateFlags& f, const std::vector<dem::lab::ReportRow>& rows, const typename T::Result& r,
                  const dem::Packing& packing) {
  if (f.json) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& row : rows) j[row.key] = dem::schema::value_json(row.value);
    if (!r.profile.spheres.empty()) {
      j["profile"] = profile_json(r.profile, T::profile_line.data());
      if constexpr (requires { T::profile_columns(r, packing); }) {
        const dem::lab::ProfileColumns extra = T::profile_columns(r, packing);
        const std::size_t cols = extra.json_keys.size();
        for (std::size_t k = 0; k < r.profile.spheres.size(); ++k)
          for (std::size_t c = 0; c < cols; ++c)
            if (!extra.json_keys[c].empty())
              j["profile"]["spheres"][k][std::string(extra.json_keys[c])] = extra.values[k * cols + c] / 1e6;
      }
    }
    if (!f.h5.empty()) j["h5"] = f.h5;
    print_json(j);
    return;
  }
  TextTable t;
  t.header = {"quantity", "value", "unit"};
  for (const auto& row : rows) t.rows.push_back({row.key, cell(row.value), row.unit});
  for (std::size_t k = 0; k < r.profile.spheres.size(); ++k) {
    const auto& c = r.profile.spheres[k].centre_m;
    const auto& st = r.profile.stress[k].stress_pa;
    t.rows.push_back({"sphere (" + fixed(c.x * 1e3, 1) + ", " + fixed(c.y * 1e3, 1) + ", " + fixed(c.z * 1e3, 1) +
                          ") mm: sxx / syy / szz",
                      fixed(st(0, 0) / 1e6, 3) + " / " + fixed(st(1, 1) / 1e6, 3) + " / " + fixed(st(2, 2) / 1e6, 3), "MPa"});
  }
  std::cout << t.render();
  if (!f.h5.empty()) std::cout << "results: " << f.h5 << '\n';
}

/// Options, genesis, the run, the HDF5 record, the plot and the report of test T.
template <class T>
int simulate_test(const SimulateFlags& f, dem::SimulationConfig& cfg, const dem::Mix& mix, std::size_t variant) {
  typename T::Options o = test_options<T>(f, cfg, variant);
  // Refuse a run the machine cannot hold before any work (figure in the message; --force skips).
  dem::resources::require_fits(dem::resources::estimate_run(cfg.genesis), f.force, "simulate");
  Progress progress(f.quiet);
  const dem::Packing packing = make_packing(f, cfg, mix, progress);
  o.progress = [&](const auto& p) { progress.line(T::progress_text(p)); };
  const typename T::Result r = T::run(packing, mix.density_kg_m3, cfg.material, o);
  if (!r.ok) throw dem::RunError(r.message);
  if (!r.message.empty()) std::cerr << "warning: " << r.message << '\n';
  emit_curve<T>(r);
  if (!f.h5.empty())
    dem::io::write_lab_h5<T>(f.h5, {mix.name, f.command_line, cfg.seed, mix.density_kg_m3, &cfg.genesis, &packing, &cfg.material},
                             o, r);
  const auto& inf = dem::lab::info(T::test);
  const std::string_view test = dem::lab::variant_name(T::test, variant);
  if (!f.plot.empty())
    calib::write_curve_plot(f.plot,
                            mix.name + ": " + std::string(inf.title) + " (" +
                                (test == inf.name ? std::string() : std::string(test) + ", ") + "seed " +
                                std::to_string(cfg.seed) + ")",
                            T::test, {calib::lab_curve<T>(r, "")});
  const dem::schema::SimulateContext context{mix.name,
                                             std::string(test),
                                             *cfg.pb_strength_pa,
                                             std::string(dem::bond::to_string(cfg.material.bond_model)),
                                             &cfg.genesis,
                                             &packing,
                                             cfg.seed,
                                             r.wall_seconds};
  std::vector<dem::lab::ReportRow> rows;
  dem::lab::append_rows(rows, dem::schema::simulate_context_fields(), context);
  for (auto& row : dem::lab::report_rows<T>(o, r)) {
    bool seen = false;
    for (const auto& have : rows) seen = seen || have.key == row.key;
    if (!seen) rows.push_back(std::move(row));
  }
  print_report<T>(f, rows, r, packing);
  return 0;
}

int run_simulate(const SimulateFlags& f) {
  if (f.measure_spheres < 0 || f.measure_spheres > 1000)
    throw dem::InputError("--measure-spheres: " + std::to_string(f.measure_spheres) + " outside [0, 1000]");
  dem::SimulationConfig cfg = f.config.empty() ? dem::default_simulation_config() : dem::load_simulation_config(f.config);
  if (!f.mix.empty()) cfg.mix = f.mix;
  if (!f.data.empty()) cfg.data = f.data;
  if (!cfg.mix) throw dem::InputError("simulate: no mix given (--mix NAME or `mix = ...` in the config file)");
  const auto table = dem::load_mix_table(cfg.data.value_or(dem::bundled_mix_table()));
  const dem::Mix& mix = table.find(*cfg.mix);
  if (f.has("--pb-strength-mpa")) cfg.pb_strength_pa = dem::validate::in_range(f.pb_strength_mpa, dem::validate::kStrengthMpa, "--pb-strength-mpa") * dem::units::kMPa;
  if (!cfg.pb_strength_pa) {
    if (!mix.pb_strength_pa)
      throw dem::InputError("simulate: mix \"" + mix.name + "\" has no pb_strength_mpa in " + table.source.string() +
                            "; give --pb-strength-mpa");
    cfg.pb_strength_pa = *mix.pb_strength_pa;
  }
  if (f.has("--seed")) cfg.seed = f.seed;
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
  if (f.has("--width-mm")) geo.width_m = dem::validate::in_range(f.width_mm, dem::validate::kLengthMm, "--width-mm") * dem::units::kMillimetre;
  if (f.has("--height-mm")) geo.height_m = dem::validate::in_range(f.height_mm, dem::validate::kLengthMm, "--height-mm") * dem::units::kMillimetre;
  if (f.has("--depth-mm")) geo.depth_m = dem::validate::in_range(f.depth_mm, dem::validate::kLengthMm, "--depth-mm") * dem::units::kMillimetre;
  if (f.void_count != -1) {
    if (f.void_count < 1 || f.void_count > 3) throw dem::InputError("--void-count: " + std::to_string(f.void_count) + " is not 1, 2 or 3");
    geo.void_count = f.void_count;
  }
  if (f.has("--void-diameter-mm"))
    geo.void_diameter_m = dem::validate::in_range(f.void_diameter_mm, dem::validate::kLengthMm, "--void-diameter-mm") * dem::units::kMillimetre;
  if ((f.has("--depth-mm") && geo.shape != dem::Shape::Prism && geo.shape != dem::Shape::HollowBlock) ||
      ((f.void_count != -1 || f.has("--void-diameter-mm")) && geo.shape != dem::Shape::HollowBlock))
    throw dem::InputError("--depth-mm needs --shape prism|hollow-block, --void-count/--void-diameter-mm need --shape hollow-block");
  // The test (lab/registry.hpp): the shapes it takes, its default shape and disc height.
  const auto variant = dem::lab::parse_variant(f.test);
  if (!variant) throw dem::InputError("--test: '" + f.test + "' is not " + dem::lab::variant_names());
  const dem::lab::LabTestInfo& test = dem::lab::info(variant->test);
  const std::string title(test.title);
  if (!f.shape.empty() && !dem::lab::takes_shape(test.test, geo.shape))
    throw dem::InputError("--shape: the " + title + " test takes " + dem::lab::shape_names(test.test) + ", not '" + f.shape + "'");
  if (f.shape.empty() && test.default_shape) geo.shape = *test.default_shape;
  if (test.default_height_ratio > 0.0 && !f.has("--height-mm")) geo.height_m = test.default_height_ratio * geo.width_m;
  if (!dem::lab::takes_shape(test.test, geo.shape))
    throw dem::InputError("--test " + f.test + ": the " + title + " test needs --shape " + dem::lab::shape_names(test.test) +
                          ", not " + std::string(dem::to_string(geo.shape)));
  if (auto e = geo.validate(); !e.empty()) throw dem::InputError("--shape " + std::string(dem::to_string(geo.shape)) + ": " + e.front());
  if (f.has("--target-particles")) cfg.genesis.target_particles = dem::validate::in_range(f.target_particles, dem::validate::kParticles, "--target-particles");
  if (f.has("--sdev-fraction")) {
    if (!std::isfinite(f.sdev_fraction) || f.sdev_fraction < 0.0)
      throw dem::InputError("--sdev-fraction: must be a finite number >= 0");
    cfg.material.bond.tensile_sdev_fraction = cfg.material.bond.cohesion_sdev_fraction = f.sdev_fraction;
    cfg.material.flat_joint.tensile_sdev_fraction = cfg.material.flat_joint.cohesion_sdev_fraction = f.sdev_fraction;
  }
  if (f.threads < 0) throw dem::InputError("--threads: must be >= 0");
  if (!f.bond_model.model.empty()) f.bond_model.apply(cfg.material);  // the model first: sigma_pb goes to it
  cfg.material = dem::with_bond_strength(cfg.material, *cfg.pb_strength_pa);
  if (cfg.cohesion_ratio) cfg.material.bond.cohesion_pa = *cfg.cohesion_ratio * *cfg.pb_strength_pa;
  // An absolute cohesion is kept as given (with_bond_strength would rescale it by sigma_pb / default sigma_c).
  if (cfg.cohesion_pa) cfg.material.bond.cohesion_pa = *cfg.cohesion_pa;
  // Flat joint: sigma_pb above set sigma_c (c / sigma_c kept); [flat_joint] strengths and the --fj-* flags win.
  if (cfg.fj_tensile_pa) {
    cfg.material.flat_joint.cohesion_pa *= *cfg.fj_tensile_pa / cfg.material.flat_joint.tensile_strength_pa;
    cfg.material.flat_joint.tensile_strength_pa = *cfg.fj_tensile_pa;
  }
  if (cfg.fj_cohesion_pa) cfg.material.flat_joint.cohesion_pa = *cfg.fj_cohesion_pa;
  f.bond_model.apply(cfg.material);
  cfg.material.require_valid();
  if (f.snapshots < 0 || f.snapshots > 1000)
    throw dem::InputError("--snapshots: " + std::to_string(f.snapshots) + " outside [0, 1000]");
  if (f.snapshots > 0 && f.h5.empty()) throw dem::InputError("--snapshots: needs --h5 FILE (the states go there)");
  if (!f.h5.empty()) dem::h5::AtomicPath probe(f.h5);  // fail early on an unwritable output
  if (!f.plot.empty()) dem::h5::AtomicPath probe(f.plot);
  if (!f.packing_out.empty()) dem::h5::AtomicPath probe(f.packing_out);
  return dem::lab::visit(test.test, [&]<class T>() { return simulate_test<T>(f, cfg, mix, variant->variant); });
}

}  // namespace

void add_simulate_command(CLI::App& app, CommandContext& ctx) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* sub = app.add_subcommand("simulate", "Genesis + a virtual lab test (" + dem::lab::variant_names(", ") + ") of one specimen");
  sub->add_option("--config", flags->config, "TOML configuration file (full control; flags override it)");
  sub->add_option("--mix", flags->mix, "mix name from the table, e.g. \"Gravel A\"");
  sub->add_option("--data", flags->data, "mix table CSV (default: datasets/no_fines_concrete.csv)");
  sub->add_option("--pb-strength-mpa", flags->pb_strength_mpa, "mean parallel-bond tensile strength [MPa]");
  flags->bond_model.add_to(sub);
  sub->add_option("--sdev-fraction", flags->sdev_fraction, "bond strength standard deviation / mean (PFC default 0.1; 0 here)");
  sub->add_option("--seed", flags->seed, "random seed of packing and bond strengths (default 1)")->check(seed_check());
  sub->add_option("--resolution", flags->resolution, "coarse (~2k) | normal (~20k) | fine (~100k particles, 150 mm cube)");
  sub->add_option("--target-particles", flags->target_particles, "particle count (overrides --resolution)");
  sub->add_option("--shape", flags->shape, "cube | cylinder | prism | hollow-block");
  sub->add_option("--width-mm", flags->width_mm, "cube edge, cylinder diameter, prism/block side along x [mm] (default 150)");
  sub->add_option("--height-mm", flags->height_mm, "specimen height (z, the loading axis) [mm] (default 150)");
  sub->add_option("--depth-mm", flags->depth_mm, "prism/block side along y [mm] (default 150)");
  sub->add_option("--void-count", flags->void_count, "hollow block: vertical cylindrical voids along x, 1-3 (default 2)");
  sub->add_option("--void-diameter-mm", flags->void_diameter_mm, "hollow block: void diameter [mm] (default 56)");
  sub->add_option("--test", flags->test, dem::lab::variant_names(" | ", true));
  sub->add_option("--span-mm", flags->span_mm, "bending: support span [mm] (default 3 x height)");
  sub->add_option("--roller-radius-mm", flags->roller_radius_mm, "bending: roller radius [mm] (default 10)");
  sub->add_option("--fibre-strain-rate-per-s", flags->fibre_rate,
                  "bending: loading speed as extreme-fibre strain rate, v = rate L^2 / (6 h) (default 0.02)");
  sub->add_option("--strain-rate-per-s", flags->strain_rate,
                  "loading rate [1/s]: platen strain rate (uniaxial, default 0.5), closure / D (brazilian, default 0.05), "
                  "grip opening / gauge length (tension, default 0.05), extreme-fibre strain rate (bending, default 0.02)");
  sub->add_option("--jaw-radius-ratio", flags->jaw_radius_ratio,
                  "brazilian: 0 = flat platens (default); > 1 = curved ISRM jaws of this radius / disc radius (ISRM: 1.5)");
  sub->add_option("--test-option", flags->test_options,
                  "KEY=VALUE: any loading option of the test by its key (docs/hdf5_schema.md, /parameters; display "
                  "unit: span_mm=450), repeatable");
  sub->add_option("--measure-spheres", flags->measure_spheres,
                  "measurement spheres across the mid-section: stress profile at the peak in the JSON/HDF5 (0 = none)");
  sub->add_option("--threads", flags->threads, "OpenMP threads (0 = all)")->check(threads_check());
  sub->add_option("--h5", flags->h5, "write results to this HDF5 file (and FILE.xdmf beside it for ParaView)");
  sub->add_option("--snapshots", flags->snapshots,
                  "store N states over the loading in the HDF5 (/snapshots; a time series in ParaView); needs --h5");
  sub->add_option("--plot", flags->plot,
                  "write the test's curve as PNG: stress-strain, stress-displacement, or load-deflection (bending)");
  sub->add_option("--packing-out", flags->packing_out, "also write the packing as text (x y z r in m) for other codes");
  sub->add_flag("--json", flags->json, "print one JSON object on stdout");
  sub->add_flag("--quiet", flags->quiet, "no progress on stderr");
  sub->add_flag("--force", flags->force, "run even when the memory estimate exceeds this machine's free memory");
  sub->callback([flags, sub, &ctx] {
    for (const char* name : {"--pb-strength-mpa", "--width-mm", "--height-mm", "--target-particles", "--sdev-fraction",
                             "--strain-rate-per-s", "--depth-mm", "--void-diameter-mm", "--span-mm", "--roller-radius-mm",
                             "--fibre-strain-rate-per-s", "--jaw-radius-ratio", "--seed"})
      if (sub->get_option(name)->count() > 0) flags->given.insert(name);
    flags->command_line = ctx.command_line.empty() ? "demcal simulate" : ctx.command_line;  // the full argv
    ctx.exit_code = run_simulate(*flags);
  });
}

}  // namespace demcal::cli
