// SPDX-License-Identifier: MIT
// The field tables (dem/schema/records.hpp) and their drivers: JSON out -> in gives the same record,
// the TOML reader and validate() refuse exactly the same values (one range per field, the message
// naming file, line and key), and an HDF5 record carries every attribute of its tables, in the
// documented (generated) names and units, plus the common root attributes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "dem/config.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/lab_h5.hpp"
#include "dem/schema/docs.hpp"
#include "dem/schema/json.hpp"
#include "dem/schema/records.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
namespace schema = dem::schema;

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const dem::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

template <class R>
std::set<std::string> keys_of(schema::Table<R> table, const R& r) {
  const json j = schema::to_json(table, r);  // alive while its items are read
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  return keys;
}

template <class R>
json round_trip(schema::Table<R> table, const R& r) {
  const json j = schema::to_json(table, r);
  R back;
  schema::from_json(table, j, back, "test");
  return schema::to_json(table, back);
}

// Every key a task file has held before the tables (calib/src/task.cpp at 6e6001e): none may change.
TEST(Schema, JsonKeysOfTheTaskFilesKeepTheirNames) {
  const std::set<std::string> uniaxial{"strain_rate_per_s", "stop_fraction",  "max_strain", "time_step_safety",
                                       "sample_every_steps", "bond_seed",     "threads",    "keep_final_state",
                                       "measure_spheres"};  // measure_spheres: new, as in the other tests
  EXPECT_EQ(keys_of(schema::uniaxial_option_fields(), dem::lab::UniaxialOptions{}), uniaxial);
  const std::set<std::string> genesis{"shape", "width_m", "height_m", "depth_m", "void_count", "void_diameter_m",
                                      "resolution", "target_particles", "cutoff_m", "max_size_ratio",
                                      "target_porosity", "isotropic_stress_pa", "isotropic_tolerance",
                                      "equilibrium_ratio", "min_coordination", "floaters", "bond_gap_ratio", "seed",
                                      "threads", "max_relax_steps"};  // max_relax_steps: new (issue 14, the fine level)
  EXPECT_EQ(keys_of(schema::genesis_fields(), dem::GenesisOptions{}), genesis);
  const std::set<std::string> bending{"layout", "span_m", "roller_radius_m", "roller_friction",
                                      "fibre_strain_rate_per_s", "stop_fraction", "max_fibre_strain",
                                      "time_step_safety", "sample_every_steps", "bond_seed", "threads",
                                      "keep_final_state", "measure_spheres"};
  EXPECT_EQ(keys_of(schema::bending_option_fields(), dem::lab::BendingOptions{}), bending);
}

TEST(Schema, JsonRoundTripsEveryOptionRecord) {
  dem::MaterialParams m;
  m.bond.friction_angle_rad = 0.3;
  m.bond.cohesion_pa = 12.5e6;
  m.flat_joint.radial_elements = 2;
  m.flat_joint.gapped_fraction = 0.25;
  m.bond_model = dem::bond::BondModelKind::FlatJoint;
  m.local_damping = 0.65;
  EXPECT_EQ(round_trip(schema::bond_fields(), m.bond), schema::to_json(schema::bond_fields(), m.bond));
  EXPECT_EQ(round_trip(schema::flat_joint_fields(), m.flat_joint), schema::to_json(schema::flat_joint_fields(), m.flat_joint));
  EXPECT_EQ(round_trip(schema::material_fields(), m)["bond_model"], "flat-joint");
  EXPECT_EQ(round_trip(schema::material_fields(), m)["local_damping"], 0.65);

  dem::GenesisOptions g;
  g.geometry.shape = dem::Shape::HollowBlock;
  g.target_particles = 1234.0;
  g.seed = 18446744073709551615ull;  // the full unsigned range survives (no detour through double)
  const json gj = round_trip(schema::genesis_fields(), g);
  EXPECT_EQ(gj, schema::to_json(schema::genesis_fields(), g));
  EXPECT_EQ(gj["seed"].get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_TRUE(gj["cutoff_m"].is_null());
  EXPECT_EQ(gj["shape"], "hollow-block");

  dem::lab::UniaxialOptions u;
  u.measure_spheres = 7;
  u.bond_seed = 42;
  EXPECT_EQ(round_trip(schema::uniaxial_option_fields(), u)["measure_spheres"], 7);
  dem::lab::BendingOptions b;
  b.layout = dem::lab::BendingLayout::FourPoint;
  EXPECT_EQ(round_trip(schema::bending_option_fields(), b)["layout"], "4-point");
  dem::lab::BrazilianOptions z;
  z.jaw_radius_ratio = 1.5;
  EXPECT_EQ(round_trip(schema::brazilian_option_fields(), z), schema::to_json(schema::brazilian_option_fields(), z));
  dem::lab::DirectTensionOptions t;
  t.grip_layer_diameters = 2.0;
  EXPECT_EQ(round_trip(schema::tension_option_fields(), t), schema::to_json(schema::tension_option_fields(), t));
}

TEST(Schema, JsonReaderNamesTheFieldOfAMissingOrWrongValue) {
  json j = schema::to_json(schema::uniaxial_option_fields(), dem::lab::UniaxialOptions{});
  j.erase("measure_spheres");  // tasks written before it: the default
  dem::lab::UniaxialOptions u;
  EXPECT_NO_THROW(schema::from_json(schema::uniaxial_option_fields(), j, u, "task"));
  j.erase("max_strain");
  EXPECT_NE(input_error([&] { schema::from_json(schema::uniaxial_option_fields(), j, u, "task"); })
                .find("task: missing key 'max_strain'"),
            std::string::npos);
  json g = schema::to_json(schema::genesis_fields(), dem::GenesisOptions{});
  g["shape"] = "sphere";
  dem::GenesisOptions o;
  const auto msg = input_error([&] { schema::from_json(schema::genesis_fields(), g, o, "task"); });
  EXPECT_NE(msg.find("'shape' = \"sphere\": expected one of cube|cylinder|prism|hollow-block"), std::string::npos) << msg;
  g["shape"] = "cube";
  g["void_count"] = 2.5;
  EXPECT_NE(input_error([&] { schema::from_json(schema::genesis_fields(), g, o, "task"); }).find("'void_count'"),
            std::string::npos);
}

// The limits the issue found disagreeing: one range now, in both places.
TEST(Schema, TomlAndValidateAgreeOnFrictionAngleAndDamping) {
  const auto cfg = dem::parse_simulation_config("[bond]\nfriction_angle_deg = 89.995\n[test]\nlocal_damping = 0.995\n", "c.toml");
  EXPECT_NEAR(cfg.material.bond.friction_angle_rad, 89.995 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(cfg.material.local_damping, 0.995);
  EXPECT_TRUE(cfg.material.validate().empty());

  const auto angle = input_error([] { (void)dem::parse_simulation_config("mix = \"A\"\n[bond]\nfriction_angle_deg = 90\n", "c.toml"); });
  EXPECT_NE(angle.find("c.toml:3: field 'bond.friction_angle_deg': value 90 outside [0, 90) deg"), std::string::npos) << angle;
  const auto damping = input_error([] { (void)dem::parse_simulation_config("[test]\nlocal_damping = 1\n", "c.toml"); });
  EXPECT_NE(damping.find("c.toml:2: field 'test.local_damping': value 1 outside [0, 1)"), std::string::npos) << damping;

  dem::MaterialParams m;
  m.bond.friction_angle_rad = M_PI / 2.0;
  m.local_damping = 1.0;
  const auto problems = m.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("bond.friction_angle_rad = 1.5708 outside [0, 1.5708) rad"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("local_damping = 1 outside [0, 1)"), std::string::npos) << problems[1];
}

// For every TOML key of the material tables: a value just past either end of its range is refused by
// the TOML reader (naming the key) and, in SI, by validate(); a value inside is accepted by both.
template <class R>
void check_table_against_validate(schema::Table<R> table, R& part, const dem::MaterialParams& base, R dem::MaterialParams::*member) {
  for (const auto& f : table) {
    if (f.has(schema::kNoToml) || f.type == schema::Type::Text || !f.range.bounded()) continue;
    if (f.shown_key() == "tensile_strength_mpa" || f.shown_key() == "cohesion_mpa") continue;  // applied later
    const std::string key(f.shown_key());
    const std::string header = f.section() == "flat_joint" ? "[bond]\nmodel = \"flat-joint\"\n[flat_joint]\n"
                                                           : "[" + std::string(f.section()) + "]\n";
    const bool whole = f.type != schema::Type::Real;
    const double above = whole ? f.range.hi + 1 : f.range.hi * (1 + 1e-9) + 1e-12;
    const double below = whole ? f.range.lo - 1 : f.range.lo - 1e-9 * (1 + std::fabs(f.range.lo));
    for (const double si : {above, below}) {
      if (!std::isfinite(si)) continue;
      std::ostringstream text;
      text.precision(17);
      text << header << key << " = " << si / f.scale << "\n";
      const auto msg = input_error([&] { (void)dem::parse_simulation_config(text.str(), "r.toml"); });
      EXPECT_NE(msg.find("field '" + std::string(f.section()) + "." + key + "'"), std::string::npos) << text.str() << msg;
      dem::MaterialParams m = base;
      R copy = m.*member;
      ASSERT_TRUE(f.set(copy, whole ? schema::Value(static_cast<std::int64_t>(si)) : schema::Value(si))) << f.qualified();
      m.*member = copy;
      bool named = false;
      for (const auto& p : m.validate()) named = named || p.find(f.qualified()) != std::string::npos;
      EXPECT_TRUE(named) << f.qualified() << " = " << si << " passed validate()";
    }
  }
  (void)part;
}

TEST(Schema, EveryMaterialRangeIsOneRangeForTomlAndValidate) {
  dem::MaterialParams base;
  base.bond_model = dem::bond::BondModelKind::FlatJoint;
  check_table_against_validate(schema::contact_fields(), base.contact, base, &dem::MaterialParams::contact);
  check_table_against_validate(schema::bond_fields(), base.bond, base, &dem::MaterialParams::bond);
  check_table_against_validate(schema::flat_joint_fields(), base.flat_joint, base, &dem::MaterialParams::flat_joint);
  check_table_against_validate(schema::wall_fields(), base.wall, base, &dem::MaterialParams::wall);
}

// A uniaxial record written from a small synthetic result: every attribute of the tables is there,
// under the name the generated docs/hdf5_schema.md lists with its unit, and the root attributes are
// the common ones.
TEST(Schema, Hdf5RecordHasTheDocumentedAttributes) {
  dem::Packing p;
  p.geometry.shape = dem::Shape::Cube;
  p.position_m = {{0.01, 0.01, 0.01}};
  p.radius_m = {0.005};
  dem::GenesisOptions go;
  dem::MaterialParams m;
  dem::lab::UniaxialOptions o;
  dem::lab::UniaxialResult r;
  r.relax_steps = 321;
  r.peak_stress_pa = 12.5e6;
  r.curve.resize(2);
  r.curve[1].stress_pa = 3e6;
  r.curve[1].step = 20;
  const fs::path dir = demcal::test::temp_dir("schema_h5");
  const fs::path file = dir / "rec.h5";
  dem::io::write_lab_h5<dem::lab::UniaxialTraits>(
      file, {"Gravel A", "demcal simulate --mix 'Gravel A' --seed 3", 3, 2000.0, &go, &p, &m}, o, r);
  auto f = dem::h5::open_file(file);
  for (const char* a : {"schema", "demcal_version", "git_revision", "created_utc", "command_line"})
    EXPECT_TRUE(dem::h5::has_attr(f.id(), a)) << a;
  EXPECT_EQ(dem::h5::read_attr_string(f.id(), "command_line"), "demcal simulate --mix 'Gravel A' --seed 3");
  const std::string page = schema::hdf5_page();
  auto expect_group = [&](const char* group, auto table) {
    auto g = dem::h5::open_group(f.id(), group);
    for (const auto& fld : table) {
      if (fld.has(schema::kNoH5)) continue;
      EXPECT_TRUE(dem::h5::has_attr(g.id(), fld.h5_attr())) << group << "/" << fld.h5_attr();
      const std::string unit = fld.unit.empty() || fld.unit == "1" ? "-" : std::string(fld.unit);
      EXPECT_NE(page.find("| `" + fld.h5_attr() + "` | "), std::string::npos) << fld.h5_attr();
      EXPECT_NE(page.find("| `" + fld.h5_attr() + "` | " + (fld.type == schema::Type::Real   ? "float64"
                                                           : fld.type == schema::Type::Text ? "string"
                                                                                            : "int64") +
                          " | " + unit + " |"),
                std::string::npos)
          << fld.h5_attr() << " [" << unit << "]";
    }
  };
  expect_group("parameters", schema::uniaxial_option_fields());
  expect_group("parameters", schema::bond_fields());
  expect_group("summary", schema::uniaxial_result_fields());
  auto summary = dem::h5::open_group(f.id(), "summary");
  EXPECT_EQ(dem::h5::read_attr_int(summary.id(), "relax_steps"), 321);  // the uniaxial record has it now
  EXPECT_EQ(dem::h5::read_attr_double(summary.id(), "peak_stress_pa"), 12.5e6);
  auto par = dem::h5::open_group(f.id(), "parameters");
  EXPECT_FALSE(dem::h5::has_attr(par.id(), "flat_joint_radius_multiplier"));  // parallel bond: no flat-joint attrs
  auto curve = dem::h5::open_group(f.id(), "curve");
  for (const auto& c : schema::uniaxial_curve_fields()) {
    if (c.has(schema::kNoH5)) continue;
    EXPECT_EQ(dem::h5::dataset_shape(curve.id(), c.h5_attr()), (std::vector<std::size_t>{2u})) << c.h5_attr();
    const std::string unit = c.unit.empty() ? "1" : std::string(c.unit);
    EXPECT_NE(page.find("| `" + c.h5_attr() + "` | "), std::string::npos) << c.h5_attr();
    const dem::h5::Handle d{H5Dopen2(curve.id(), c.h5_attr().c_str(), H5P_DEFAULT), dem::h5::Handle::Kind::Dataset};
    EXPECT_EQ(dem::h5::read_attr_string(d.id(), "units"), unit) << c.h5_attr();
  }
  EXPECT_EQ(dem::h5::read_vector(curve.id(), "stress_pa"), (std::vector<double>{0.0, 3e6}));
  EXPECT_EQ(dem::h5::read_vector_int(curve.id(), "step"), (std::vector<std::int64_t>{0, 20}));
  auto gen = dem::h5::open_group(f.id(), "genesis");
  EXPECT_FALSE(dem::h5::has_attr(gen.id(), "depth_m"));  // a cube has none
  EXPECT_EQ(dem::h5::read_attr_int(gen.id(), "particles"), 1);
}

TEST(Schema, MaterialParametersAreSetByTheirConfigurationNameInDisplayUnits) {
  dem::MaterialParams m;
  EXPECT_EQ(dem::schema::set_material_value(m, "flat_joint.cohesion_mpa", 33.0), std::string());
  EXPECT_DOUBLE_EQ(m.flat_joint.cohesion_pa, 33e6);
  EXPECT_EQ(dem::schema::set_material_value(m, "contact.effective_modulus_gpa", 25.0), std::string());
  EXPECT_DOUBLE_EQ(m.contact.effective_modulus_pa, 25e9);
  EXPECT_DOUBLE_EQ(*dem::schema::get_material_value(m, "flat_joint.cohesion_mpa"), 33.0);
  EXPECT_EQ(dem::schema::set_material_value(m, "flat_joint.radial_elements", 2.0), std::string());
  EXPECT_EQ(m.flat_joint.radial_elements, 2);
  EXPECT_EQ(*dem::schema::set_material_value(m, "flat_joint.radial_elements", 2.5), "is not a whole number");
  const auto why = dem::schema::set_material_value(m, "bond.tensile_strength_mpa", -1.0);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("outside"), std::string::npos) << *why;
  EXPECT_NE(why->find("MPa"), std::string::npos) << *why;
  EXPECT_FALSE(dem::schema::set_material_value(m, "flat_joint.cohesion_pa", 1.0)) << "SI names are not configuration names";
  EXPECT_FALSE(dem::schema::set_material_value(m, "nope.x", 1.0));
  EXPECT_FALSE(dem::schema::get_material_value(m, "nope.x"));
}

}  // namespace
