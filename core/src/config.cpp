// SPDX-License-Identifier: MIT
#include "dem/config.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "dem/error.hpp"
#include "dem/schema/from_display.hpp"
#include "dem/schema/records.hpp"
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

  // One field of a record by its table (dem/schema/field.hpp): the TOML key is the field's display
  // key in its display unit; the value is checked against the field's one range, in SI.
  template <class R>
  std::optional<schema::Value> field(const toml::table& t, const schema::Field<R>& f) const {
    const std::string key(f.shown_key());
    const std::string name = std::string(f.section()) + "." + key;
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (f.type == schema::Type::Text) {
      auto s = n->value_exact<std::string>();
      if (!s) fail(*n, name, "expected a string (one of " + std::string(f.choices) + ")");
      validate::printable(*s, location(file, n->source().begin.line, name));
      return schema::Value(*s);
    }
    if (f.type == schema::Type::Boolean) {
      auto b = n->value_exact<bool>();
      if (!b) fail(*n, name, "expected true or false");
      return schema::Value(*b);
    }
    std::optional<double> v;
    if (auto i = n->value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else if (auto d = n->value_exact<double>()) v = *d;
    const bool whole = f.type != schema::Type::Real || f.has(schema::kWhole);
    if (!v) fail(*n, name, whole ? "expected a whole number" : "expected a number");
    schema::FromDisplay d = schema::from_display(f, *v);
    if (d.problem == schema::FromDisplay::Problem::NotWhole) {
      std::ostringstream s;
      s << "value " << *v << " is not a whole number";
      fail(*n, name, s.str());
    }
    if (d.problem == schema::FromDisplay::Problem::OutOfRange) {
      std::ostringstream s;
      s << "value " << *v << " outside " << f.range.text(f.scale);
      if (f.shown_unit() != "1" && !f.shown_unit().empty()) s << " " << f.shown_unit();
      fail(*n, name, s.str());
    }
    return std::move(d.value);
  }

  /// Every field of `table` in TOML section `name` into `r`, except the keys in `elsewhere` (read by
  /// the caller, e.g. strengths applied after the mix's).
  template <class R>
  void fields(const toml::table& t, std::string_view name, schema::Table<R> table, R& r,
              const std::set<std::string>& elsewhere = {}) const {
    for (const auto& f : table) {
      if (f.has(schema::kNoToml) || f.section() != name || elsewhere.count(std::string(f.shown_key()))) continue;
      const auto v = field(t, f);
      if (v && !f.set(r, *v))
        fail(*t.get(std::string(f.shown_key())), std::string(name) + "." + std::string(f.shown_key()),
             "expected one of " + std::string(f.choices));
    }
  }

  /// One key of a table read by the caller (a strength applied later): the SI value, checked.
  template <class R>
  std::optional<double> number_of(const toml::table& t, schema::Table<R> table, std::string_view display_key) const {
    for (const auto& f : table)
      if (f.shown_key() == display_key) {
        const auto v = field(t, f);
        return v ? std::optional<double>(schema::as_double(*v)) : std::nullopt;
      }
    return std::nullopt;
  }

  const toml::table* section(const toml::table& root, const char* name) const {
    const toml::node* n = root.get(name);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, name, "expected a [section]");
    return n->as_table();
  }
};

/// The TOML keys of section `name` in `table` (for the unknown-key check).
template <class R>
void keys_of(schema::Table<R> table, std::string_view name, std::set<std::string>& out) {
  for (const auto& f : table)
    if (!f.has(schema::kNoToml) && f.section() == name) out.insert(std::string(f.shown_key()));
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
  MaterialParams& m = c.material;
  lab::UniaxialOptions& u = c.test;
  const auto allowed = [](auto... tables) {
    return [=](std::string_view name, std::set<std::string> extra = {}) {
      (keys_of(tables, name, extra), ...);
      return extra;
    };
  }(schema::genesis_fields(), schema::contact_fields(), schema::bond_fields(), schema::flat_joint_fields(),
    schema::wall_fields(), schema::material_fields(), schema::uniaxial_option_fields());
  if (const auto* t = r.section(root, "specimen")) {
    r.check_keys(*t, "specimen.", allowed("specimen"));
    r.fields(*t, "specimen", schema::genesis_fields(), g);
  }
  if (const auto* t = r.section(root, "genesis")) {
    r.check_keys(*t, "genesis.", allowed("genesis"));
    r.fields(*t, "genesis", schema::genesis_fields(), g);
  }
  if (const auto* t = r.section(root, "contact")) {
    r.check_keys(*t, "contact.", allowed("contact"));
    r.fields(*t, "contact", schema::contact_fields(), m.contact);
  }
  // Strengths are applied after the mix's sigma_pb (cli: simulate), so they are kept aside.
  const std::set<std::string> strengths{"tensile_strength_mpa", "cohesion_mpa"};
  if (const auto* t = r.section(root, "bond")) {
    r.check_keys(*t, "bond.", allowed("bond", {"cohesion_ratio"}));
    r.fields(*t, "bond", schema::material_fields(), m);  // model
    r.fields(*t, "bond", schema::bond_fields(), m.bond, strengths);
    c.pb_strength_pa = r.number_of(*t, schema::bond_fields(), "tensile_strength_mpa");
    if (auto v = r.number_of(*t, schema::bond_fields(), "cohesion_mpa")) c.cohesion_pa = m.bond.cohesion_pa = *v;
    if (t->get("cohesion_mpa") && t->get("cohesion_ratio"))
      r.fail(*t->get("cohesion_ratio"), "bond.cohesion_ratio", "give cohesion_mpa or cohesion_ratio, not both");
    c.cohesion_ratio = r.number(*t, "bond.", "cohesion_ratio", 0, 100, true);
  }
  if (const auto* t = r.section(root, "flat_joint")) {
    FlatJointParams& j = m.flat_joint;
    r.check_keys(*t, "flat_joint.", allowed("flat_joint"));
    if (m.bond_model != bond::BondModelKind::FlatJoint)
      r.fail(*root.get("flat_joint"), "flat_joint", "a [flat_joint] table needs [bond] model = \"flat-joint\"");
    r.fields(*t, "flat_joint", schema::flat_joint_fields(), j, strengths);
    c.fj_tensile_pa = r.number_of(*t, schema::flat_joint_fields(), "tensile_strength_mpa");
    c.fj_cohesion_pa = r.number_of(*t, schema::flat_joint_fields(), "cohesion_mpa");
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
    r.check_keys(*t, "wall.", allowed("wall"));
    r.fields(*t, "wall", schema::wall_fields(), m.wall);
  }
  if (const auto* t = r.section(root, "test")) {
    r.check_keys(*t, "test.", allowed("test"));
    r.fields(*t, "test", schema::uniaxial_option_fields(), u);
    r.fields(*t, "test", schema::material_fields(), m);  // local_damping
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
