// SPDX-License-Identifier: MIT
#pragma once
// Pieces the lab tests' probes share (private to src/lab): the LoadPoint probe of the Brazilian and
// direct tension tests, appending a curve point with its bond counts, and the measurement spheres across the
// mid-height section.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/genesis.hpp"
#include "dem/lab/loading.hpp"
#include "dem/lab/measurement.hpp"
#include "dem/system.hpp"

namespace dem::lab::detail {

/// Appends a curve point with the counts of bonds broken in tension and in shear; returns the
/// curve's size (what LoadingProbe::record returns). Every lab test's curve is recorded this way.
template <class Point>
std::size_t append_point(const System& s, Point p, std::vector<Point>& curve) {
  p.broken_tension = s.bonds.count(BondStatus::BrokenTension);
  p.broken_shear = s.bonds.count(BondStatus::BrokenShear);
  curve.push_back(p);
  return curve.size();
}

/// `count` spheres along x through the specimen's axis at mid-height (cube, prism, hollow block:
/// the box's centre line; cylinder: through the axis), radius at most max_radius and the half-width.
inline std::vector<MeasurementSphere> mid_height_spheres(const Packing& p, int count, double max_radius_m) {
  const bool cyl = p.geometry.shape == Shape::Cylinder;
  const double zmid = 0.5 * (p.box_min_m.z + p.box_max_m.z);
  const double cy = cyl ? p.box_min_m.y : 0.5 * (p.box_min_m.y + p.box_max_m.y);
  const double x0 = cyl ? p.box_min_m.x - p.box_max_m.x : p.box_min_m.x;
  const double x1 = cyl ? p.box_min_m.x + p.box_max_m.x : p.box_max_m.x;
  const double half_y = cyl ? p.box_max_m.x : 0.5 * (p.box_max_m.y - p.box_min_m.y);
  return spheres_along({x0, cy, zmid}, {x1, cy, zmid}, count, std::min(half_y, max_radius_m));
}

/// A probe whose curve is LoadPoints (Brazilian, direct tension): a derived probe fills last_ in
/// read() and returns loaded(k); recording, progress and the stop rule (the force below
/// stop_fraction x peak after a clear peak, with bonds broken: not a platen losing a contact nor
/// an oscillation) are here.
template <class Options>
class LoadPointProbe : public LoadingProbe {
 public:
  std::size_t record(const System& s, std::uint64_t /*k*/) override { return record_load_point(s, last_, curve_); }
  void progress(const LoadingState& st) override {
    if (opt_.progress) opt_.progress(load_progress(last_, curve_.back(), st));
  }
  bool stop(const System& s, const LoadingState& st) override {
    return stop_(st.peak, initial_force_, last_.force_n, !s.bonds.events.empty());
  }

 protected:
  LoadPointProbe(const Options& opt, std::vector<LoadPoint>& curve)
      : opt_(opt), curve_(curve), stop_{opt.stop_fraction, 1.0, true} {}
  /// The reading of last_ at step k (the first one is the stop rule's reference).
  LoadingReading loaded(std::uint64_t k) {
    if (k == 1) initial_force_ = last_.force_n;
    return {last_.force_n, last_.force_n, true};
  }
  /// |F_a - F_b| / mean of the last reading.
  [[nodiscard]] double imbalance() const {
    return std::fabs(last_.force_a_n - last_.force_b_n) / std::max(1e-300, last_.force_n);
  }

  const Options& opt_;
  std::vector<LoadPoint>& curve_;
  PeakDropRule stop_;
  LoadPoint last_;
  double initial_force_ = 0.0;
};

}  // namespace dem::lab::detail
