// SPDX-License-Identifier: MIT
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>
#include <variant>

#include "dem/bond/parallel_bond.hpp"
#include "dem/contact/linear_contact.hpp"
#include "dem/error.hpp"
#include "dem/random.hpp"
#include "dem/units.hpp"
#include "contact_batch.hpp"
#include "integrate_batch.hpp"
#include "parallel_bond_batch.hpp"

namespace dem {

int System::threads_used() const { return threads > 0 ? threads : omp_get_max_threads(); }

std::size_t System::install_bonds(double gap_tolerance_m, std::uint64_t seed) {
  bonds.clear();
  if (material.bond_model == bond::BondModelKind::FlatJoint) {
    bonds.model.emplace<bond::FlatJointModel>().reset(material.flat_joint);
  } else {
    bonds.model.emplace<bond::ParallelBondModel>().reset(material.bond);
  }
  const auto& p = particles;
  const auto candidates = find_pairs(p.position_m, p.radius_m, gap_tolerance_m);
  std::visit(
      [&](auto& model) {
        Rng rng(seed, std::decay_t<decltype(model)>::kRandomStream);
        for (const Pair& pr : candidates) {
          const Vec3 dv = p.position_m[pr[1]] - p.position_m[pr[0]];
          const double d = norm(dv);
          const double ri = p.radius_m[pr[0]], rj = p.radius_m[pr[1]];
          if (d - ri - rj > gap_tolerance_m) continue;
          const bond::BondSite site{ri, rj, d, dv * (1.0 / d), contact::linear_normal_stiffness(material.contact, ri, rj)};
          const auto status = model.install(site, rng);
          if (!status) continue;
          bonds.ends.push_back(pr);
          bonds.rest_distance_m.push_back(d);
          bonds.status.push_back(*status);
          bonds.engaged.push_back(1);
        }
      },
      bonds.model);
  neighbors_valid_ = false;
  return bonds.size();
}

double System::critical_time_step(double safety, int assumed_coordination) const {
  const std::size_t n = particles.size();
  if (n == 0) return 0.0;
  const auto& p = particles;
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  std::vector<int> links(n, 0);
  const double ratio_c = material.contact.stiffness_ratio;
  auto add_contact = [&](std::uint32_t i, std::uint32_t j) {
    const double kn = contact::linear_normal_stiffness(material.contact, p.radius_m[i], p.radius_m[j]);
    const double ks = kn / ratio_c;
    for (std::uint32_t a : {i, j}) {
      kt[a] += kn + ks;
      kr[a] += ks * p.radius_m[a] * p.radius_m[a];
      ++links[a];
    }
  };
  const auto pairs = find_pairs(p.position_m, p.radius_m, 0.0);
  for (const Pair& pr : pairs) add_contact(pr[0], pr[1]);
  std::visit(
      [&](const auto& model) {
        for (std::size_t b = 0; b < bonds.size(); ++b) {
          if (!bonds.engaged[b]) continue;
          const auto [i, j] = bonds.ends[b];
          for (std::uint32_t a : {i, j}) {
            const bond::LinkStiffness k = model.stiffness(b, p.radius_m[a]);
            kt[a] += k.translational_n_per_m;
            kr[a] += k.rotational_nm_per_rad;
            ++links[a];
          }
        }
      },
      bonds.model);
  double dt = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radius_m[i];
    const double kn_self = contact::linear_normal_stiffness(material.contact, r, r);
    const double missing = std::max(0, assumed_coordination - links[i]);
    double ktot = kt[i] + missing * kn_self * (1.0 + 1.0 / ratio_c);
    double krot = kr[i] + missing * kn_self / ratio_c * r * r;
    const double kw = material.wall.modulus_pa * units::kPi * r;  // one wall contact
    ktot += kw;
    krot += material.wall.friction > 0.0 ? kw / ratio_c * r * r : 0.0;
    const double m = p.mass_kg[i];
    const double inertia = 0.4 * m * r * r;
    dt = std::min(dt, std::sqrt(m / ktot));
    if (krot > 0.0) dt = std::min(dt, std::sqrt(inertia / krot));
  }
  return safety * dt;
}

void System::rebuild_neighbors() {
  const auto& p = particles;
  const std::size_t n = p.size();
  if (skin_m <= 0.0) {
    double rmin = std::numeric_limits<double>::max();
    for (double r : p.radius_m) rmin = std::min(rmin, r);
    skin_m = 0.2 * rmin;
  }
  min_radius_ = std::numeric_limits<double>::max();
  for (double r : p.radius_m) min_radius_ = std::min(min_radius_, r);

  std::vector<Pair> intact;
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (bonds.engaged[b]) intact.push_back(bonds.ends[b]);
  std::sort(intact.begin(), intact.end());
  std::vector<Pair> fresh = merge_pairs(find_pairs(p.position_m, p.radius_m, skin_m, threads_used()), intact);

  // Carry the shear history of pairs that stay in the list (both lists are sorted).
  std::vector<Vec3> shear(fresh.size());
  for (std::size_t a = 0, b = 0; a < fresh.size() && b < pair_.size();) {
    if (pair_[b] < fresh[a]) {
      ++b;
    } else if (fresh[a] < pair_[b]) {
      ++a;
    } else {
      shear[a] = shear_force_[b];
      ++a;
      ++b;
    }
  }
  // Bond index of each pair.
  std::vector<std::int32_t> bond_of(fresh.size(), -1);
  {
    std::vector<std::pair<Pair, std::int32_t>> by_pair;
    by_pair.reserve(bonds.size());
    for (std::size_t b = 0; b < bonds.size(); ++b)
      if (bonds.engaged[b]) by_pair.push_back({bonds.ends[b], static_cast<std::int32_t>(b)});
    std::sort(by_pair.begin(), by_pair.end());
    for (std::size_t a = 0, b = 0; a < fresh.size() && b < by_pair.size();) {
      if (by_pair[b].first < fresh[a]) {
        ++b;
      } else if (fresh[a] < by_pair[b].first) {
        ++a;
      } else {
        bond_of[a] = by_pair[b].second;
        ++a;
        ++b;
      }
    }
  }
  pair_ = std::move(fresh);
  shear_force_ = std::move(shear);
  bond_of_ = std::move(bond_of);
  const std::size_t m = pair_.size();

  // Force accumulation blocks (system.hpp): about n / 32 particles each, at least 256, a power of
  // two; from the particle count alone, so that every thread count sums in the same order.
  block_shift_ = 8;
  while ((std::size_t{1} << block_shift_) * 32 < n) ++block_shift_;
  const std::size_t nblocks = n == 0 ? 0 : ((n - 1) >> block_shift_) + 1;
  pair_block_begin_.assign(nblocks + 1, static_cast<std::uint32_t>(m));
  for (std::size_t k = m; k-- > 0;) pair_block_begin_[pair_[k][0] >> block_shift_] = static_cast<std::uint32_t>(k);
  for (std::size_t b = nblocks; b-- > 0;) pair_block_begin_[b] = std::min(pair_block_begin_[b], pair_block_begin_[b + 1]);
  // The cross-block pairs' slots, per second end j in increasing pair order (the list is sorted).
  foreign_offset_.assign(n + 1, 0);
  for (const Pair& pr : pair_)
    if ((pr[0] ^ pr[1]) >> block_shift_) ++foreign_offset_[pr[1] + 1];
  for (std::size_t i = 0; i < n; ++i) foreign_offset_[i + 1] += foreign_offset_[i];
  // Each cross-block pair's slot, in the order integrate() reads them: by particle j, and for each j
  // in increasing pair order (the list is sorted), so that a thread's integrate reads its particles'
  // slots as one forward stream (those written by the other thread included) rather than scattered.
  foreign_of_.assign(m, 0);
  {
    std::vector<std::uint32_t> fill(foreign_offset_.begin(), foreign_offset_.end() - 1);
    for (std::size_t k = 0; k < m; ++k)
      if ((pair_[k][0] ^ pair_[k][1]) >> block_shift_) foreign_of_[k] = fill[pair_[k][1]]++;
  }
  foreign_.assign(foreign_offset_[n], {});
  pair_force_.assign(m, {});
  accum_.assign(n, {});
  classify_pairs();

  // Wall candidates: particles within the skin of each wall.
  wall_candidates_.assign(walls.size(), {});
  if (wall_shear_.size() != walls.size()) wall_shear_.assign(walls.size(), {});
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (wall_shear_[w].size() != n) wall_shear_[w].assign(n, {});
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 nrm;
      const double d = wall_distance(walls[w], p.position_m[i], nrm);
      if (d < p.radius_m[i] + skin_m) {
        wall_candidates_[w].push_back(static_cast<std::uint32_t>(i));
      } else {
        wall_shear_[w][i] = {};
      }
    }
  }
  wall_force_.assign(n, {});
  wall_torque_.assign(n, {});
  wall_point_at_rebuild_.resize(walls.size());
  wall_radius_at_rebuild_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    wall_point_at_rebuild_[w] = walls[w].point_m;
    wall_radius_at_rebuild_[w] = walls[w].radius_m;
  }
  max_disp_since_rebuild_m_ = 0.0;
  radius_growth_since_rebuild_m_ = 0.0;
  position_at_rebuild_ = p.position_m;
  neighbors_valid_ = true;
}

double System::max_displacement_since_rebuild() const {
  const auto& x = particles.position_m;
  const std::size_t n = x.size();
  double d2 = 0.0;
  const int nthreads = threads_used();
#pragma omp parallel for schedule(static) num_threads(nthreads) reduction(max : d2) if (nthreads > 1)
  for (std::size_t i = 0; i < n; ++i) d2 = std::max(d2, norm2(x[i] - position_at_rebuild_[i]));
  return std::sqrt(d2);
}

// Thread q's run of force blocks starts where the pair count reaches q / nt of the list, so that the
// runs carry about equal work (blocks of equal particle counts do not: about 53 / 47 at 20,000
// particles); rebalance_threads() then moves the cuts by measured time, for the pair pass and for
// integrate separately. The result of a step does not depend on the split, only its speed does.
std::size_t System::pair_count_cut(int q, int nt) const {
  const std::size_t nblocks = block_count();
  if (q <= 0) return 0;
  if (q >= nt) return nblocks;
  const std::size_t m = pair_.size();
  const std::size_t target = m * static_cast<std::size_t>(q) / static_cast<std::size_t>(nt);
  // First block starting at or after the target, or the one before it if that start is nearer.
  const auto it = std::lower_bound(pair_block_begin_.begin(), pair_block_begin_.end() - 1, target);
  auto b = static_cast<std::size_t>(it - pair_block_begin_.begin());
  if (b > 0 && target - pair_block_begin_[b - 1] < (b < nblocks ? pair_block_begin_[b] : m) - target) --b;
  return b;
}

std::array<std::size_t, 2> System::thread_blocks(Phase ph, int t, int nt) const {
  if (nt <= 1) return {0, block_count()};
  const auto q = static_cast<std::size_t>(t);
  const auto& cut = thread_cut_[ph];
  if (cut.size() == static_cast<std::size_t>(nt) + 1 && cut.back() == block_count()) return {cut[q], cut[q + 1]};
  return {pair_count_cut(t, nt), pair_count_cut(t + 1, nt)};
}

// The cuts for nt threads: kept while the block count and nt stay (rebuilds do not move them),
// otherwise made from the pair counts, the same for both phases.
void System::prepare_thread_cuts(int nt) {
  const auto size = static_cast<std::size_t>(nt) + 1;
  if (thread_cut_[kPairPass].size() != size || thread_cut_[kPairPass].back() != block_count()) {
    for (auto& cut : thread_cut_) {
      cut.resize(size);
      for (int q = 0; q <= nt; ++q) cut[static_cast<std::size_t>(q)] = pair_count_cut(q, nt);
    }
    thread_busy_.assign(size - 1, {});
    balance_steps_ = 0;
  }
}

// Every 16 steps, each cut of each phase moves one block toward the thread that was busier in that
// phase, when their busy times differ by more than 1.2 of that thread's time per block (the move then
// narrows the gap): the two vCPUs of this project's VM ran the same 1-thread step 27 % apart (18
// December 2026), which an equal split of the work leaves as idle time on the faster one. The phases
// are balanced apart because a barrier ends each: at 20,000 particles on 2 threads, one cut for both
// left the second thread integrating 2x longer than the first (presumably the particles that the
// first thread's pairs read come back from the other core; not measured) while the first was the
// slower in the pair pass.
void System::rebalance_threads() {
  const std::size_t nt = thread_busy_.size();
  if (nt < 2 || ++balance_steps_ < 16) return;
  balance_steps_ = 0;
  for (const Phase ph : {kPairPass, kIntegrate}) {
    auto& cut = thread_cut_[ph];
    for (std::size_t q = 1; q < nt; ++q) {
      const double ta = thread_busy_[q - 1][ph], tb = thread_busy_[q][ph];
      const std::size_t na = cut[q] - cut[q - 1], nb = cut[q + 1] - cut[q];
      if (tb > ta && nb > 1 && tb - ta > 1.2 * tb / static_cast<double>(nb)) {
        ++cut[q];
      } else if (ta > tb && na > 1 && ta - tb > 1.2 * ta / static_cast<double>(na)) {
        --cut[q];
      }
    }
  }
  for (auto& b : thread_busy_) b = {};
}

// The calling thread's time on its blocks of phase ph since `started` (omp_get_wtime).
void System::note_busy(Phase ph, double started) {
  const auto q = static_cast<std::size_t>(omp_get_thread_num());
  if (q < thread_busy_.size()) thread_busy_[q][ph] += omp_get_wtime() - started;
}

void System::compute_interactions() {
  std::visit([this](auto& model) { compute_interactions_with(model); }, bonds.model);
}

// One pass over the pairs for the installed bond model (one dispatch per step, none per pair).
template <class Model>
void System::compute_interactions_with(Model& model) {
  const auto& p = particles;
  const double dt = dt_s;
  const ContactParams& cp = material.contact;
  const int nthreads = threads_used();
  auto& broken = broken_scratch_;
  broken.resize(static_cast<std::size_t>(nthreads));
  for (auto& v : broken) v.clear();
  const detail::PairOutputs out{accum_.data(), pair_force_.data(), foreign_.data(), foreign_of_.data(), block_shift_};
  auto clear_block = [&](std::size_t blk) {
    std::fill(accum_.begin() + static_cast<std::ptrdiff_t>(block_begin(blk)),
              accum_.begin() + static_cast<std::ptrdiff_t>(block_end(blk)), ForceSlot{});
  };
  // One pair of the list, any model (scalar): skipped when neither bonded nor overlapping.
  auto pair_step = [&](std::size_t k, std::vector<BreakEvent>& my_broken) {
    const std::uint32_t i = pair_[k][0], j = pair_[k][1];
    const double ri = p.radius_m[i], rj = p.radius_m[j];
    const std::int32_t b = bond_of_[k];
    const bool bonded = b >= 0 && bonds.engaged[static_cast<std::size_t>(b)];
    const Vec3 d = p.position_m[j] - p.position_m[i];
    if (!bonded && norm2(d) >= (ri + rj) * (ri + rj)) {
      shear_force_[k] = {};
      out.add_nothing(static_cast<std::uint32_t>(k), i, j);
      return;
    }
    const contact::PairGeometry g =
        contact::pair_geometry(p.position_m[i], p.position_m[j], p.velocity_mps[i], p.velocity_mps[j],
                               p.angular_velocity_radps[i], p.angular_velocity_radps[j], ri, rj, dt);
    Vec3 f{}, mom{};
    if (g.gap_m < 0.0 && (Model::kWithLinearContact || !bonded)) {
      const double kn = bonded ? model.contact_kn(static_cast<std::size_t>(b)) : contact::linear_normal_stiffness(cp, ri, rj);
      f += contact::linear_contact_force(cp, kn, g, shear_force_[k], dt);
    } else {
      shear_force_[k] = {};
    }
    if (bonded) {
      const bond::StepSite at{time_s, p.position_m[i] + g.normal * g.lever_i_m};
      model.update(static_cast<std::size_t>(b), g, at, bonds, f, mom, my_broken);
    }
    out.add(static_cast<std::uint32_t>(k), i, j, f, cross(g.normal * g.lever_i_m, f) + mom,
            cross(g.normal * g.lever_j_m, f) - mom);
  };
  // Any block may run on any thread (each writes only its own sums, pairs and slots, system.hpp);
  // each thread steps its run of blocks (thread_blocks), the first thread the walls before its own
  // (they read only the positions and velocities, and write their own sums; a serial pass after this
  // one was 2.6 % of a 2-thread step at 20,000 particles, and twice its 1-thread time).
  // step_block(blk, my_broken) steps the pairs of one block for the installed model.
  auto pass_over_blocks = [&](auto&& step_block) {
#pragma omp parallel num_threads(nthreads) if (nthreads > 1)
    {
      const double started = omp_get_wtime();
      // This thread's break records, looked up once per step rather than once per bonded pair.
      std::vector<BreakEvent>& my_broken = broken[static_cast<std::size_t>(omp_get_thread_num())];
      if (omp_get_thread_num() == 0) compute_walls();
      const auto [first, last] = thread_blocks(kPairPass, omp_get_thread_num(), omp_get_num_threads());
      for (std::size_t blk = first; blk < last; ++blk) {
        clear_block(blk);
        step_block(blk, my_broken);
      }
      note_busy(kPairPass, started);
    }
  };
  if constexpr (std::is_same_v<Model, bond::ParallelBondModel>) {
    // The block's pairs without an engaged bond (contact_batch.cpp), then its engaged parallel bonds
    // (parallel_bond_batch.cpp), four at a time: the same operations per pair as pair_step.
    const detail::BondBatchContext ctx{p.position_m.data(), p.velocity_mps.data(), p.angular_velocity_radps.data(),
                                       p.radius_m.data(), pair_.data(), bond_of_.data(), shear_force_.data(),
                                       out, dt, time_s, cp};
    pass_over_blocks([&](std::size_t blk, std::vector<BreakEvent>& my_broken) {
      detail::step_loose_pairs(ctx, loose_pairs_.data() + loose_block_begin_[blk],
                               loose_block_begin_[blk + 1] - loose_block_begin_[blk],
                               [&](std::uint32_t k) { pair_step(k, my_broken); });
      detail::step_engaged_parallel_bonds(ctx, model, bonds, bonded_pairs_.data() + bonded_block_begin_[blk],
                                          bonded_block_begin_[blk + 1] - bonded_block_begin_[blk], my_broken,
                                          [&](std::uint32_t k) { pair_step(k, my_broken); });
    });
  } else {
    pass_over_blocks([&](std::size_t blk, std::vector<BreakEvent>& my_broken) {
      for (std::size_t k = pair_block_begin_[blk]; k < pair_block_begin_[blk + 1]; ++k) pair_step(k, my_broken);
    });
  }
  std::size_t nb = 0;
  for (const auto& v : broken) nb += v.size();
  if (nb > 0) {
    std::vector<BreakEvent> all;
    for (auto& v : broken) all.insert(all.end(), v.begin(), v.end());
    std::sort(all.begin(), all.end(), [](const BreakEvent& a, const BreakEvent& c) {
      return a.bond != c.bond ? a.bond < c.bond : a.element < c.element;
    });
    bonds.events.insert(bonds.events.end(), all.begin(), all.end());
    // The broken bonds' pairs leave the engaged list once they are 0.2 % of it (until then their groups
    // take the scalar path, which gives the same bits): classifying is a serial pass over every pair,
    // about a tenth of a 2-thread step at 20,000 particles, and bonds break in most post-peak steps.
    stale_bonded_ += nb;
    if (stale_bonded_ * 512 > bonded_pairs_.size()) classify_pairs();
  }
}

void System::classify_pairs() {
  stale_bonded_ = 0;
  bonded_pairs_.clear();
  loose_pairs_.clear();
  const std::size_t nblocks = block_count();
  loose_block_begin_.assign(nblocks + 1, 0);
  bonded_block_begin_.assign(nblocks + 1, 0);
  for (std::size_t blk = 0; blk < nblocks; ++blk) {
    loose_block_begin_[blk] = static_cast<std::uint32_t>(loose_pairs_.size());
    bonded_block_begin_[blk] = static_cast<std::uint32_t>(bonded_pairs_.size());
    for (std::size_t k = pair_block_begin_[blk]; k < pair_block_begin_[blk + 1]; ++k) {
      const std::int32_t b = bond_of_[k];
      (b >= 0 && bonds.engaged[static_cast<std::size_t>(b)] ? bonded_pairs_ : loose_pairs_).push_back(static_cast<std::uint32_t>(k));
    }
  }
  loose_block_begin_[nblocks] = static_cast<std::uint32_t>(loose_pairs_.size());
  bonded_block_begin_[nblocks] = static_cast<std::uint32_t>(bonded_pairs_.size());
}

void System::compute_walls() {
  const auto& p = particles;
  const double dt = dt_s;
  const double mu = material.wall.friction;
  const double ratio = material.contact.stiffness_ratio;
  // Only the candidates can carry a wall force (every other entry has been zero since the rebuild),
  // so only theirs are cleared: they stay readable until the next step (last_force()).
  for (const auto& cand : wall_candidates_)
    for (std::uint32_t i : cand) wall_force_[i] = wall_torque_[i] = {};
  for (std::size_t w = 0; w < walls.size(); ++w) {
    Wall& wall = walls[w];
    wall.force_n = {};
    wall.normal_force_n = 0.0;
    wall.contacts = 0;
    wall.contact_stiffness_n_per_m = 0.0;
    for (std::uint32_t i : wall_candidates_[w]) {
      Vec3 n;
      const double dist = wall_distance(wall, p.position_m[i], n);
      const double r = p.radius_m[i];
      const double overlap = r - dist;
      if (overlap <= 0.0) {
        wall_shear_[w][i] = {};
        continue;
      }
      const double kn = material.wall.modulus_pa * units::kPi * r;  // PFC wall contact, L = R
      const double fn = kn * overlap;
      Vec3 f = n * fn;
      Vec3 torque{};
      if (mu > 0.0) {
        // Velocity of the particle's contact point relative to the wall, in the contact plane.
        const Vec3 vw = wall.shape == WallShape::Plane            ? wall.velocity_mps
                        : wall.shape == WallShape::CylinderInside ? wall.velocity_mps + n * (-wall.radial_velocity_mps)
                                                                  : wall.velocity_mps + n * wall.radial_velocity_mps;
        const Vec3 lever = n * (-(r - 0.5 * overlap));
        const Vec3 vc = p.velocity_mps[i] + cross(p.angular_velocity_radps[i], lever) - vw;
        const Vec3 vt = vc - n * dot(vc, n);
        Vec3& fs = wall_shear_[w][i];
        fs -= n * dot(fs, n);
        fs -= vt * (kn / ratio * dt);
        const double lim = mu * fn;
        if (norm2(fs) > lim * lim) fs *= lim / norm(fs);
        f += fs;
        torque = cross(lever, fs);
      }
      wall_force_[i] += f;
      wall_torque_[i] += torque;
      wall.force_n -= f;
      wall.normal_force_n += fn;
      wall.contact_stiffness_n_per_m += kn;
      ++wall.contacts;
    }
  }
}

detail::ForceSources System::force_sources() const {
  return {wall_force_.data(), wall_torque_.data(), particles.mass_kg.data(), accum_.data(), foreign_.data(),
          foreign_offset_.data(), gravity_mps2};
}

// The force and torque on particle i in the last step: summed again, in the order the step summed
// them (integrate_batch.hpp), so the same bits it used; nothing else keeps them.
ForceSlot System::particle_sum(std::size_t i) const { return detail::particle_sum(force_sources(), i); }

// Zero before the first step and for a particle added since the last one (the sums are per the
// particles of the last step; a particle edit rebuilds them at the next step).
Vec3 System::last_force(std::size_t i) const {
  return i < summed_count() ? particle_sum(i).force_n : Vec3{};
}
Vec3 System::last_torque(std::size_t i) const {
  return i < summed_count() ? particle_sum(i).torque_nm : Vec3{};
}

bool System::integrate() {
  auto& p = particles;
  const std::size_t n = p.size();
  const double dt = dt_s;
  const detail::IntegrateContext ctx{p.position_m.data(), p.velocity_mps.data(), p.angular_velocity_radps.data(),
                                     p.radius_m.data(), p.inv_mass_per_kg.data(), p.inv_inertia_per_kgm2.data(),
                                     p.kinematic.data(), force_sources(), dt, material.local_damping,
                                     1.0 - background_damping_per_step};
  double vmax2 = 0.0;  // max |v|^2 over the particles
  int fast = 0;        // some particle may have moved more than 10 % of its radius (checked below)
  const int nthreads = threads_used();
  // By force blocks, split among the threads by the integrate cuts (rebalance_threads); four particles
  // at a time (integrate_batch.cpp).
#pragma omp parallel num_threads(nthreads) reduction(max : vmax2) reduction(| : fast) if (nthreads > 1)
  {
    const double started = omp_get_wtime();
    detail::IntegrateExtremes x;
    const auto [first, last] = thread_blocks(kIntegrate, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t blk = first; blk < last; ++blk)
      detail::advance_particles(ctx, block_begin(blk), block_end(blk), x);
    vmax2 = std::max(vmax2, x.vmax2);
    fast |= x.fast;
    note_busy(kIntegrate, started);
  }
  // Bound on the largest displacement since the last rebuild (sum of the per-step maxima): cheaper
  // than comparing every position with its value at the rebuild, and never smaller than it.
  if (vmax2 < std::numeric_limits<double>::infinity()) max_disp_since_rebuild_m_ += std::sqrt(vmax2) * dt;
  if (!(vmax2 < std::numeric_limits<double>::infinity()) || std::isnan(vmax2)) {
    health_ = {false, "non-finite particle velocity (NaN/inf) at step " + std::to_string(steps) +
                          ": the time step is too large for the stiffness or particles overlap too much; "
                          "reduce the time-step safety factor or check the micro-parameters"};
    return false;
  }
  double rel2 = 0.0;  // max (|v| dt / R)^2, only when the screen above tripped
  if (fast)
    for (std::size_t i = 0; i < n; ++i)
      rel2 = std::max(rel2, norm2(p.velocity_mps[i]) * dt * dt / (p.radius_m[i] * p.radius_m[i]));
  if (rel2 > 0.01) {  // some particle moved more than 10 % of its own radius in one step
    std::ostringstream m;
    m << "runaway kinetic energy at step " << steps << ": a particle moved " << std::sqrt(rel2)
      << " of its radius in one step (limit 0.1); likely cause: time step above the critical one (dt = " << dt
      << " s), a far too fast platen, or an unstable stiffness combination";
    health_ = {false, m.str()};
    return false;
  }
  return true;
}

bool System::step() {
  if (!health_.ok) return false;
  if (dt_s <= 0.0) dt_s = critical_time_step();
  if (!neighbors_valid_ || pair_.size() != bond_of_.size() || accum_.size() != particles.size()) {
    rebuild_neighbors();
  } else {
    double wall_disp = 0.0;
    for (std::size_t w = 0; w < walls.size(); ++w)
      wall_disp = std::max(wall_disp, norm(walls[w].point_m - wall_point_at_rebuild_[w]) +
                                          std::fabs(walls[w].radius_m - wall_radius_at_rebuild_[w]));
    const double pd = max_disp_since_rebuild_m_;
    if (2.0 * pd > skin_m || pd + wall_disp > skin_m) {
      // The sum of per-step maxima overstates the motion when different particles are fast at
      // different times (a settling packing): measure it before paying for a rebuild, and rebuild
      // once half of each allowance is used (a quarter of the skin between particles, half of it to
      // a wall), so that the bound must grow by that much again before the next measurement.
      // The list stays a superset of the interacting pairs either way, so no result changes.
      const double moved = max_displacement_since_rebuild() + radius_growth_since_rebuild_m_;
      if (4.0 * moved > skin_m || 2.0 * (moved + wall_disp) > skin_m || std::isnan(moved)) rebuild_neighbors();
      else max_disp_since_rebuild_m_ = moved;
    }
  }
  prepare_thread_cuts(threads_used());
  compute_interactions();  // the walls' forces too (compute_walls, on the first thread)
  if (!integrate()) return false;
  rebalance_threads();
  for (Wall& w : walls) {
    if (w.control == WallControl::Servo && w.loaded_area_m2 > 0.0) {
      const double stress = w.normal_force_n / w.loaded_area_m2;
      double gain = w.servo_gain_m_per_pa_s;
      if (gain <= 0.0)  // PFC-style servo: the wall closes a fraction of the stress gap per step
        gain = w.contact_stiffness_n_per_m > 0.0 ? 0.1 * w.loaded_area_m2 / (w.contact_stiffness_n_per_m * dt_s) : 0.0;
      double speed = gain * (stress - w.servo_target_stress_pa);  // outward
      if (w.contacts == 0) speed = -w.servo_max_speed_mps;      // no contact: move in
      speed = std::clamp(speed, -w.servo_max_speed_mps, w.servo_max_speed_mps);
      if (w.shape == WallShape::Plane) {
        w.velocity_mps = w.normal * (-speed);
      } else if (w.shape == WallShape::CylinderInside) {
        w.radial_velocity_mps = speed;
      } else {
        w.radial_velocity_mps = -speed;  // outside of a cylinder: moving away means shrinking
      }
    }
    w.point_m += w.velocity_mps * dt_s;
    w.radius_m += w.radial_velocity_mps * dt_s;
  }
  time_s += dt_s;
  ++steps;
  return true;
}

bool System::run(std::uint64_t n) {
  for (std::uint64_t s = 0; s < n; ++s)
    if (!step()) return false;
  return true;
}

Energies System::energies() const {
  Energies e;
  const auto& p = particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.kinetic_j += 0.5 * p.mass_kg[i] * norm2(p.velocity_mps[i]) +
                   0.5 / p.inv_inertia_per_kgm2[i] * norm2(p.angular_velocity_radps[i]);
  }
  // Pairs whose engaged bond replaces the linear contact (flat joint) carry no contact energy.
  const bool bond_replaces_contact =
      std::visit([](const auto& model) { return !std::decay_t<decltype(model)>::kWithLinearContact; }, bonds.model);
  for (std::size_t k = 0; k < pair_.size(); ++k) {
    const auto [i, j] = pair_[k];
    const double ri = p.radius_m[i], rj = p.radius_m[j];
    const double gap = norm(p.position_m[j] - p.position_m[i]) - ri - rj;
    const bool replaced =
        bond_replaces_contact && k < bond_of_.size() && bond_of_[k] >= 0 && bonds.engaged[static_cast<std::size_t>(bond_of_[k])];
    if (gap < 0.0 && !replaced) {
      const double kn = contact::linear_normal_stiffness(material.contact, ri, rj);
      const double ks = kn / material.contact.stiffness_ratio;
      e.contact_strain_j += 0.5 * kn * gap * gap + 0.5 * norm2(shear_force_[k]) / ks;
    }
  }
  std::visit(
      [&](const auto& model) {
        for (std::size_t b = 0; b < bonds.size(); ++b)
          if (bonds.engaged[b]) e.bond_strain_j += model.strain_energy(b);
      },
      bonds.model);
  for (const Wall& w : walls) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      Vec3 n;
      const double ov = p.radius_m[i] - wall_distance(w, p.position_m[i], n);
      if (ov > 0.0) e.wall_strain_j += 0.5 * material.wall.modulus_pa * units::kPi * p.radius_m[i] * ov * ov;
    }
  }
  return e;
}

double System::unbalanced_force_ratio() const {
  double unbalanced = 0.0, contact = 0.0;
  std::size_t nc = 0, np = 0;
  for (std::size_t i = 0; i < summed_count(); ++i) {
    if (particles.kinematic[i]) continue;
    unbalanced += norm(particle_sum(i).force_n);
    ++np;
  }
  for (std::size_t k = 0; k < pair_force_.size(); ++k) {
    const double f = norm(interaction_force_on_i(k));
    if (f > 0.0) {
      contact += f;
      ++nc;
    }
  }
  if (np == 0 || nc == 0 || contact == 0.0) return 0.0;
  return (unbalanced / static_cast<double>(np)) / (contact / static_cast<double>(nc));
}

std::vector<std::uint32_t> System::coordination() const {
  std::vector<std::uint32_t> z(particles.size(), 0);
  const auto& p = particles;
  for (std::size_t k = 0; k < pair_.size(); ++k) {
    const auto [i, j] = pair_[k];
    const bool bonded = bond_of_[k] >= 0 && bonds.engaged[static_cast<std::size_t>(bond_of_[k])];
    const double gap = norm(p.position_m[j] - p.position_m[i]) - p.radius_m[i] - p.radius_m[j];
    if (bonded || gap < 0.0) {
      ++z[i];
      ++z[j];
    }
  }
  return z;
}

std::size_t System::active_interaction_count() const {
  std::size_t c = 0;
  for (std::size_t k = 0; k < pair_force_.size(); ++k)
    if (norm2(interaction_force_on_i(k)) > 0.0 || (bond_of_[k] >= 0 && bonds.engaged[static_cast<std::size_t>(bond_of_[k])])) ++c;
  return c;
}

}  // namespace dem
