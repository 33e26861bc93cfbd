// SPDX-License-Identifier: MIT
#pragma once
/// The DEM system: particles, walls, contacts and parallel bonds, advanced by explicit central
/// differences (leapfrog) with local non-viscous damping (Cundall 1987; PFC). Interaction forces are
/// computed per pair and gathered per particle in a fixed order, so results are bit-identical for
/// any number of threads.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/bonds.hpp"
#include "dem/material.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/wall.hpp"

namespace dem {
namespace detail {
struct ForceSources;  // core/src/integrate_batch.hpp
}

/// A force and a torque on one particle: the sum of its block's pairs in a step, or what one pair
/// of another block exerted on it (System's force accumulation, below).
struct ForceSlot {
  Vec3 force_n, torque_nm;
};

struct Energies {
  double kinetic_j = 0.0;        ///< translational + rotational
  double contact_strain_j = 0.0; ///< linear contacts (normal + shear springs)
  double bond_strain_j = 0.0;    ///< intact parallel bonds
  double wall_strain_j = 0.0;    ///< particle-wall springs
  [[nodiscard]] double total() const { return kinetic_j + contact_strain_j + bond_strain_j + wall_strain_j; }
};

/// Why a run stopped early; empty when healthy.
struct Health {
  bool ok = true;
  std::string message;
};

class System {
 public:
  Particles particles;
  std::vector<Wall> walls;
  MaterialParams material;
  Bonds bonds;
  Vec3 gravity_mps2;
  double time_s = 0.0;
  double dt_s = 0.0;
  std::uint64_t steps = 0;
  double skin_m = 0.0;  ///< Verlet skin; 0 = choose 0.2 * smallest radius at the first rebuild
  int threads = 0;      ///< OpenMP threads; 0 = all available
  /// Background viscous damping, fraction of the velocity removed per step (genesis only: it also
  /// stops rattlers in free flight, which local damping cannot touch). 0 for the lab tests.
  double background_damping_per_step = 0.0;

  /// Installs a bond between every pair whose gap is <= gap_tolerance_m (Potyondy & Cundall 2004:
  /// bonds where the gap is below a tolerance). Strengths are drawn per bond from normal distributions
  /// truncated at > 0 (redrawn), seeded by `seed`. Replaces any existing bonds. Returns the count.
  std::size_t install_bonds(double gap_tolerance_m, std::uint64_t seed);

  /// dt = safety * min over particles of sqrt(m / K_t) and sqrt(I / K_r), with K the sum of the
  /// stiffnesses acting on the particle (contacts in overlap, intact bonds, walls). Particles with
  /// fewer than `assumed_coordination` active links are given that many equal-size contacts.
  [[nodiscard]] double critical_time_step(double safety = 0.5, int assumed_coordination = 6) const;

  /// Advances one step. Returns false (and sets health()) on NaN or runaway motion.
  bool step();
  /// Advances up to n steps; stops early when unhealthy.
  bool run(std::uint64_t n);

  [[nodiscard]] const Health& health() const { return health_; }
  [[nodiscard]] Energies energies() const;
  /// Mean |F_unbalanced| / mean |F_contact| over non-kinematic particles (PFC equilibrium ratio).
  [[nodiscard]] double unbalanced_force_ratio() const;
  /// Number of pairs in contact (overlap) or bonded, per particle (walls excluded).
  [[nodiscard]] std::vector<std::uint32_t> coordination() const;
  [[nodiscard]] std::size_t interaction_count() const { return pair_.size(); }
  /// Interactions currently carrying force (overlapping or intact bond).
  [[nodiscard]] std::size_t active_interaction_count() const;
  /// Forces the broad phase to be redone at the next step (after particles or walls were edited).
  void invalidate_neighbors() { neighbors_valid_ = false; }
  /// Radii grew by at most dr since the last step: counted like a displacement against the skin.
  void note_radius_growth(double dr_m) {
    max_disp_since_rebuild_m_ += dr_m;
    radius_growth_since_rebuild_m_ += dr_m;
  }
  /// Total force and torque on particle i in the last step (zero before the first): summed again
  /// from what the step left, in the order the step summed them, so the same bits it used.
  [[nodiscard]] Vec3 last_force(std::size_t i) const;
  [[nodiscard]] Vec3 last_torque(std::size_t i) const;
  /// Threads actually used by the parallel loops.
  [[nodiscard]] int threads_used() const;

  /// Read-only view of the interactions for measurement (Love-Weber stress, lab/measurement.hpp):
  /// the pairs (i < j) of the last step and the force pair k exerted on its particle i (zero when
  /// out of contact). Written by the force loop (24 bytes per pair and step), read here for nothing.
  [[nodiscard]] const std::vector<Pair>& interaction_pairs() const { return pair_; }
  [[nodiscard]] Vec3 interaction_force_on_i(std::size_t k) const { return pair_force_[k]; }
  /// A particle-wall contact at the current positions.
  struct WallContact {
    std::uint32_t wall = 0, particle = 0;
    Vec3 point_m;              ///< middle of the overlap
    Vec3 force_on_particle_n;  ///< normal spring plus the stored shear (friction) force
  };
  /// Every particle-wall contact, recomputed from the current state in a separate pass
  /// (core/src/system_views.cpp); not used by the time step.
  [[nodiscard]] std::vector<WallContact> wall_contacts() const;

 private:
  void rebuild_neighbors();
  [[nodiscard]] double max_displacement_since_rebuild() const;  // largest |x - x at the rebuild|
  void compute_interactions();
  template <class Model>
  void compute_interactions_with(Model& model);
  void compute_walls();
  void classify_pairs();
  bool integrate();
  [[nodiscard]] ForceSlot particle_sum(std::size_t i) const;  // force and torque on i in the last step
  // Particles 0 .. summed_count() have sums of the last step (none before the first; an added one not yet).
  [[nodiscard]] std::size_t summed_count() const { return std::min(accum_.size(), particles.size()); }
  [[nodiscard]] detail::ForceSources force_sources() const;
  // The two threaded phases of a step, each with its own cuts and busy times (below).
  enum Phase : std::size_t { kPairPass = 0, kIntegrate = 1 };
  [[nodiscard]] std::array<std::size_t, 2> thread_blocks(Phase ph, int t, int nt) const;  // [first, last) block of thread t
  [[nodiscard]] std::size_t pair_count_cut(int q, int nt) const;
  void prepare_thread_cuts(int nt);
  void rebalance_threads();
  void note_busy(Phase ph, double started);  // in a parallel region: this thread busy since `started`
  // The force blocks (below): how many, and the particles [block_begin, block_end) of one.
  [[nodiscard]] std::size_t block_count() const { return pair_block_begin_.empty() ? 0 : pair_block_begin_.size() - 1; }
  [[nodiscard]] std::size_t block_begin(std::size_t blk) const { return blk << block_shift_; }
  [[nodiscard]] std::size_t block_end(std::size_t blk) const {
    return std::min(particles.size(), (blk + 1) << block_shift_);
  }

  // Interaction list (pairs within the skin plus every intact bond), sorted by (i, j).
  std::vector<Pair> pair_;
  std::vector<Vec3> shear_force_;   // linear-contact shear history, force on i
  std::vector<std::int32_t> bond_of_;  // bond index or -1
  // Pair indices (increasing within each block) with an engaged bond, and the rest: made at each
  // rebuild and once the bonds broken since then reach 0.2 % of the engaged list.
  std::vector<std::uint32_t> bonded_pairs_, loose_pairs_;
  std::size_t stale_bonded_ = 0;  // bonds broken since the lists were made (still in bonded_pairs_)
  // Force accumulation (issue 13). The particles are cut into fixed blocks of 2^block_shift_
  // consecutive indices, a size that depends on the particle count only; the pairs whose first end i
  // lies in block b are stepped together, in a fixed order (the loose pairs, then the engaged bonds,
  // each in increasing pair order), and add their force and torques straight into accum_ of i and,
  // when j lies in the same block, of j. A pair whose j lies in another block writes its share into
  // its own slot of foreign_ (foreign_of_[k]); particle p's slots are foreign_[foreign_offset_[p] ..
  // foreign_offset_[p + 1]) in increasing pair order, and integrate() adds them after accum_[p]. Every block's sums are in the same order for any thread count, and
  // the pass writes only cache-resident sums and the cross-block slots.
  unsigned block_shift_ = 8;
  std::vector<ForceSlot> accum_;                    // per particle: its block's pairs this step
  std::vector<ForceSlot> foreign_;                  // per cross-block pair: the share of j
  std::vector<std::uint32_t> foreign_of_;           // per pair: its slot in foreign_ (cross-block only)
  std::vector<std::uint32_t> foreign_offset_;       // per particle, n + 1
  std::vector<Vec3> pair_force_;                    // per pair: the force on i in the last step
  std::vector<std::uint32_t> pair_block_begin_;     // per block (+1): first pair with i in it
  std::vector<std::uint32_t> loose_block_begin_, bonded_block_begin_;  // the same, in the two lists
  // In phase ph, thread q runs blocks [thread_cut_[ph][q], thread_cut_[ph][q + 1]); each phase's cuts
  // move by its own measured busy times (rebalance_threads), which changes the speed of a step, never
  // its result: a block's sums are the same whichever thread made them or integrates them.
  std::array<std::vector<std::size_t>, 2> thread_cut_;
  std::vector<std::array<double, 8>> thread_busy_;  // per thread (a cache line each): seconds per phase
  unsigned balance_steps_ = 0;
  std::vector<std::vector<std::uint32_t>> wall_candidates_;
  std::vector<std::vector<Vec3>> wall_shear_;  // per wall, per candidate slot (index by particle)
  std::vector<Vec3> wall_force_, wall_torque_;  // per particle: the walls' share of the last step
  std::vector<Vec3> wall_point_at_rebuild_;
  std::vector<double> wall_radius_at_rebuild_;
  std::vector<std::vector<BreakEvent>> broken_scratch_;  // per-thread break events of one step
  // Bound on the largest displacement since the rebuild (the sum of the per-step maxima, plus any
  // radius growth); when it reaches the skin, the displacements themselves are checked against the
  // positions at the rebuild before the list is rebuilt (issue 13).
  double max_disp_since_rebuild_m_ = 0.0;
  double radius_growth_since_rebuild_m_ = 0.0;
  std::vector<Vec3> position_at_rebuild_;
  bool neighbors_valid_ = false;
  double min_radius_ = 0.0;
  Health health_;
};

}  // namespace dem
