// SPDX-License-Identifier: MIT
#include "dem/lab/loading.hpp"

#include <algorithm>
#include <cmath>

#include "dem/lab/uniaxial.hpp"
#include "probe_parts.hpp"
#include "dem/system.hpp"

namespace dem::lab {

std::string_view to_string(LoadingStatus s) {
  switch (s) {
    case LoadingStatus::PeakFound: return "peak found";
    case LoadingStatus::NoPeak: return "no peak";
    case LoadingStatus::Failed: return "failed";
  }
  return "?";
}

bool PeakDropRule::operator()(double peak, double first, double load, bool broken) const {
  // A first reading of the other sign (a specimen that starts pre-compressed in a tension test: the
  // bonds lock in genesis' isotropic stress, -4 kN on the grips of a coarse 150 mm cube) is a load to
  // overcome, not a scale: ten times its size stopped no weak specimen (a flat-jointed Gravel N with
  // a 40 kN peak ran to the strain limit, 750 s instead of 20 s).
  const bool clear = first >= 0.0 ? peak > 10.0 * std::max(first, floor) : peak > std::max(-first, 10.0 * floor);
  return clear && load < fraction * peak && (broken || !needs_breaks);
}

std::size_t record_load_point(const System& s, LoadPoint point, std::vector<LoadPoint>& curve) {
  return detail::append_point(s, point, curve);
}

LoadProgress load_progress(const LoadPoint& last, const LoadPoint& sample, const LoadingState& st) {
  return {last.displacement_m, last.force_n, st.peak, static_cast<std::size_t>(sample.broken_tension + sample.broken_shear),
          st.step};
}

LoadingState run_loading(System& s, std::string_view name, const LoadingOptions& opt, LoadingProbe& probe,
                         LoadingSummary& out) {
  out.bonds = s.bonds.size();
  out.particles = s.particles.size();
  s.dt_s = s.critical_time_step(opt.time_step_safety, 1);
  out.dt_s = s.dt_s;
  out.threads = s.threads_used();
  auto fail = [&](const char* stage) {
    out.ok = false;
    out.message = std::string(name) + " test (" + stage + "): " + s.health().message;
  };
  // Relaxation after the genesis vessel is gone (platens, grips or nothing held still).
  if (!relax_specimen(s)) fail("relaxation");
  out.relax_steps = s.steps;

  const std::uint64_t start = s.steps;
  LoadingState st;
  SnapshotRecorder snapshots(opt.keep_final_state ? opt.snapshots : 0);
  PeakProfileTracker tracker;
  LoadingStart begin;
  if (out.ok) begin = probe.start(s);
  if (!begin.spheres.empty()) tracker = PeakProfileTracker(std::move(begin.spheres));
  if (opt.keep_final_state) snapshots.start(s, out.states);
  if (out.ok) {
    while (true) {
      probe.before_step(s, s.steps - start + 1);
      if (!s.step()) {
        fail("loading");
        break;
      }
      const std::uint64_t k = s.steps - start;
      const LoadingReading r = probe.read(s, k);
      if (r.counts && r.load > st.peak) {
        st.peak = r.load;
        probe.on_new_peak(s);
      }
      st.step = k;
      st.sampled = k % opt.sample_every_steps == 0 || k == 1;
      if (st.sampled) {
        const std::size_t n = probe.record(s, k);
        if (r.counts) tracker.sample(s, r.profile_load_n);
        snapshots.offer(s, k);
        if (r.counts && r.load >= st.peak) {
          st.peak_sample = n - 1;
          st.peak_sampled = true;
        }
        if (k % 500 == 0) probe.progress(st);
      }
      if (probe.stop(s, st)) {
        out.peak_found = true;
        break;
      }
      if (k >= begin.max_steps) break;
    }
    // The point that stopped the test ends the curve.
    if (out.ok && !st.sampled && (out.peak_found || probe.record_at_limit())) probe.record(s, st.step);
  }
  out.steps = s.steps - start;
  out.broken_tension = s.bonds.count(BondStatus::BrokenTension);
  out.broken_shear = s.bonds.count(BondStatus::BrokenShear);
  out.breaks = s.bonds.events;
  out.profile = tracker.at_peak();
  if (opt.keep_final_state) {
    snapshots.finish(s, out.steps, out.states);
    out.final_position_m = s.particles.position_m;
    out.final_velocity_mps = s.particles.velocity_mps;
    out.radius_m = s.particles.radius_m;
    out.bond_ends = s.bonds.ends;
    out.bond_status = s.bonds.status;
  }
  return st;
}

}  // namespace dem::lab
