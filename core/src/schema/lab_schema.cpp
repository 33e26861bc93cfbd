// SPDX-License-Identifier: MIT
// The field tables of the lab tests' options and results (dem/schema/records.hpp). Options: task
// JSON, HDF5 `/parameters` (the loading fields), TOML [test] (uniaxial). Results: HDF5 `/summary`.
#include <array>
#include <optional>

#include "dem/schema/records.hpp"
#include "dem/units.hpp"

namespace dem::schema {
namespace {

template <class R, std::size_t N, std::size_t M>
std::array<Field<R>, N + M> join(const std::array<Field<R>, N>& a, const std::array<Field<R>, M>& b) {
  std::array<Field<R>, N + M> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < M; ++i) out[N + i] = b[i];
  return out;
}

constexpr unsigned kRunControl = kNoH5 | kNoToml;  // how a run is carried out, not what is tested

/// The options every lab test has beyond its loading: sampling, bond draw, threads, final state, spheres.
template <class O>
auto run_control() {
  return std::to_array<Field<O>>({
      {.group = "", .key = "sample_every_steps", .unit = "1", .range = closed(1, 1e9),
       .doc = "steps between two points of the load curve", .flags = kRunControl, DEM_SCHEMA_MEMBER(O, sample_every_steps)},
      {.group = "", .key = "bond_seed", .unit = "1", .range = any(), .doc = "seed of the per-bond strength draw",
       .flags = kRunControl, DEM_SCHEMA_MEMBER(O, bond_seed)},
      {.group = "", .key = "threads", .unit = "1", .range = closed(0, 4096), .doc = "OpenMP threads (0 = all)",
       .flags = kRunControl, DEM_SCHEMA_MEMBER(O, threads)},
      {.group = "", .key = "keep_final_state", .unit = "", .range = any(),
       .doc = "keep positions, velocities and bonds at the end (HDF5 /particles, /bonds)", .flags = kRunControl,
       DEM_SCHEMA_MEMBER(O, keep_final_state)},
      {.group = "", .key = "measure_spheres", .unit = "1", .range = closed(0, 1000),
       .doc = "measurement spheres for the stress profile at the peak (0 = none)", .flags = kRunControl | kMayBeAbsent,
       DEM_SCHEMA_MEMBER(O, measure_spheres)},
  });
}

constexpr unsigned kResult = kNoToml | kNoCheck;

/// ok, peak_found, message: the status of every lab result.
template <class R>
auto status() {
  return std::to_array<Field<R>>({
      {.group = "", .key = "ok", .unit = "", .range = any(), .doc = "1: the run finished; 0: it diverged (message)",
       .flags = kResult, DEM_SCHEMA_MEMBER(R, ok)},
      {.group = "", .key = "peak_found", .unit = "", .range = any(),
       .doc = "1: stopped after a clear peak; 0: at the strain limit", .flags = kResult, DEM_SCHEMA_MEMBER(R, peak_found)},
      {.group = "", .key = "message", .unit = "", .range = any(), .doc = "why the run failed or stopped early",
       .flags = kResult, DEM_SCHEMA_MEMBER(R, message)},
  });
}

/// Particles, bonds, broken bonds, steps, time step, wall time, threads: the counts of every lab result.
template <class R>
auto counts() {
  return std::to_array<Field<R>>({
      {.group = "", .key = "particles", .unit = "1", .range = any(), .doc = "particles of the specimen",
       .flags = kResult, DEM_SCHEMA_MEMBER(R, particles)},
      {.group = "", .key = "bonds", .unit = "1", .range = any(), .doc = "bonds installed", .flags = kResult,
       DEM_SCHEMA_MEMBER(R, bonds)},
      {.group = "", .key = "broken_tension", .unit = "1", .range = any(), .doc = "bonds broken in tension",
       .display_key = "bonds_broken_tension", .h5_name = "bonds_broken_tension", .flags = kResult, DEM_SCHEMA_MEMBER(R, broken_tension)},
      {.group = "", .key = "broken_shear", .unit = "1", .range = any(), .doc = "bonds broken in shear",
       .display_key = "bonds_broken_shear", .h5_name = "bonds_broken_shear", .flags = kResult, DEM_SCHEMA_MEMBER(R, broken_shear)},
      {.group = "", .key = "steps", .unit = "1", .range = any(), .doc = "loading steps (after the relaxation)",
       .flags = kResult, DEM_SCHEMA_MEMBER(R, steps)},
      {.group = "", .key = "relax_steps", .unit = "1", .range = any(), .doc = "relaxation steps before the loading",
       .flags = kResult, DEM_SCHEMA_MEMBER(R, relax_steps)},
      {.group = "", .key = "dt_s", .unit = "s", .range = any(), .doc = "time step", .flags = kResult,
       DEM_SCHEMA_MEMBER(R, dt_s)},
      {.group = "", .key = "wall_seconds", .unit = "s", .range = any(), .doc = "wall time of the test",
       .display_key = "test_seconds", .flags = kResult, DEM_SCHEMA_MEMBER(R, wall_seconds)},
      {.group = "", .key = "threads", .unit = "1", .range = any(), .doc = "OpenMP threads used", .flags = kResult,
       DEM_SCHEMA_MEMBER(R, threads)},
  });
}

template <class R>
Field<R> density() {
  return {.group = "", .key = "particle_density_kg_m3", .unit = "kg/m^3", .range = any(),
          .doc = "particle density (mass = bulk density x specimen volume)", .flags = kResult,
          DEM_SCHEMA_MEMBER(R, particle_density_kg_m3)};
}

// ---- uniaxial ----

using UO = lab::UniaxialOptions;
const auto kUniaxialOptions = join(
    std::to_array<Field<UO>>({
        {.group = "", .key = "strain_rate_per_s", .unit = "1/s", .range = open_closed(0.0, 1e3),
         .doc = "platen closing speed / specimen height (both platens move)", .toml_section = "test",
         DEM_SCHEMA_MEMBER(UO, strain_rate_per_s)},
        {.group = "", .key = "stop_fraction", .unit = "1", .range = open_closed(0.0, 1.0),
         .doc = "stop after the peak once the stress < stop_fraction x peak", .toml_section = "test",
         DEM_SCHEMA_MEMBER(UO, stop_fraction)},
        {.group = "", .key = "max_strain", .unit = "1", .range = open_closed(0.0, 1.0),
         .doc = "hard stop (reported as no peak)", .toml_section = "test", DEM_SCHEMA_MEMBER(UO, max_strain)},
        {.group = "", .key = "time_step_safety", .unit = "1", .range = open_closed(0.0, 1.0),
         .doc = "dt = safety x critical time step", .toml_section = "test", DEM_SCHEMA_MEMBER(UO, time_step_safety)},
    }),
    run_control<UO>());

using UR = lab::UniaxialResult;
const auto kUniaxialResult = join(
    join(status<UR>(),
         std::to_array<Field<UR>>({
             {.group = "", .key = "peak_stress_pa", .unit = "Pa", .range = any(),
              .doc = "compressive strength: peak mean platen force / net cross-section", .display_key = "peak_stress_mpa",
              .display_unit = "MPa", .scale = units::kMPa, .flags = kResult, DEM_SCHEMA_MEMBER(UR, peak_stress_pa)},
             {.group = "", .key = "peak_stress_gross_pa", .unit = "Pa", .range = any(),
              .doc = "peak force / gross cross-section (= net except the hollow block)",
              .display_key = "peak_stress_gross_mpa", .display_unit = "MPa", .scale = units::kMPa, .flags = kResult,
              DEM_SCHEMA_MEMBER(UR, peak_stress_gross_pa)},
             {.group = "", .key = "strain_at_peak", .unit = "1", .range = any(), .doc = "axial strain at the peak",
              .flags = kResult, DEM_SCHEMA_MEMBER(UR, strain_at_peak)},
             {.group = "", .key = "young_modulus_pa", .unit = "Pa", .range = any(),
              .doc = "least-squares slope between 10 % and 50 % of the peak", .display_key = "young_modulus_gpa",
              .display_unit = "GPa", .scale = units::kGPa, .flags = kResult, DEM_SCHEMA_MEMBER(UR, young_modulus_pa)},
             {.group = "", .key = "poisson_ratio", .unit = "1", .range = any(),
              .doc = "lateral / axial strain slope over the same window", .flags = kResult,
              DEM_SCHEMA_MEMBER(UR, poisson_ratio)},
             {.group = "", .key = "platen_imbalance_at_peak", .unit = "1", .range = any(),
              .doc = "|F_top - F_bottom| / mean at the peak (< 0.02: quasi-static)", .flags = kResult,
              DEM_SCHEMA_MEMBER(UR, platen_imbalance_at_peak)},
             density<UR>(),
             {.group = "", .key = "cross_section_m2", .unit = "m^2", .range = any(),
              .doc = "net cross-section (voids excluded)", .display_key = "cross_section_mm2", .display_unit = "mm^2", .scale = 1e-6, .flags = kResult, DEM_SCHEMA_MEMBER(UR, cross_section_m2)},
             {.group = "", .key = "gross_cross_section_m2", .unit = "m^2", .range = any(), .doc = "outer outline",
              .display_key = "gross_cross_section_mm2", .display_unit = "mm^2", .scale = 1e-6, .flags = kResult, DEM_SCHEMA_MEMBER(UR, gross_cross_section_m2)},
             {.group = "", .key = "height_m", .unit = "m", .range = any(), .doc = "specimen height", .display_key = "height_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult,
              DEM_SCHEMA_MEMBER(UR, height_m)},
             {.group = "", .key = "modulus_degenerate", .unit = "", .range = any(),
              .doc = "1: the 10-50 % window held < 2 points (modulus 0 is no measurement)", .flags = kResult,
              DEM_SCHEMA_MEMBER(UR, modulus_degenerate)},
         })),
    counts<UR>());

// ---- Brazilian ----

using BO = lab::BrazilianOptions;
const auto kBrazilianOptions = join(
    std::to_array<Field<BO>>({
        {.group = "", .key = "loading_rate_per_s", .unit = "1/s", .range = open_closed(0.0, 1e3),
         .doc = "platen closing speed / diameter (each platen moves half of it)", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(BO, loading_rate_per_s)},
        {.group = "", .key = "platen_friction", .unit = "1", .range = closed(0.0, 10.0),
         .doc = "Coulomb friction of the platens", .flags = kNoToml, DEM_SCHEMA_MEMBER(BO, platen_friction)},
        {.group = "", .key = "jaw_radius_ratio", .unit = "1", .range = closed(0.0, 100.0),
         .doc = "0: flat platens; in (1, 100]: curved jaws of this radius / disc radius (ISRM 1978: 1.5)",
         .flags = kNoToml, DEM_SCHEMA_MEMBER(BO, jaw_radius_ratio)},
        {.group = "", .key = "stop_fraction", .unit = "1", .range = {0.0, 1.0, true, true},
         .doc = "stop after the peak once the force < stop_fraction x peak", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(BO, stop_fraction)},
        {.group = "", .key = "max_strain", .unit = "1", .range = {0.0, 1.0, true, true},
         .doc = "hard stop at this closure / diameter (no peak)", .flags = kNoToml, DEM_SCHEMA_MEMBER(BO, max_strain)},
        {.group = "", .key = "time_step_safety", .unit = "1", .range = open_closed(0.0, 1.0),
         .doc = "dt = safety x critical time step", .flags = kNoToml, DEM_SCHEMA_MEMBER(BO, time_step_safety)},
    }),
    run_control<BO>());

using BR = lab::BrazilianResult;
const auto kBrazilianResult = join(
    join(status<BR>(),
         std::to_array<Field<BR>>({
             {.group = "", .key = "tensile_strength_pa", .unit = "Pa", .range = any(), .doc = "2 F_peak / (pi D t)",
              .display_key = "tensile_strength_mpa", .display_unit = "MPa", .scale = units::kMPa, .flags = kResult,
              DEM_SCHEMA_MEMBER(BR, tensile_strength_pa)},
             {.group = "", .key = "peak_force_n", .unit = "N", .range = any(), .doc = "peak platen force",
              .display_key = "peak_force_kn", .display_unit = "kN", .scale = 1e3, .flags = kResult, DEM_SCHEMA_MEMBER(BR, peak_force_n)},
             {.group = "", .key = "displacement_at_peak_m", .unit = "m", .range = any(),
              .doc = "platen closure at the peak", .display_key = "displacement_at_peak_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(BR, displacement_at_peak_m)},
             {.group = "", .key = "platen_imbalance_at_peak", .unit = "1", .range = any(),
              .doc = "|F_a - F_b| / mean at the peak (< 0.02: quasi-static)", .flags = kResult,
              DEM_SCHEMA_MEMBER(BR, platen_imbalance_at_peak)},
             {.group = "", .key = "break_distance_along_load", .unit = "1", .range = any(),
              .doc = "median distance of the broken bonds from the axis along the load / R (0 split, 1 platens)",
              .flags = kResult, DEM_SCHEMA_MEMBER(BR, break_distance_along_load)},
             {.group = "", .key = "break_distance_at_peak", .unit = "1", .range = any(),
              .doc = "the same median over the bonds broken up to the peak (where the failure starts; NaN: none)",
              .flags = kResult | kMayBeAbsent, DEM_SCHEMA_MEMBER(BR, break_distance_at_peak)},
             {.group = "", .key = "diameter_m", .unit = "m", .range = any(), .doc = "disc diameter D",
              .display_key = "diameter_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(BR, diameter_m)},
             {.group = "", .key = "thickness_m", .unit = "m", .range = any(), .doc = "disc thickness t",
              .display_key = "thickness_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(BR, thickness_m)},
             density<BR>(),
         })),
    counts<BR>());

// ---- direct tension ----

using TO = lab::DirectTensionOptions;
const auto kTensionOptions = join(
    std::to_array<Field<TO>>({
        {.group = "", .key = "strain_rate_per_s", .unit = "1/s", .range = open_closed(0.0, 1e3),
         .doc = "grip opening speed / gauge length (each grip moves half of it)", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(TO, strain_rate_per_s)},
        {.group = "", .key = "grip_layer_diameters", .unit = "1", .range = open_closed(0.0, 10.0),
         .doc = "grip layer thickness in largest particle diameters", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(TO, grip_layer_diameters)},
        {.group = "", .key = "stop_fraction", .unit = "1", .range = {0.0, 1.0, true, true},
         .doc = "stop after the peak once the force < stop_fraction x peak", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(TO, stop_fraction)},
        {.group = "", .key = "max_strain", .unit = "1", .range = {0.0, 1.0, true, true},
         .doc = "hard stop (no peak)", .flags = kNoToml, DEM_SCHEMA_MEMBER(TO, max_strain)},
        {.group = "", .key = "time_step_safety", .unit = "1", .range = open_closed(0.0, 1.0),
         .doc = "dt = safety x critical time step", .flags = kNoToml, DEM_SCHEMA_MEMBER(TO, time_step_safety)},
    }),
    run_control<TO>());

using TR = lab::DirectTensionResult;
const auto kTensionResult = join(
    join(status<TR>(),
         std::to_array<Field<TR>>({
             {.group = "", .key = "tensile_strength_pa", .unit = "Pa", .range = any(), .doc = "peak force / cross-section",
              .display_key = "tensile_strength_mpa", .display_unit = "MPa", .scale = units::kMPa, .flags = kResult,
              DEM_SCHEMA_MEMBER(TR, tensile_strength_pa)},
             {.group = "", .key = "peak_force_n", .unit = "N", .range = any(), .doc = "peak grip force",
              .display_key = "peak_force_kn", .display_unit = "kN", .scale = 1e3, .flags = kResult, DEM_SCHEMA_MEMBER(TR, peak_force_n)},
             {.group = "", .key = "strain_at_peak", .unit = "1", .range = any(), .doc = "grip opening / gauge length",
              .flags = kResult, DEM_SCHEMA_MEMBER(TR, strain_at_peak)},
             {.group = "", .key = "young_modulus_pa", .unit = "Pa", .range = any(),
              .doc = "slope of stress on strain between 10 % and 50 % of the peak", .display_key = "young_modulus_gpa",
              .display_unit = "GPa", .scale = units::kGPa, .flags = kResult, DEM_SCHEMA_MEMBER(TR, young_modulus_pa)},
             {.group = "", .key = "modulus_degenerate", .unit = "", .range = any(),
              .doc = "1: the 10-50 % window held < 2 points (modulus 0 is no measurement)", .flags = kResult,
              DEM_SCHEMA_MEMBER(TR, modulus_degenerate)},
             {.group = "", .key = "grip_imbalance_at_peak", .unit = "1", .range = any(),
              .doc = "|F_bottom - F_top| / mean at the peak (< 0.02: quasi-static)", .flags = kResult,
              DEM_SCHEMA_MEMBER(TR, grip_imbalance_at_peak)},
             {.group = "", .key = "fracture_position", .unit = "1", .range = any(),
              .doc = "median height of the breaks after the peak between the grip faces (0 bottom, 1 top)",
              .flags = kResult, DEM_SCHEMA_MEMBER(TR, fracture_position)},
             {.group = "", .key = "cross_section_m2", .unit = "m^2", .range = any(), .doc = "cross-section",
              .display_key = "cross_section_mm2", .display_unit = "mm^2", .scale = 1e-6, .flags = kResult, DEM_SCHEMA_MEMBER(TR, cross_section_m2)},
             {.group = "", .key = "gauge_length_m", .unit = "m", .range = any(), .doc = "distance of the grip faces",
              .display_key = "gauge_length_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(TR, gauge_length_m)},
             {.group = "", .key = "grip_thickness_m", .unit = "m", .range = any(), .doc = "thickness of a grip layer",
              .display_key = "grip_thickness_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(TR, grip_thickness_m)},
             {.group = "", .key = "grip_particles_bottom", .unit = "1", .range = any(), .doc = "particles of the bottom grip",
              .flags = kResult, DEM_SCHEMA_MEMBER(TR, grip_particles_bottom)},
             {.group = "", .key = "grip_particles_top", .unit = "1", .range = any(), .doc = "particles of the top grip",
              .flags = kResult, DEM_SCHEMA_MEMBER(TR, grip_particles_top)},
             density<TR>(),
         })),
    counts<TR>());

// ---- bending ----

std::optional<lab::BendingLayout> parse_layout(std::string_view s) {
  if (s == lab::to_string(lab::BendingLayout::ThreePoint)) return lab::BendingLayout::ThreePoint;
  if (s == lab::to_string(lab::BendingLayout::FourPoint)) return lab::BendingLayout::FourPoint;
  return std::nullopt;
}

using NO = lab::BendingOptions;
constexpr unsigned kNotInParameters = kNoH5 | kNoToml;  // /parameters holds what the run used (bending_geometry_fields)
const auto kBendingOptions = join(
    std::to_array<Field<NO>>({
        {.group = "", .key = "layout", .unit = "", .range = any(), .doc = "3-point or 4-point (third points) bending",
         .choices = "3-point|4-point", .flags = kNotInParameters,
         DEM_SCHEMA_ENUM(NO, layout, lab::to_string, parse_layout)},
        {.group = "", .key = "span_m", .unit = "m", .range = closed(0.0, 100.0), .doc = "support span L (0: 3 h)",
         .display_key = "span_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kNotInParameters, DEM_SCHEMA_MEMBER(NO, span_m)},
        {.group = "", .key = "roller_radius_m", .unit = "m", .range = open_closed(0.0, 10.0),
         .doc = "radius of the supports and loading rollers", .display_key = "roller_radius_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kNotInParameters,
         DEM_SCHEMA_MEMBER(NO, roller_radius_m)},
        {.group = "", .key = "roller_friction", .unit = "1", .range = closed(0.0, 10.0),
         .doc = "Coulomb friction of the particle-roller contacts", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(NO, roller_friction)},
        {.group = "", .key = "fibre_strain_rate_per_s", .unit = "1/s", .range = open_closed(0.0, 1e3),
         .doc = "elastic rate of the extreme-fibre strain (roller speed v = rate L^2 / (6 h))", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(NO, fibre_strain_rate_per_s)},
        {.group = "", .key = "stop_fraction", .unit = "1", .range = {0.0, 1.0, true, true},
         .doc = "stop once the load has stayed < stop_fraction x peak for 3,000 steps after the peak",
         .flags = kNoToml, DEM_SCHEMA_MEMBER(NO, stop_fraction)},
        {.group = "", .key = "max_fibre_strain", .unit = "1", .range = {0.0, 1.0, true, true},
         .doc = "hard stop: roller travel = max L^2 / (6 h) (no peak)", .flags = kNoToml,
         DEM_SCHEMA_MEMBER(NO, max_fibre_strain)},
        {.group = "", .key = "time_step_safety", .unit = "1", .range = open_closed(0.0, 1.0),
         .doc = "dt = safety x critical time step", .flags = kNoToml, DEM_SCHEMA_MEMBER(NO, time_step_safety)},
    }),
    run_control<NO>());

using NR = lab::BendingResult;
const auto kBendingGeometry = std::to_array<Field<NR>>({
    {.group = "", .key = "layout", .unit = "", .range = any(), .doc = "3-point or 4-point", .choices = "3-point|4-point",
     .flags = kResult, DEM_SCHEMA_ENUM(NR, layout, lab::to_string, parse_layout)},
    {.group = "", .key = "span_m", .unit = "m", .range = any(), .doc = "support span L used", .display_key = "span_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult,
     DEM_SCHEMA_MEMBER(NR, span_m)},
    {.group = "", .key = "load_span_m", .unit = "m", .range = any(), .doc = "distance of the loading rollers (0: 3-point)",
     .display_key = "load_span_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(NR, load_span_m)},
    {.group = "", .key = "roller_radius_m", .unit = "m", .range = any(), .doc = "roller radius used", .display_key = "roller_radius_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult,
     DEM_SCHEMA_MEMBER(NR, roller_radius_m)},
    {.group = "", .key = "loading_speed_mps", .unit = "m/s", .range = any(), .doc = "closing speed of the rollers",
     .display_key = "loading_speed_mm_per_s", .display_unit = "mm/s", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(NR, loading_speed_mps)},
});

const auto kBendingResult = join(
    join(status<NR>(),
         std::to_array<Field<NR>>({
             {.group = "", .key = "length_m", .unit = "m", .range = any(), .doc = "beam length (x)", .display_key = "length_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, length_m)},
             {.group = "", .key = "width_m", .unit = "m", .range = any(), .doc = "beam width b (y)", .display_key = "width_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, width_m)},
             {.group = "", .key = "height_m", .unit = "m", .range = any(), .doc = "beam height h (z)", .display_key = "height_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, height_m)},
             {.group = "", .key = "peak_force_n", .unit = "N", .range = any(), .doc = "peak load", .display_key = "peak_force_kn", .display_unit = "kN", .scale = 1e3, .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, peak_force_n)},
             {.group = "", .key = "deflection_at_peak_m", .unit = "m", .range = any(),
              .doc = "net midspan deflection at the peak", .display_key = "deflection_at_peak_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(NR, deflection_at_peak_m)},
             {.group = "", .key = "flexural_strength_pa", .unit = "Pa", .range = any(),
              .doc = "modulus of rupture: 3-point 3 F L / (2 b h^2), 4-point F L / (b h^2) (EN 12390-5)",
              .display_key = "flexural_strength_mpa", .display_unit = "MPa", .scale = units::kMPa, .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, flexural_strength_pa)},
             {.group = "", .key = "stiffness_n_per_m", .unit = "N/m", .range = any(),
              .doc = "slope of load on net deflection, 40-70 % of the peak", .display_key = "stiffness_kn_per_mm", .display_unit = "kN/mm", .scale = 1e6, .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, stiffness_n_per_m)},
             {.group = "", .key = "failure_x_m", .unit = "m", .range = any(),
              .doc = "x of the first macro-crack (NaN: no bond broke)", .display_key = "failure_x_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(NR, failure_x_m)},
             {.group = "", .key = "failure_offset_m", .unit = "m", .range = any(), .doc = "failure_x - midspan",
              .display_key = "failure_offset_mm", .display_unit = "mm", .scale = units::kMillimetre, .flags = kResult, DEM_SCHEMA_MEMBER(NR, failure_offset_m)},
             {.group = "", .key = "force_imbalance_at_peak", .unit = "1", .range = any(),
              .doc = "|F_load - F_supports| / mean at the peak (< 0.02: quasi-static)", .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, force_imbalance_at_peak)},
             {.group = "", .key = "broken_tension_at_peak", .unit = "1", .range = any(),
              .doc = "bonds broken in tension at the peak", .display_key = "bonds_broken_tension_at_peak", .h5_name = "bonds_broken_tension_at_peak", .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, broken_tension_at_peak)},
             {.group = "", .key = "broken_shear_at_peak", .unit = "1", .range = any(),
              .doc = "bonds broken in shear at the peak", .display_key = "bonds_broken_shear_at_peak", .h5_name = "bonds_broken_shear_at_peak", .flags = kResult,
              DEM_SCHEMA_MEMBER(NR, broken_shear_at_peak)},
         })),
    counts<NR>());

// ---- load curves ----

template <class P>
auto curve_counts() {
  return std::to_array<Field<P>>({
      {.group = "", .key = "step", .unit = "1", .range = any(), .doc = "loading step", .flags = kResult,
       DEM_SCHEMA_MEMBER(P, step)},
      {.group = "", .key = "broken_tension", .unit = "1", .range = any(), .doc = "bonds broken in tension so far",
       .flags = kResult, DEM_SCHEMA_MEMBER(P, broken_tension)},
      {.group = "", .key = "broken_shear", .unit = "1", .range = any(), .doc = "bonds broken in shear so far",
       .flags = kResult, DEM_SCHEMA_MEMBER(P, broken_shear)},
  });
}

using CP = lab::CurvePoint;
const auto kUniaxialCurve = join(
    std::to_array<Field<CP>>({
        {.group = "", .key = "strain", .unit = "1", .range = any(), .doc = "axial strain, compression positive",
         .flags = kResult, DEM_SCHEMA_MEMBER(CP, strain)},
        {.group = "", .key = "stress_pa", .unit = "Pa", .range = any(),
         .doc = "mean platen force / net cross-section, compression positive", .display_key = "stress_mpa", .display_unit = "MPa", .scale = units::kMPa, .flags = kResult,
         DEM_SCHEMA_MEMBER(CP, stress_pa)},
        {.group = "", .key = "lateral_strain", .unit = "1", .range = any(),
         .doc = "lateral strain of the gauge particles, extension positive", .flags = kResult,
         DEM_SCHEMA_MEMBER(CP, lateral_strain)},
        {.group = "", .key = "time_s", .unit = "s", .range = any(), .doc = "time since the loading began",
         .flags = kResult, DEM_SCHEMA_MEMBER(CP, time_s)},
        {.group = "", .key = "top_force_n", .unit = "N", .range = any(), .doc = "force on the top platen",
         .flags = kResult, DEM_SCHEMA_MEMBER(CP, top_force_n)},
        {.group = "", .key = "bottom_force_n", .unit = "N", .range = any(), .doc = "force on the bottom platen",
         .flags = kResult, DEM_SCHEMA_MEMBER(CP, bottom_force_n)},
        {.group = "", .key = "kinetic_energy_j", .unit = "J", .range = any(), .doc = "kinetic energy (not stored)",
         .flags = kResult | kNoH5, DEM_SCHEMA_MEMBER(CP, kinetic_energy_j)},
    }),
    curve_counts<CP>());

using LP = lab::LoadPoint;
auto load_curve(std::string_view side_a, std::string_view side_b, std::string_view displacement,
                                    std::string_view stress) {
  return join(
      std::to_array<Field<LP>>({
          {.group = "", .key = "displacement_m", .unit = "m", .range = any(), .doc = displacement, .flags = kResult,
           DEM_SCHEMA_MEMBER(LP, displacement_m)},
          {.group = "", .key = "force_n", .unit = "N", .range = any(), .doc = "mean of the two sides' forces",
           .flags = kResult, DEM_SCHEMA_MEMBER(LP, force_n)},
          {.group = "", .key = "stress_pa", .unit = "Pa", .range = any(), .doc = stress, .flags = kResult,
           DEM_SCHEMA_MEMBER(LP, stress_pa)},
          {.group = "", .key = "force_a_n", .unit = "N", .range = any(), .doc = "force of the first side",
           .h5_name = side_a, .flags = kResult, DEM_SCHEMA_MEMBER(LP, force_a_n)},
          {.group = "", .key = "force_b_n", .unit = "N", .range = any(), .doc = "force of the second side",
           .h5_name = side_b, .flags = kResult, DEM_SCHEMA_MEMBER(LP, force_b_n)},
          {.group = "", .key = "time_s", .unit = "s", .range = any(), .doc = "time since the loading began",
           .flags = kResult, DEM_SCHEMA_MEMBER(LP, time_s)},
      }),
      curve_counts<LP>());
}
const auto kBrazilianCurve = load_curve("platen_a_force_n", "platen_b_force_n", "platen closure", "2 F / (pi D t)");
const auto kTensionCurve = load_curve("bottom_grip_force_n", "top_grip_force_n", "grip opening", "F / A");

using BP = lab::BendingPoint;
const auto kBendingCurve = join(
    std::to_array<Field<BP>>({
        {.group = "", .key = "deflection_m", .unit = "m", .range = any(),
         .doc = "net midspan deflection at mid-height, relative to the supports", .flags = kResult,
         DEM_SCHEMA_MEMBER(BP, deflection_m)},
        {.group = "", .key = "roller_travel_m", .unit = "m", .range = any(),
         .doc = "loading rollers' approach to the supports (with the indentation)", .flags = kResult,
         DEM_SCHEMA_MEMBER(BP, roller_travel_m)},
        {.group = "", .key = "force_n", .unit = "N", .range = any(), .doc = "total load on the loading roller(s)",
         .flags = kResult, DEM_SCHEMA_MEMBER(BP, force_n)},
        {.group = "", .key = "support_force_n", .unit = "N", .range = any(), .doc = "total reaction of the supports",
         .flags = kResult, DEM_SCHEMA_MEMBER(BP, support_force_n)},
        {.group = "", .key = "time_s", .unit = "s", .range = any(), .doc = "time since the loading began",
         .flags = kResult, DEM_SCHEMA_MEMBER(BP, time_s)},
    }),
    curve_counts<BP>());

}  // namespace

Table<lab::CurvePoint> uniaxial_curve_fields() { return kUniaxialCurve; }
Table<lab::LoadPoint> brazilian_curve_fields() { return kBrazilianCurve; }
Table<lab::LoadPoint> tension_curve_fields() { return kTensionCurve; }
Table<lab::BendingPoint> bending_curve_fields() { return kBendingCurve; }

Table<lab::UniaxialOptions> uniaxial_option_fields() { return kUniaxialOptions; }
Table<lab::UniaxialResult> uniaxial_result_fields() { return kUniaxialResult; }
Table<lab::BrazilianOptions> brazilian_option_fields() { return kBrazilianOptions; }
Table<lab::BrazilianResult> brazilian_result_fields() { return kBrazilianResult; }
Table<lab::DirectTensionOptions> tension_option_fields() { return kTensionOptions; }
Table<lab::DirectTensionResult> tension_result_fields() { return kTensionResult; }
Table<lab::BendingOptions> bending_option_fields() { return kBendingOptions; }
Table<lab::BendingResult> bending_geometry_fields() { return kBendingGeometry; }
Table<lab::BendingResult> bending_result_fields() { return kBendingResult; }

}  // namespace dem::schema
