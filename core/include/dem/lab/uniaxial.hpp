// SPDX-License-Identifier: MIT
#pragma once
/// Virtual uniaxial compression test ([GyurkoNemes2018], [MasonryBlockDEM]): lateral walls of the genesis vessel removed,
/// parallel bonds installed, the specimen squeezed between two rigid frictionless platens moving
/// at a constant strain rate until the stress has dropped below a fraction of its peak.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/bonds.hpp"
#include "dem/genesis.hpp"
#include "dem/lab/loading.hpp"
#include "dem/material.hpp"
#include "dem/system.hpp"
#include "dem/vec3.hpp"

namespace dem::lab {

struct UniaxialProgress {
  double strain = 0.0, stress_pa = 0.0, peak_stress_pa = 0.0;
  std::size_t broken = 0;
  std::uint64_t step = 0;
};

struct UniaxialOptions : LoadingOptions {  ///< measure_spheres: along x at mid-height (profile at the peak)
  // dt = 0.8 x the critical step, the default timestepSafetyCoefficient of YADE's
  // GlobalStiffnessTimeStepper (YADE 2023.02a, docs/sources.md); the peak stress is converged there
  // (docs/performance.md: seeds 1-10 at 0.3, 0.5 and 0.8).
  UniaxialOptions() { time_step_safety = 0.8; }
  double strain_rate_per_s = 0.5;      ///< platen closing speed / specimen height (both platens move)
  double stop_fraction = 0.7;          ///< stop after the peak once stress < stop_fraction * peak
  double max_strain = 0.02;            ///< hard stop (reported as "no peak")
  std::function<void(const UniaxialProgress&)> progress;  ///< called about every 500 steps
};

struct CurvePoint {
  double strain = 0.0;          ///< axial, compression positive
  double stress_pa = 0.0;       ///< mean platen force / net cross-section, compression positive
  double lateral_strain = 0.0;  ///< extension positive (gauge particles at the lateral faces)
  double time_s = 0.0;
  double top_force_n = 0.0, bottom_force_n = 0.0;
  std::uint64_t step = 0;
  std::uint64_t broken_tension = 0, broken_shear = 0;
  double kinetic_energy_j = 0.0;
};

/// ok, peak_found, message, counts, steps, dt, the profile (along x at mid-height at the sample with
/// the largest stress) and the final state: LoadingSummary (lab/loading.hpp).
struct UniaxialResult : LoadingSummary {
  double peak_stress_pa = 0.0;    ///< = compressive strength, on the net cross-section
  double peak_stress_gross_pa = 0.0;  ///< peak force / gross cross-section (= net except hollow block)
  double strain_at_peak = 0.0;
  double young_modulus_pa = 0.0;  ///< least-squares slope between 10 % and 50 % of the peak
  double poisson_ratio = 0.0;     ///< lateral / axial strain slope over the same window
  bool modulus_degenerate = false;  ///< the 10-50 % window held < 2 distinct points: modulus 0 is no measurement
  double platen_imbalance_at_peak = 0.0;  ///< |F_top - F_bottom| / mean: quasi-static check (< 0.02 good)
  double particle_density_kg_m3 = 0.0;
  double cross_section_m2 = 0.0, height_m = 0.0;  ///< net cross-section (voids excluded)
  double gross_cross_section_m2 = 0.0;            ///< outer outline
  double mean_coordination = 0.0; ///< bonds per particle at the start
  std::vector<CurvePoint> curve;
};

/// The specimen of a lab test: particles of the packing (density from the bulk density), the
/// genesis vessel's end walls as platens (lateral walls removed), parallel bonds installed.
[[nodiscard]] dem::System make_bonded_specimen(const Packing& packing, double bulk_density_kg_m3,
                                          const MaterialParams& material, std::uint64_t bond_seed, int threads);

/// Relaxation of a specimen before loading (vessel removed, platens/grips held still): steps until
/// the unbalanced-force ratio is below 1e-3 (checked every 100 steps) or 3,000 steps have run.
/// Returns false when the system failed (s.health() says why).
[[nodiscard]] bool relax_specimen(dem::System& s);

/// Runs the test on a packing; bulk density sets the particle density (mass = rho_bulk * V).
/// A numerical failure is returned as ok == false with a message naming the likely cause.
[[nodiscard]] UniaxialResult run_uniaxial(const Packing& packing, double bulk_density_kg_m3,
                                          const MaterialParams& material, const UniaxialOptions& options);

}  // namespace dem::lab
