// SPDX-License-Identifier: MIT
#include "dem/config.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "dem/error.hpp"
#include "dem/units.hpp"
#include "dem/validate.hpp"

namespace dem {
namespace {

struct Reader {
  const std::filesystem::path& file;

  [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& what) const {
    throw InputError(location(file, n.source().begin.line, key) + ": " + what);
  }

  void check_keys(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(v, prefix + key, "unknown key (allowed: " + list + ")");
      }
    }
  }

  std::optional<double> number(const toml::table& t, const std::string& prefix, const char* key, double lo, double hi,
                               bool lo_open = false) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    std::optional<double> v;
    if (auto d = n->value<double>()) v = *d;
    if (!v) fail(*n, prefix + key, "expected a number");
    if (!std::isfinite(*v) || *v < lo || *v > hi || (lo_open && *v == lo)) {
      std::ostringstream s;
      s << "value " << *v << " outside " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      fail(*n, prefix + key, s.str());
    }
    return v;
  }

  // A count or a seed: a TOML integer, or a float with a whole value (1e4); 2.5 is refused, not truncated.
  std::optional<double> whole(const toml::table& t, const std::string& prefix, const char* key, double lo, double hi) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    std::optional<double> v;
    if (auto i = n->value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else if (auto d = n->value_exact<double>()) v = *d;
    if (!v) fail(*n, prefix + key, "expected a whole number");
    if (!validate::is_whole(*v)) {
      std::ostringstream s;
      s << "value " << *v << " is not a whole number";
      fail(*n, prefix + key, s.str());
    }
    if (*v < lo || *v > hi) {
      std::ostringstream s;
      s << "value " << *v << " outside [" << lo << ", " << hi << "]";
      fail(*n, prefix + key, s.str());
    }
    return v;
  }

  // A seed: a TOML integer >= 0 (TOML integers are signed 64-bit, so [0, 2^63 - 1] here; the CLI's
  // --seed takes the full unsigned 64-bit range).
  std::optional<std::uint64_t> seed(const toml::table& t, const std::string& prefix, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const auto i = n->value_exact<std::int64_t>();
    if (!i) fail(*n, prefix + key, "expected a whole number in [0, 9223372036854775807] (an integer, not 1.0 or \"1\")");
    if (*i < 0) fail(*n, prefix + key, "value " + std::to_string(*i) + " is negative; a seed is >= 0");
    return static_cast<std::uint64_t>(*i);
  }

  std::optional<std::string> text(const toml::table& t, const std::string& prefix, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    auto s = n->value_exact<std::string>();
    if (!s) fail(*n, prefix + key, "expected a string");
    validate::printable(*s, location(file, n->source().begin.line, prefix + key));
    return s;
  }

  const toml::table* section(const toml::table& root, const char* name) const {
    const toml::node* n = root.get(name);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, name, "expected a [section]");
    return n->as_table();
  }
};

template <class T>
void set(T& target, std::optional<double> v, double scale = 1.0) {
  if (v) target = static_cast<T>(*v * scale);
}

}  // namespace

SimulationConfig default_simulation_config() { return SimulationConfig{}; }

SimulationConfig parse_simulation_config(std::string_view text, const std::filesystem::path& source) {
  toml::table root;
  try {
    root = toml::parse(text, source.string());
  } catch (const toml::parse_error& e) {
    throw InputError(location(source, e.source().begin.line) + ": " + std::string(e.description()));
  }
  const Reader r{source};
  SimulationConfig c = default_simulation_config();
  r.check_keys(root, "", {"mix", "data", "seed", "specimen", "genesis", "contact", "bond", "flat_joint", "wall",
                         "test"});
  c.mix = r.text(root, "", "mix");
  if (auto d = r.text(root, "", "data")) {
    std::filesystem::path p(*d);
    c.data = p.is_absolute() ? p : source.parent_path() / p;
  }
  if (auto s = r.seed(root, "", "seed")) c.seed = *s;
  GenesisOptions& g = c.genesis;
  if (const auto* t = r.section(root, "specimen")) {
    r.check_keys(*t, "specimen.", {"shape", "width_mm", "height_mm", "depth_mm", "void_count", "void_diameter_mm",
                                   "resolution", "target_particles", "cutoff_mm"});
    if (auto s = r.text(*t, "specimen.", "shape")) {
      const auto shape = parse_shape(*s);
      if (!shape) r.fail(*t->get("shape"), "specimen.shape", "expected \"cube\", \"cylinder\", \"prism\" or \"hollow-block\"");
      g.geometry.shape = *shape;
    }
    set(g.geometry.width_m, r.number(*t, "specimen.", "width_mm", validate::kLengthMm.lo, validate::kLengthMm.hi), units::kMillimetre);
    set(g.geometry.height_m, r.number(*t, "specimen.", "height_mm", validate::kLengthMm.lo, validate::kLengthMm.hi), units::kMillimetre);
    set(g.geometry.depth_m, r.number(*t, "specimen.", "depth_mm", validate::kLengthMm.lo, validate::kLengthMm.hi), units::kMillimetre);
    if (auto v = r.whole(*t, "specimen.", "void_count", 1, 3)) g.geometry.void_count = static_cast<int>(*v);
    set(g.geometry.void_diameter_m, r.number(*t, "specimen.", "void_diameter_mm", validate::kLengthMm.lo, validate::kLengthMm.hi), units::kMillimetre);
    if (auto s = r.text(*t, "specimen.", "resolution")) {
      const auto res = parse_resolution(*s);
      if (!res) r.fail(*t->get("resolution"), "specimen.resolution", "expected coarse|normal|fine");
      g.resolution = *res;
    }
    if (auto v = r.whole(*t, "specimen.", "target_particles", validate::kParticles.lo, validate::kParticles.hi))
      g.target_particles = *v;
    if (auto v = r.number(*t, "specimen.", "cutoff_mm", 0, 1e3, true)) g.cutoff_m = *v * units::kMillimetre;
  }
  if (const auto* t = r.section(root, "genesis")) {
    r.check_keys(*t, "genesis.", {"target_porosity", "isotropic_stress_mpa", "bond_gap_ratio", "min_coordination",
                                  "max_size_ratio", "equilibrium_ratio", "floaters"});
    set(g.target_porosity, r.number(*t, "genesis.", "target_porosity", 0.2, 0.7));
    set(g.isotropic_stress_pa, r.number(*t, "genesis.", "isotropic_stress_mpa", 0, 100, true), units::kMPa);
    set(g.bond_gap_ratio, r.number(*t, "genesis.", "bond_gap_ratio", 0, 1));
    set(g.min_coordination, r.whole(*t, "genesis.", "min_coordination", 0, 12));
    set(g.max_size_ratio, r.number(*t, "genesis.", "max_size_ratio", 1, 100, true));
    set(g.equilibrium_ratio, r.number(*t, "genesis.", "equilibrium_ratio", 0, 1, true));
    if (auto f = r.text(*t, "genesis.", "floaters")) {
      const auto policy = parse_floater_policy(*f);
      if (!policy) r.fail(*t->get("floaters"), "genesis.floaters", "expected \"enlarge\" or \"remove\"");
      g.floaters = *policy;
    }
  }
  MaterialParams& m = c.material;
  if (const auto* t = r.section(root, "contact")) {
    r.check_keys(*t, "contact.", {"effective_modulus_gpa", "stiffness_ratio", "friction"});
    set(m.contact.effective_modulus_pa, r.number(*t, "contact.", "effective_modulus_gpa", 0, 1e4, true), units::kGPa);
    set(m.contact.stiffness_ratio, r.number(*t, "contact.", "stiffness_ratio", 0, 100, true));
    set(m.contact.friction, r.number(*t, "contact.", "friction", 0, 10));
  }
  if (const auto* t = r.section(root, "bond")) {
    r.check_keys(*t, "bond.", {"radius_multiplier", "effective_modulus_gpa", "stiffness_ratio", "moment_factor",
                               "tensile_strength_mpa", "tensile_sdev_fraction", "cohesion_mpa", "cohesion_ratio",
                               "cohesion_sdev_fraction", "friction_angle_deg", "model"});
    if (auto s = r.text(*t, "bond.", "model")) {
      const auto kind = bond::parse_bond_model(*s);
      if (!kind) r.fail(*t->get("model"), "bond.model", "expected \"parallel\" or \"flat-joint\"");
      m.bond_model = *kind;
    }
    set(m.bond.radius_multiplier, r.number(*t, "bond.", "radius_multiplier", 0, 10, true));
    set(m.bond.effective_modulus_pa, r.number(*t, "bond.", "effective_modulus_gpa", 0, 1e4, true), units::kGPa);
    set(m.bond.stiffness_ratio, r.number(*t, "bond.", "stiffness_ratio", 0, 100, true));
    set(m.bond.moment_factor, r.number(*t, "bond.", "moment_factor", 0, 1));
    if (auto v = r.number(*t, "bond.", "tensile_strength_mpa", validate::kStrengthMpa.lo, validate::kStrengthMpa.hi))
      c.pb_strength_pa = *v * units::kMPa;
    set(m.bond.tensile_sdev_fraction, r.number(*t, "bond.", "tensile_sdev_fraction", 0, 10));
    if (auto v = r.number(*t, "bond.", "cohesion_mpa", 0, 1e5, true)) c.cohesion_pa = m.bond.cohesion_pa = *v * units::kMPa;
    if (t->get("cohesion_mpa") && t->get("cohesion_ratio"))
      r.fail(*t->get("cohesion_ratio"), "bond.cohesion_ratio", "give cohesion_mpa or cohesion_ratio, not both");
    c.cohesion_ratio = r.number(*t, "bond.", "cohesion_ratio", 0, 100, true);
    set(m.bond.cohesion_sdev_fraction, r.number(*t, "bond.", "cohesion_sdev_fraction", 0, 10));
    set(m.bond.friction_angle_rad, r.number(*t, "bond.", "friction_angle_deg", 0, 89.99), units::kPi / 180.0);
  }
  if (const auto* t = r.section(root, "flat_joint")) {
    FlatJointParams& j = m.flat_joint;
    const std::string p = "flat_joint.";
    r.check_keys(*t, p, {"radius_multiplier", "radial_elements", "circumferential_elements", "effective_modulus_gpa",
                         "stiffness_ratio", "tensile_strength_mpa", "tensile_sdev_fraction", "cohesion_mpa",
                         "cohesion_sdev_fraction", "friction_angle_deg", "friction", "bonded_fraction",
                         "gapped_fraction", "slit_fraction", "gap_ratio", "damaged_element_fraction"});
    if (m.bond_model != bond::BondModelKind::FlatJoint)
      r.fail(*root.get("flat_joint"), "flat_joint", "a [flat_joint] table needs [bond] model = \"flat-joint\"");
    set(j.radius_multiplier, r.number(*t, p, "radius_multiplier", 0, 10, true));
    if (auto v = r.number(*t, p, "radial_elements", 1, 16)) j.radial_elements = static_cast<int>(*v);
    if (auto v = r.number(*t, p, "circumferential_elements", 1, 64)) j.circumferential_elements = static_cast<int>(*v);
    set(j.effective_modulus_pa, r.number(*t, p, "effective_modulus_gpa", 0, 1e4, true), units::kGPa);
    set(j.stiffness_ratio, r.number(*t, p, "stiffness_ratio", 0, 100, true));
    if (auto v = r.number(*t, p, "tensile_strength_mpa", 0, 1e5, true)) c.fj_tensile_pa = *v * units::kMPa;
    set(j.tensile_sdev_fraction, r.number(*t, p, "tensile_sdev_fraction", 0, 10));
    if (auto v = r.number(*t, p, "cohesion_mpa", 0, 1e5, true)) c.fj_cohesion_pa = *v * units::kMPa;
    set(j.cohesion_sdev_fraction, r.number(*t, p, "cohesion_sdev_fraction", 0, 10));
    set(j.friction_angle_rad, r.number(*t, p, "friction_angle_deg", 0, 89.99), units::kPi / 180.0);
    set(j.friction, r.number(*t, p, "friction", 0, 10));
    set(j.bonded_fraction, r.number(*t, p, "bonded_fraction", 0, 1));
    set(j.gapped_fraction, r.number(*t, p, "gapped_fraction", 0, 1));
    set(j.slit_fraction, r.number(*t, p, "slit_fraction", 0, 1));
    set(j.gap_ratio, r.number(*t, p, "gap_ratio", 0, 1));
    set(j.damaged_element_fraction, r.number(*t, p, "damaged_element_fraction", 0, 1));
    for (const char* k : {"radial_elements", "circumferential_elements"}) {
      const toml::node* n = t->get(k);
      if (n && n->value<double>() && std::floor(*n->value<double>()) != *n->value<double>())
        r.fail(*n, p + k, "expected a whole number");
    }
    if (j.bonded_fraction + j.gapped_fraction + j.slit_fraction > 1.0 + 1e-12) {
      const toml::node* last = t->get("slit_fraction") ? t->get("slit_fraction")
                               : t->get("gapped_fraction") ? t->get("gapped_fraction")
                                                           : t->get("bonded_fraction");
      std::ostringstream s;
      s << "bonded_fraction + gapped_fraction + slit_fraction = "
        << j.bonded_fraction + j.gapped_fraction + j.slit_fraction << " exceeds 1";
      r.fail(last ? *last : *root.get("flat_joint"), "flat_joint", s.str());
    }
  }
  if (const auto* t = r.section(root, "wall")) {
    r.check_keys(*t, "wall.", {"modulus_gpa", "friction"});
    set(m.wall.modulus_pa, r.number(*t, "wall.", "modulus_gpa", 0, 1e4, true), units::kGPa);
    set(m.wall.friction, r.number(*t, "wall.", "friction", 0, 10));
  }
  lab::UniaxialOptions& u = c.test;
  if (const auto* t = r.section(root, "test")) {
    r.check_keys(*t, "test.", {"strain_rate_per_s", "stop_fraction", "max_strain", "time_step_safety", "local_damping"});
    set(u.strain_rate_per_s, r.number(*t, "test.", "strain_rate_per_s", 0, 1e3, true));
    set(u.stop_fraction, r.number(*t, "test.", "stop_fraction", 0, 1, true));
    set(u.max_strain, r.number(*t, "test.", "max_strain", 0, 1, true));
    set(u.time_step_safety, r.number(*t, "test.", "time_step_safety", 0, 1, true));
    set(m.local_damping, r.number(*t, "test.", "local_damping", 0, 0.99));
  }
  g.contact = m.contact;
  return c;
}

SimulationConfig load_simulation_config(const std::filesystem::path& path) {
  validate::regular_file(path, "configuration file");
  std::ifstream in(path);
  if (!in) throw InputError(location(path, 0) + ": cannot open configuration file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_simulation_config(ss.str(), path);
}

}  // namespace dem
