// SPDX-License-Identifier: MIT
// A tiny simulation through the installed package: two uniaxial compressions of a small Light N
// cube at sigma_pb = 5 and 20 MPa on the same packing. A bonded-particle specimen's strength rises
// with its bond strength (Potyondy & Cundall 2004), and the estimator predicts Gravel A's Table 2
// value within the paper's 3.5 % (Gyurko & Nemes Table 3). Exit 0 when both hold.
#include <cstdio>

#include "calib/task.hpp"
#include "dem/genesis.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/material.hpp"
#include "dem/mix.hpp"
#include "estimator/model.hpp"

int main() {
  const dem::MixTable table = dem::load_mix_table(std::string(DEMCAL_DATASETS) + "/no_fines_concrete.csv");
  const dem::Mix& mix = table.find("Light N");
  dem::GenesisOptions g;
  g.geometry.width_m = g.geometry.height_m = 0.05;
  g.target_particles = 250;
  g.seed = 1;
  g.threads = 1;  // one OpenMP thread: quick on a busy machine, and results do not depend on it
  const dem::Packing packing = dem::generate_packing(mix.fractions, g);
  double peak[2];
  const double sigma_mpa[2] = {5.0, 20.0};
  for (int i = 0; i < 2; ++i) {
    dem::lab::UniaxialOptions o;
    o.bond_seed = 1;
    o.threads = 1;
    const auto r = dem::lab::run_uniaxial(packing, mix.density_kg_m3,
                                          dem::with_bond_strength(dem::MaterialParams{}, sigma_mpa[i] * 1e6), o);
    if (!r.ok) {
      std::fprintf(stderr, "run failed: %s\n", r.message.c_str());
      return 3;
    }
    peak[i] = r.peak_stress_pa / 1e6;
    std::printf("%zu particles, sigma_pb %.1f MPa: peak %.3f MPa\n", r.particles, sigma_mpa[i], peak[i]);
  }
  const dem::Mix& gravel = table.find("Gravel A");
  const double pb = estimator::predict_pb_pa(estimator::kPaperTable3,
                                             {gravel.aggregate, gravel.grading, gravel.density_kg_m3, gravel.fc_pa}) / 1e6;
  std::printf("estimator, Gravel A: %.3f MPa (Table 2: 24.5 MPa)\n", pb);
  const bool stronger = peak[1] > peak[0];
  const bool estimator_ok = pb > 24.5 * 0.965 && pb < 24.5 * 1.035;
  std::printf("%s\n", stronger && estimator_ok ? "ok" : "FAILED");
  return stronger && estimator_ok ? 0 : 1;
}
