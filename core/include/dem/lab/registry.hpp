// SPDX-License-Identifier: MIT
#pragma once
/// The list of virtual lab tests: the one place that says which tests exist, their names (task
/// JSON, calibration outcomes, `simulate --test`), the specimen shapes they take and what their
/// strength is. `demcal simulate`, the calibration tasks (calib/task.hpp: calib::LabTest is this
/// LabTest) and the studies read it; each test's loading lives in its own files
/// (lab/<test>.hpp, src/lab/<test>.cpp) on the loading driver (lab/loading.hpp).
/// Adding a test: docs/dev/adding_a_lab_test.md.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "dem/genesis.hpp"

namespace dem::lab {

/// Which virtual lab test runs; a calibration outcome's peak_stress_pa is that test's strength.
enum class LabTest {
  Uniaxial,       ///< run_uniaxial (lab/uniaxial.hpp): compressive strength, E, nu
  Brazilian,      ///< run_brazilian (lab/brazilian.hpp): sigma_t = 2F / (pi D t) (a cylinder packing)
  DirectTension,  ///< run_direct_tension (lab/direct_tension.hpp): sigma_t = F / A, E in tension
  Bending         ///< run_bending (lab/bending.hpp, a prism packing): modulus of rupture (EN 12390-5)
};

/// One `simulate --test` value: a test and, for a test with variants, which one (bending: 3 or 4 points).
struct LabTestVariant {
  std::string_view name;         ///< "bending3"
  std::string_view description;  ///< note in the help text after the name (may be empty)
};

/// Bit of a Shape in LabTestInfo::shapes.
[[nodiscard]] constexpr unsigned shape_bit(Shape s) { return 1u << static_cast<unsigned>(s); }
inline constexpr unsigned kAnyShape = shape_bit(Shape::Cube) | shape_bit(Shape::Cylinder) | shape_bit(Shape::Prism) |
                                      shape_bit(Shape::HollowBlock);

struct LabTestInfo {
  LabTest test;
  std::string_view name;      ///< task JSON, outcomes, HDF5: "uniaxial" | "brazilian" | "tension" | "bending"
  std::string_view title;     ///< "uniaxial compression"
  std::string_view strength;  ///< what its strength is
  unsigned shapes;            ///< the specimen shapes it takes (shape_bit)
  /// The shape `simulate` gives the specimen when none is asked for (nullopt: the configuration's).
  std::optional<Shape> default_shape;
  std::array<LabTestVariant, 2> variants;  ///< `simulate --test` values (an empty name: no second)
  /// `simulate` without --height-mm: height = this x width (the Brazilian disc: t = D/2); 0: the configuration's.
  double default_height_ratio = 0.0;
};

/// Every lab test, one line each (in the order `simulate --help` lists them).
inline constexpr std::array<LabTestInfo, 4> kLabTests{{
    {LabTest::Uniaxial, "uniaxial", "uniaxial compression", "compressive strength (peak stress on the net section)",
     kAnyShape, std::nullopt, {{{"uniaxial", "default"}, {}}}},
    {LabTest::Bending, "bending", "bending", "flexural strength (modulus of rupture, EN 12390-5)",
     shape_bit(Shape::Prism), std::nullopt,
     {{{"bending3", ""}, {"bending4", "prism beam along x"}}}},
    {LabTest::Brazilian, "brazilian", "Brazilian test", "splitting tensile strength 2F / (pi D t)",
     shape_bit(Shape::Cylinder), Shape::Cylinder, {{{"brazilian", "disc D x D/2 between platens"}, {}}}, 0.5},
    {LabTest::DirectTension, "tension", "direct tension", "tensile strength F / A",
     kAnyShape & ~shape_bit(Shape::HollowBlock), std::nullopt, {{{"tension", "pulled by grip layers"}, {}}}},
}};

/// The registry line of a test.
[[nodiscard]] const LabTestInfo& info(LabTest t);
/// "uniaxial" -> LabTest::Uniaxial (the names of kLabTests); nullopt otherwise.
[[nodiscard]] std::optional<LabTest> parse_lab_test(std::string_view name);
[[nodiscard]] std::string_view to_string(LabTest t);  ///< its name
/// "uniaxial|bending|brazilian|tension" (for messages).
[[nodiscard]] std::string lab_test_names();

/// A `simulate --test` value: the test and the variant's index (0 or 1).
struct VariantRef {
  LabTest test;
  std::size_t variant = 0;
};
[[nodiscard]] std::optional<VariantRef> parse_variant(std::string_view name);
/// "uniaxial|bending3|bending4|brazilian|tension" in the order of kLabTests (sep between names;
/// with_descriptions: "name (description)" where it has one).
[[nodiscard]] std::string variant_names(std::string_view sep = "|", bool with_descriptions = false);
/// True when the test takes a specimen of this shape.
[[nodiscard]] bool takes_shape(LabTest t, Shape s);
/// "cube|cylinder|prism": the shapes the test takes.
[[nodiscard]] std::string shape_names(LabTest t);

}  // namespace dem::lab
