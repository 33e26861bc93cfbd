// SPDX-License-Identifier: MIT
#include "dem/genesis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <array>
#include <sstream>

#include "dem/error.hpp"
#include "dem/grading.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/random.hpp"
#include "dem/system.hpp"
#include "dem/units.hpp"

namespace dem {
namespace {

constexpr double kGenesisDensity = 2650.0;  // kg/m3; the packing geometry does not depend on it
// Time stepping of genesis. Until issue 13 it ran at 0.35 of the critical step at placement (a
// growing particle can touch more neighbours and walls than it will at rest), the radius expansion
// (Potyondy & Cundall 2004, step 1) in 4,000 steps, the stress servo checked every 250 steps and a
// background damping of 0.002 per step. The same schedule in physical time at 2.2 times the step:
// safety 0.77 (leapfrog is stable to about 1.4 with coordination 10 assumed), 1,818 expansion steps,
// a check every 114 steps and the same damping per unit time. Coarse Gravel A, 10 seeds: 16,350 +- 170
// steps -> 7,507 +- 150; porosity, coordination, isotropic stress and UCS within the seed-to-seed
// scatter (docs/performance.md, scripts/genesis_quality.py).
constexpr double kStepSafety = 0.77;
constexpr int kGrowSteps = 1818;
constexpr std::uint64_t kCheckEvery = 114;
const double kBackgroundDampingPerStep = 1.0 - std::pow(1.0 - 0.002, 2.2);
// After GenesisOptions::max_relax_steps, a packing not yet at the stress and at rest gets this many
// more with the secant servo (issue 14: the fine level, ~100,000 particles).
constexpr std::uint64_t kExtensionSteps = 40000;
// Placement tries per particle. A large particle placed late among thousands of small ones finds a
// free spot in only a few tries in a thousand (a 50 mm cube of 10,000 Gravel A particles: about
// 3 per 1000), so the former limit of 200 left about one large particle in two overlapping its
// neighbours by up to two thirds of their radii; those pairs blew the radius expansion up within
// 100 steps ("runaway kinetic energy"). The first 200 tries are as before (a packing that never
// needed more is unchanged), then the search goes on in the same random stream.
constexpr int kPlacementTries = 1000000;
// Genesis of fewer particles than this runs on one thread whatever GenesisOptions::threads says: its
// steps are short and separated by serial radius updates and neighbour rebuilds, so a second thread's
// barriers cost more than its share of the work (coarse Gravel A, 1,986 particles: 4.74-4.77 s on one
// thread, 6.02-6.18 s on two, three pairs; normal, 20,078: 33.0 s and 32.0 s; quiet 2-core VM,
// 2026-12-17). The packing is the same for any thread count, so this changes no result.
constexpr std::size_t kGenesisThreadedFrom = 10000;

struct Vessel {
  std::vector<std::size_t> wall_ids;
};

bool is_box(Shape shape) { return shape != Shape::Cylinder; }  // six planes (+ voids)

// Cross-section of the void walls (walls 6.. of a box vessel).
double void_area(const System& s) {
  double a = 0.0;
  for (std::size_t w = 6; w < s.walls.size(); ++w) a += units::kPi * s.walls[w].radius_m * s.walls[w].radius_m;
  return a;
}

double volume_of(const System& s, const SpecimenGeometry& g) {
  if (g.shape == Shape::Cube) {
    const double wx = s.walls[1].point_m.x - s.walls[0].point_m.x;
    const double wy = s.walls[3].point_m.y - s.walls[2].point_m.y;
    const double h = s.walls[5].point_m.z - s.walls[4].point_m.z;
    return wx * wy * h;
  }
  if (is_box(g.shape)) {
    const double wx = s.walls[1].point_m.x - s.walls[0].point_m.x;
    const double wy = s.walls[3].point_m.y - s.walls[2].point_m.y;
    const double h = s.walls[5].point_m.z - s.walls[4].point_m.z;
    return (wx * wy - void_area(s)) * h;
  }
  const double h = s.walls[2].point_m.z - s.walls[1].point_m.z;
  return units::kPi * s.walls[0].radius_m * s.walls[0].radius_m * h;
}

// Updates the servo areas from the current vessel dimensions.
void update_areas(System& s, const SpecimenGeometry& g) {
  if (g.shape == Shape::Cube) {
    const double wx = s.walls[1].point_m.x - s.walls[0].point_m.x;
    const double wy = s.walls[3].point_m.y - s.walls[2].point_m.y;
    const double h = s.walls[5].point_m.z - s.walls[4].point_m.z;
    s.walls[0].loaded_area_m2 = s.walls[1].loaded_area_m2 = wy * h;
    s.walls[2].loaded_area_m2 = s.walls[3].loaded_area_m2 = wx * h;
    s.walls[4].loaded_area_m2 = s.walls[5].loaded_area_m2 = wx * wy;
  } else if (is_box(g.shape)) {
    const double wx = s.walls[1].point_m.x - s.walls[0].point_m.x;
    const double wy = s.walls[3].point_m.y - s.walls[2].point_m.y;
    const double h = s.walls[5].point_m.z - s.walls[4].point_m.z;
    s.walls[0].loaded_area_m2 = s.walls[1].loaded_area_m2 = wy * h;
    s.walls[2].loaded_area_m2 = s.walls[3].loaded_area_m2 = wx * h;
    s.walls[4].loaded_area_m2 = s.walls[5].loaded_area_m2 = wx * wy - void_area(s);
    for (std::size_t w = 6; w < s.walls.size(); ++w) s.walls[w].loaded_area_m2 = 2.0 * units::kPi * s.walls[w].radius_m * h;
  } else {
    const double r = s.walls[0].radius_m;
    const double h = s.walls[2].point_m.z - s.walls[1].point_m.z;
    s.walls[0].loaded_area_m2 = 2.0 * units::kPi * r * h;
    s.walls[1].loaded_area_m2 = s.walls[2].loaded_area_m2 = units::kPi * r * r;
  }
}

void add_vessel(System& s, const SpecimenGeometry& g) {
  const double w = g.width_m, h = g.height_m;
  auto plane = [&](Vec3 p, Vec3 n) {
    Wall wall;
    wall.point_m = p;
    wall.normal = n;
    s.walls.push_back(wall);
  };
  if (g.shape == Shape::Cube) {
    plane({0, 0, 0}, {1, 0, 0});
    plane({w, 0, 0}, {-1, 0, 0});
    plane({0, 0, 0}, {0, 1, 0});
    plane({0, w, 0}, {0, -1, 0});
    plane({0, 0, 0}, {0, 0, 1});
    plane({0, 0, h}, {0, 0, -1});
  } else if (is_box(g.shape)) {
    const double d = g.depth_m;
    plane({0, 0, 0}, {1, 0, 0});
    plane({w, 0, 0}, {-1, 0, 0});
    plane({0, 0, 0}, {0, 1, 0});
    plane({0, d, 0}, {0, -1, 0});
    plane({0, 0, 0}, {0, 0, 1});
    plane({0, 0, h}, {0, 0, -1});
    for (const VoidCylinder& v : g.voids()) {  // the void's mantle, particles outside it
      Wall c;
      c.shape = WallShape::CylinderOutside;
      c.point_m = {v.x_m, v.y_m, 0};
      c.normal = {0, 0, 1};
      c.radius_m = v.radius_m;
      s.walls.push_back(c);
    }
  } else {
    Wall c;
    c.shape = WallShape::CylinderInside;
    c.point_m = {0.5 * w, 0.5 * w, 0};
    c.normal = {0, 0, 1};
    c.radius_m = 0.5 * w;
    s.walls.push_back(c);
    plane({0, 0, 0}, {0, 0, 1});
    plane({0, 0, h}, {0, 0, -1});
  }
}

double mean_wall_stress(const System& s) {
  double sum = 0.0;
  for (const Wall& w : s.walls) sum += w.normal_force_n / w.loaded_area_m2;
  return sum / static_cast<double>(s.walls.size());
}

bool stresses_within(const System& s, double target, double tol) {
  for (const Wall& w : s.walls)
    if (std::fabs(w.normal_force_n / w.loaded_area_m2 - target) > tol * target) return false;
  return true;
}

void check_health(const System& s, const char* stage) {
  if (!s.health().ok) throw RunError(std::string("genesis (") + stage + "): " + s.health().message);
}

// Morton-like spatial order (cells of about two mean diameters) so that neighbours sit close in memory.
std::vector<std::size_t> spatial_order(const std::vector<Vec3>& x, double cell) {
  std::vector<std::uint64_t> key(x.size());
  auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto cx = static_cast<std::uint64_t>(std::max(0.0, x[i].x / cell));
    const auto cy = static_cast<std::uint64_t>(std::max(0.0, x[i].y / cell));
    const auto cz = static_cast<std::uint64_t>(std::max(0.0, x[i].z / cell));
    key[i] = spread(cx) | spread(cy) << 1 | spread(cz) << 2;
  }
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  return order;
}

// Surface gap between particles i and j (< 0: overlap), in the arithmetic System::install_bonds uses.
double surface_gap(const Particles& p, std::uint32_t i, std::uint32_t j) {
  return norm(p.position_m[j] - p.position_m[i]) - p.radius_m[i] - p.radius_m[j];
}

// Neighbours of every particle within the bond gap tolerance (the bond criterion of install_bonds).
std::vector<std::uint32_t> bond_coordination(const Particles& p, double gap_tol) {
  std::vector<std::uint32_t> near(p.size(), 0);
  for (const Pair& pr : find_pairs(p.position_m, p.radius_m, gap_tol))
    if (surface_gap(p, pr[0], pr[1]) <= gap_tol) {
      ++near[pr[0]];
      ++near[pr[1]];
    }
  return near;
}

// Cap on a floater's enlarged radius: 1.5x its radius and not above the largest radius of the
// grading (Potyondy & Cundall 2004 enlarge floaters so that they gain contacts; the cap keeps d_max
// and bounds how far any one particle departs from the sampled grading).
constexpr double kMaxFloaterGrowth = 1.5;
constexpr int kFloaterGrowthSteps = 10;  // radii tried: r, r (1 + 0.05 k), ..., the cap
constexpr std::size_t kFloaterCandidates = 12;  // nearest others whose triples are tried (24 for pairs)

struct FloaterCount {
  std::size_t moved = 0, enlarged = 0, removed = 0;  // moved: fixed at their own radius
};

// Centres at distance rho[0..2] from the three centres c[0..2] (trilateration; 0 or 2 solutions).
int trilaterate(const std::array<Vec3, 3>& c, const std::array<double, 3>& rho, std::array<Vec3, 2>& out) {
  const Vec3 e21 = c[1] - c[0], e31 = c[2] - c[0];
  const double d = norm(e21);
  if (!(d > 0.0)) return 0;
  const Vec3 ex = e21 * (1.0 / d);
  const double i = dot(ex, e31);
  const Vec3 t = e31 - ex * i;
  const double j = norm(t);
  if (!(j > 1e-9 * d)) return 0;  // collinear
  const Vec3 ey = t * (1.0 / j);
  const Vec3 ez = cross(ex, ey);
  const double x = (rho[0] * rho[0] - rho[1] * rho[1] + d * d) / (2.0 * d);
  const double y = (rho[0] * rho[0] - rho[2] * rho[2] + i * i + j * j) / (2.0 * j) - (i / j) * x;
  const double z2 = rho[0] * rho[0] - x * x - y * y;
  if (z2 < 0.0) return 0;
  const double z = std::sqrt(z2);
  out[0] = c[0] + ex * x + ey * y + ez * z;
  out[1] = c[0] + ex * x + ey * y - ez * z;
  return 2;
}

// Floater elimination, one deterministic pass in index order (Potyondy & Cundall 2004 enlarge the
// floaters in place and cycle; in our fixed vessel that locked in tens of MPa, see README). Each
// floater is moved within its cage, by at most rmax / 2, to a place where three neighbours lie at
// half the bond gap, overlapping nothing and no deeper into a vessel wall than touching, and keeping
// the neighbours it already had; where no such place exists at its radius it is enlarged in steps of
// 5 % up to the cap. Gaps use the moves and radii of the earlier floaters; a move never takes a
// particle away from a neighbour, an enlargement only shrinks gaps, so no new floater is made. No
// force is created, and nothing depends on the thread count. Returns the floaters fixed.
std::size_t fix_floaters(System& s, const std::vector<std::uint32_t>& near, int k, double gap_tol, double rmax,
                         std::vector<std::uint8_t>& grown_flag) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
  const double max_move = rmax;  // within its cage: no farther than the largest radius
  // Cell grid on the positions at the start of the pass: a neighbour within reach of a moved and
  // enlarged floater (centres <= 2 rmax + gap_tol apart, each moved <= max_move) is in the 27 cells.
  const double cell = 2.0 * rmax + gap_tol + 2.0 * max_move;
  auto cell_of = [&](const Vec3& x) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(x.x / cell)),
                                       static_cast<std::int64_t>(std::floor(x.y / cell)),
                                       static_cast<std::int64_t>(std::floor(x.z / cell))};
  };
  std::map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>> grid;
  for (std::uint32_t i = 0; i < n; ++i) grid[cell_of(p.position_m[i])].push_back(i);
  std::size_t fixed = 0;
  std::vector<std::uint32_t> around, keep_near;
  std::vector<std::pair<double, std::uint32_t>> nearest;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (near[i] >= static_cast<std::uint32_t>(k)) continue;
    around.clear();
    const auto c = cell_of(p.position_m[i]);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx)
          if (const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz}); it != grid.end())
            for (std::uint32_t j : it->second)
              if (j != i) around.push_back(j);
    std::sort(around.begin(), around.end());
    const Vec3 x0 = p.position_m[i];
    const double r0 = p.radius_m[i];
    keep_near.clear();
    for (std::uint32_t j : around)
      if (norm(p.position_m[j] - x0) - r0 - p.radius_m[j] <= gap_tol) keep_near.push_back(j);
    const double cap = std::min(kMaxFloaterGrowth * r0, rmax);
    bool done = false;
    for (int step = 0; step <= kFloaterGrowthSteps && !done; ++step) {
      const double R = step == 0 ? r0 : std::min(r0 * (1.0 + 0.05 * step), cap);
      if (step > 0 && R <= r0 * (1.0 + 0.05 * (step - 1))) break;  // the cap was reached
      nearest.clear();
      for (std::uint32_t j : around) {
        const double gap = norm(p.position_m[j] - x0) - R - p.radius_m[j];
        if (gap <= max_move + gap_tol) nearest.emplace_back(gap, j);
      }
      std::sort(nearest.begin(), nearest.end());
      double best = max_move;
      Vec3 best_x;
      bool found = false;
      auto try_triple = [&](const std::array<std::uint32_t, 3>& t) {
        std::array<Vec3, 3> centre;
        std::array<double, 3> rho;
        for (int q = 0; q < 3; ++q) {
          centre[q] = p.position_m[t[q]];
          rho[q] = R + p.radius_m[t[q]] + 0.5 * gap_tol;
        }
        std::array<Vec3, 2> sol;
        const int ns = trilaterate(centre, rho, sol);
        for (int q = 0; q < ns; ++q) {
          const Vec3& x = sol[q];
          const double move = norm(x - x0);
          if (move >= best) continue;
          bool ok = true;
          for (const Wall& w : s.walls) {
            Vec3 unused;
            if (wall_distance(w, x, unused) < R) ok = false;
          }
          int within = 0;
          for (std::size_t u = 0; ok && u < around.size(); ++u) {
            const double gap = norm(p.position_m[around[u]] - x) - R - p.radius_m[around[u]];
            if (gap < 0.0) ok = false;
            if (gap <= 0.75 * gap_tol) ++within;
          }
          for (std::uint32_t j : keep_near)
            if (ok && norm(p.position_m[j] - x) - R - p.radius_m[j] > 0.75 * gap_tol) ok = false;
          if (!ok || within < k) continue;
          best = move;
          best_x = x;
          found = true;
        }
      };
      // Triples that contain the neighbours it has, the rest from the nearest others (a floater
      // rolls on the neighbours it has until it meets new ones).
      std::vector<std::uint32_t> others;
      for (const auto& [gap, j] : nearest)
        if (std::find(keep_near.begin(), keep_near.end(), j) == keep_near.end()) others.push_back(j);
      const std::size_t m = others.size();
      if (keep_near.size() >= 2) {
        for (std::size_t a = 0; a < m; ++a) try_triple({keep_near[0], keep_near[1], others[a]});
      } else if (keep_near.size() == 1) {
        for (std::size_t a = 0; a < std::min<std::size_t>(m, 2 * kFloaterCandidates); ++a)
          for (std::size_t b = a + 1; b < std::min<std::size_t>(m, 2 * kFloaterCandidates); ++b)
            try_triple({keep_near[0], others[a], others[b]});
      } else {
        for (std::size_t a = 0; a < std::min(m, kFloaterCandidates); ++a)
          for (std::size_t b = a + 1; b < std::min(m, kFloaterCandidates); ++b)
            for (std::size_t e = b + 1; e < std::min(m, kFloaterCandidates); ++e)
              try_triple({others[a], others[b], others[e]});
      }
      if (found) {
        p.position_m[i] = best_x;
        p.radius_m[i] = R;
        if (R > r0) grown_flag[i] = 1;
        ++fixed;
        done = true;
      }
    }
  }
  return fixed;
}

// Floater treatment. Enlarge: one pass of fix_floaters; Remove: none. Then every particle still short
// of min_coordination neighbours within the bond gap is removed; a removal can leave a neighbour
// short, so the removal repeats until no floater is left.
FloaterCount treat_floaters(System& s, const GenesisOptions& opt, double gap_tol, double rmax) {
  FloaterCount c;
  std::size_t fixed = 0;
  const int k = opt.min_coordination;
  if (k <= 0) return c;
  Particles& p = s.particles;
  const auto short_of = [&](std::uint32_t m) { return m < static_cast<std::uint32_t>(k); };
  std::vector<std::uint8_t> grown(p.size(), 0);
  if (opt.floaters == FloaterPolicy::Enlarge) {
    const std::vector<std::uint32_t> near = bond_coordination(p, gap_tol);
    if (std::any_of(near.begin(), near.end(), short_of)) {
      fixed = fix_floaters(s, near, k, gap_tol, rmax, grown);
      s.invalidate_neighbors();
    }
  }
  for (;;) {
    const std::vector<std::uint32_t> near = bond_coordination(p, gap_tol);
    std::vector<std::uint8_t> keep(near.size(), 1);
    std::size_t gone = 0;
    for (std::size_t i = 0; i < near.size(); ++i)
      if (short_of(near[i])) {
        keep[i] = 0;
        ++gone;
      }
    if (gone == 0) break;
    c.removed += gone;
    p.compact(keep);
    std::size_t o = 0;
    for (std::size_t i = 0; i < keep.size(); ++i)
      if (keep[i]) grown[o++] = grown[i];
    grown.resize(o);
  }
  c.enlarged = static_cast<std::size_t>(std::count(grown.begin(), grown.end(), std::uint8_t{1}));
  // A fixed floater stays fixed (nothing it bonds to is moved away or removed: the removal cascade
  // starts only at particles short of neighbours, and a fixed one has k at least).
  c.moved = fixed - std::min(fixed, c.enlarged);
  return c;
}

}  // namespace

std::optional<Resolution> parse_resolution(std::string_view s) {
  if (s == "coarse") return Resolution::Coarse;
  if (s == "normal") return Resolution::Normal;
  if (s == "fine") return Resolution::Fine;
  return std::nullopt;
}

std::string_view to_string(Resolution r) {
  switch (r) {
    case Resolution::Coarse: return "coarse";
    case Resolution::Normal: return "normal";
    case Resolution::Fine: return "fine";
  }
  return "?";
}

std::string_view to_string(Shape s) {
  switch (s) {
    case Shape::Cube: return "cube";
    case Shape::Cylinder: return "cylinder";
    case Shape::Prism: return "prism";
    case Shape::HollowBlock: return "hollow-block";
  }
  return "?";
}

std::optional<Shape> parse_shape(std::string_view s) {
  for (Shape k : {Shape::Cube, Shape::Cylinder, Shape::Prism, Shape::HollowBlock})
    if (s == to_string(k)) return k;
  return std::nullopt;
}

std::string_view to_string(FloaterPolicy p) { return p == FloaterPolicy::Remove ? "remove" : "enlarge"; }

std::optional<FloaterPolicy> parse_floater_policy(std::string_view s) {
  if (s == "enlarge") return FloaterPolicy::Enlarge;
  if (s == "remove") return FloaterPolicy::Remove;
  return std::nullopt;
}

double target_particles_150mm_cube(Resolution r) {
  switch (r) {
    case Resolution::Coarse: return 2000.0;
    case Resolution::Normal: return 20150.0;  // ~75 floaters stuck at the vessel walls are removed: >= 20,000 remain
    case Resolution::Fine: return 100000.0;
  }
  return 2000.0;
}

double SpecimenGeometry::volume_m3() const { return cross_section_m2() * height_m; }

double SpecimenGeometry::gross_cross_section_m2() const {
  switch (shape) {
    case Shape::Cube: return width_m * width_m;
    case Shape::Cylinder: return 0.25 * units::kPi * width_m * width_m;
    case Shape::Prism:
    case Shape::HollowBlock: return width_m * depth_m;
  }
  return 0.0;
}

double SpecimenGeometry::cross_section_m2() const {
  double a = gross_cross_section_m2();
  for (const VoidCylinder& v : voids()) a -= units::kPi * v.radius_m * v.radius_m;
  return a;
}

std::vector<VoidCylinder> SpecimenGeometry::voids() const {
  std::vector<VoidCylinder> v;
  if (shape != Shape::HollowBlock || void_count < 1) return v;
  const int n = void_count;
  const double d = void_diameter_m;
  const double web = (width_m - n * d) / (n + 1);
  for (int k = 0; k < n; ++k) v.push_back({web * (k + 1) + d * (k + 0.5), 0.5 * depth_m, 0.5 * d});
  return v;
}

double SpecimenGeometry::thinnest_wall_m() const {
  switch (shape) {
    case Shape::Cube:
    case Shape::Cylinder: return std::min(width_m, height_m);
    case Shape::Prism: return std::min({width_m, depth_m, height_m});
    case Shape::HollowBlock:
      return std::min((width_m - void_count * void_diameter_m) / (void_count + 1), 0.5 * (depth_m - void_diameter_m));
  }
  return 0.0;
}

std::vector<std::string> SpecimenGeometry::validate() const {
  std::vector<std::string> e;
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) e.push_back(std::string("specimen.") + name + " = " + std::to_string(v) + " must be > 0");
  };
  positive(width_m, "width_m");
  positive(height_m, "height_m");
  if (shape == Shape::Prism || shape == Shape::HollowBlock) positive(depth_m, "depth_m");
  if (shape == Shape::HollowBlock) {
    if (void_count < 1 || void_count > 3)
      e.push_back("specimen.void_count = " + std::to_string(void_count) + " outside [1, 3]");
    positive(void_diameter_m, "void_diameter_m");
    if (e.empty() && !(thinnest_wall_m() > 0.0))
      e.push_back("specimen.void_diameter_m = " + std::to_string(void_diameter_m) + ": " + std::to_string(void_count) +
                  " voids leave no wall in a " + std::to_string(width_m) + " x " + std::to_string(depth_m) + " m block");
  }
  return e;
}

// v4: placement keeps trying past 200 tries (packings that needed more differ from v3 ones).
// v5: genesis at 2.2 times the time step (issue 13): every packing differs.
// v6: the placed particles in spatial order and the step's force blocks (issue 13): every packing differs.
std::string packing_key(const std::vector<SieveFraction>& fractions, const GenesisOptions& o) {
  std::ostringstream s;
  s.precision(17);
  s << "v6|" << to_string(o.geometry.shape) << '|' << o.geometry.width_m << '|' << o.geometry.height_m << '|'
    << to_string(o.resolution) << '|' << o.target_particles.value_or(-1.0) << '|' << o.cutoff_m.value_or(-1.0) << '|'
    << o.max_size_ratio << '|' << o.target_porosity << '|' << o.isotropic_stress_pa << '|' << o.isotropic_tolerance
    << '|' << o.equilibrium_ratio << '|' << o.min_coordination << '|' << o.bond_gap_ratio << '|'
    << o.contact.effective_modulus_pa << '|' << o.contact.stiffness_ratio << '|' << o.seed << '|'
    << to_string(o.floaters);
  for (const auto& f : fractions) s << '|' << f.lower_m << ',' << f.upper_m << ',' << f.mass_percent;
  // Appended for the newer shapes only, so that the keys of cube and cylinder packings are unchanged.
  if (o.geometry.shape == Shape::Prism || o.geometry.shape == Shape::HollowBlock) s << "|depth=" << o.geometry.depth_m;
  if (o.geometry.shape == Shape::HollowBlock)
    s << "|voids=" << o.geometry.void_count << ',' << o.geometry.void_diameter_m;
  if (o.max_relax_steps != 40000) s << "|relax=" << o.max_relax_steps;  // the default keeps the keys of older packings
  const std::string text = s.str();
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(stream_id(text)));
  return buf;
}

double particle_density_for(const Packing& p, double bulk_density_kg_m3) {
  return bulk_density_kg_m3 * p.vessel_volume_m3 / p.solid_volume_m3;
}

Packing generate_packing(const std::vector<SieveFraction>& fractions, const GenesisOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const SpecimenGeometry& g = opt.geometry;
  if (!(g.width_m > 0.0) || !(g.height_m > 0.0)) throw InputError("genesis: specimen size must be > 0");
  if (auto e = g.validate(); !e.empty()) throw InputError("genesis: " + e.front());
  if (!(opt.target_porosity > 0.2 && opt.target_porosity < 0.7))
    throw InputError("genesis: target porosity " + std::to_string(opt.target_porosity) + " outside (0.2, 0.7)");
  if (!(opt.isotropic_stress_pa > 0.0)) throw InputError("genesis: isotropic stress must be > 0");
  if (opt.max_relax_steps < kCheckEvery)
    throw InputError("genesis: max_relax_steps " + std::to_string(opt.max_relax_steps) + " below " + std::to_string(kCheckEvery));
  if (auto e = opt.contact.validate(); !e.empty()) throw InputError("genesis: " + e.front());
  auto report = [&](const char* stage, double f) {
    if (opt.progress) opt.progress(stage, f);
  };

  const double volume = g.volume_m3();
  const double cube150 = 0.150 * 0.150 * 0.150;
  const double target = opt.target_particles.value_or(target_particles_150mm_cube(opt.resolution) * volume / cube150);
  if (!(target >= 2.0)) throw InputError("genesis: target particle count must be >= 2");
  const double solid = (1.0 - opt.target_porosity) * volume;
  const double cutoff = opt.cutoff_m.value_or(cutoff_for_count(fractions, solid, target, opt.max_size_ratio));
  const SizeDistribution dist = size_distribution(fractions, cutoff);

  // Sizes: exactly `target` particles, scaled together so they fill the solid volume.
  Rng rng(opt.seed, "genesis");
  const auto count = static_cast<std::size_t>(std::llround(target));
  std::vector<double> radius(count);
  double vsum = 0.0;
  for (auto& r : radius) {
    r = 0.5 * dist.sample_diameter(rng);
    vsum += 4.0 / 3.0 * units::kPi * r * r * r;
  }
  const double scale = std::cbrt(solid / vsum);
  for (auto& r : radius) r *= scale;
  double rmax = *std::max_element(radius.begin(), radius.end());
  if (2.0 * rmax > 0.5 * std::min(g.width_m, g.height_m) ||
      (is_box(g.shape) && g.shape != Shape::Cube && 2.0 * rmax > std::min(0.5 * g.depth_m, g.thinnest_wall_m())))
    throw InputError("genesis: the largest particle (" + std::to_string(2e3 * rmax) +
                     " mm) is too big for the specimen; use a finer resolution");

  System s;
  s.threads = count < kGenesisThreadedFrom ? 1 : opt.threads;
  s.material.contact = opt.contact;
  s.material.contact.friction = 0.0;  // frictionless packing (Potyondy & Cundall 2004)
  s.material.wall.modulus_pa = opt.contact.effective_modulus_pa;
  s.material.wall.friction = 0.0;
  s.material.local_damping = 0.7;
  add_vessel(s, g);
  update_areas(s, g);
  s.particles.reserve(count);
  // Placement at half size without overlaps (rejection sampling on a cell grid, at most 200 tries a
  // particle); a random cloud with overlaps would start the expansion with violent repulsions.
  const double cell = 2.0 * 0.5 * rmax;  // largest half-size diameter
  auto cell_of = [&](const Vec3& x) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(x.x / cell)),
                                       static_cast<std::int64_t>(std::floor(x.y / cell)),
                                       static_cast<std::int64_t>(std::floor(x.z / cell))};
  };
  std::map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>> grid;
  auto overlaps = [&](const Vec3& x, double r) {
    const auto c = cell_of(x);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second) {
            const double d = r + 0.5 * radius[j];
            if (norm2(s.particles.position_m[j] - x) < d * d) return true;
          }
        }
    return false;
  };
  const std::vector<VoidCylinder> voids = g.voids();
  for (std::size_t i = 0; i < count; ++i) {
    const double r = radius[i];
    Vec3 x;
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementTries && !placed; ++attempt) {
      if (g.shape == Shape::Cube) {
        x = {rng.uniform(r, g.width_m - r), rng.uniform(r, g.width_m - r), rng.uniform(r, g.height_m - r)};
      } else if (g.shape == Shape::Cylinder) {
        const double R = 0.5 * g.width_m - r;
        double px, py;
        do {
          px = rng.uniform(-R, R);
          py = rng.uniform(-R, R);
        } while (px * px + py * py > R * R);
        x = {0.5 * g.width_m + px, 0.5 * g.width_m + py, rng.uniform(r, g.height_m - r)};
      } else {  // prism or hollow block: the box, outside every void
        bool in_void;
        do {
          x = {rng.uniform(r, g.width_m - r), rng.uniform(r, g.depth_m - r), rng.uniform(r, g.height_m - r)};
          in_void = false;
          for (const VoidCylinder& v : voids) {
            const double c = v.radius_m + r;
            if ((x.x - v.x_m) * (x.x - v.x_m) + (x.y - v.y_m) * (x.y - v.y_m) < c * c) in_void = true;
          }
        } while (in_void);
      }
      placed = !overlaps(x, 0.5 * r);
    }
    if (!placed)
      throw RunError("genesis: no free place for particle " + std::to_string(i + 1) + " of " + std::to_string(count) +
                     " (diameter " + std::to_string(2e3 * r) + " mm) after " + std::to_string(kPlacementTries) +
                     " tries at half size; likely cause: a specimen too small for the grading at this particle count");
    s.particles.add(x, r, kGenesisDensity);
    grid[cell_of(x)].push_back(static_cast<std::uint32_t>(i));
  }
  // The placed particles in spatial order, their sizes with them: neighbours sit close in memory for
  // every genesis step (the pair list and System's force blocks, dem/system.hpp), not only in the packing.
  {
    const double rlow = *std::min_element(radius.begin(), radius.end());
    const auto order = spatial_order(s.particles.position_m, 2.0 * (rlow + rmax));
    Particles sorted;
    sorted.reserve(count);
    std::vector<double> sorted_radius;
    sorted_radius.reserve(count);
    for (std::size_t i : order) {
      sorted.add(s.particles.position_m[i], radius[i], kGenesisDensity);
      sorted_radius.push_back(radius[i]);
    }
    s.particles = std::move(sorted);
    radius = std::move(sorted_radius);
  }
  // Density scaling for this static problem (as PFC does): m_i proportional to R_i makes every
  // particle's critical time step equal, so a polydisperse packing settles as fast as a monodisperse one.
  for (std::size_t i = 0; i < count; ++i) {
    const double m = kGenesisDensity * 4.0 / 3.0 * units::kPi * radius[i] * rmax * rmax;
    s.particles.mass_kg[i] = m;
    s.particles.inv_mass_per_kg[i] = 1.0 / m;
    s.particles.inv_inertia_per_kgm2[i] = 1.0 / (0.4 * m * radius[i] * radius[i]);
  }
  s.dt_s = s.critical_time_step(kStepSafety, 10);
  double rmin = *std::min_element(radius.begin(), radius.end());
  // Neighbour-list skin: settling particles move fast, and at 0.3 rmin the normal packing rebuilt its
  // list every 7 steps (248 rebuilds); 0.6 rmin halves the rebuilds for a longer list: normal genesis
  // 10.3 / 15.4 s against 11.0 / 17.6 s (two pairs, 2 threads, shared VM). The list is a superset of
  // the touching pairs at any skin, so the packing is the same.
  s.skin_m = 0.6 * rmin;

  // 1. Radius expansion from half size (masses are those of the final size throughout). The growth
  // of the largest radius counts against the neighbour-list skin like a displacement.
  const double growth_per_step = 0.5 * rmax / kGrowSteps;
  for (int k = 0; k < kGrowSteps; ++k) {
    const double f = 0.5 + 0.5 * static_cast<double>(k + 1) / kGrowSteps;
    for (std::size_t i = 0; i < count; ++i) s.particles.radius_m[i] = radius[i] * f;
    s.note_radius_growth(growth_per_step);
    s.step();
    check_health(s, "radius expansion");
    if (k % 200 == 0) report("radius expansion", static_cast<double>(k) / kGrowSteps);
  }
  s.invalidate_neighbors();

  // 2. Frictionless relaxation and 3. installation of the isotropic stress by uniform radius scaling
  // with the vessel fixed (Potyondy & Cundall 2004, section 3.1, steps 2-3), so the specimen keeps its
  // nominal size. Each adjustment is followed by relaxation; the multiplier step is bounded.
  std::uint64_t relax = 0;
  bool converged = false, extended = false;
  s.background_damping_per_step = kBackgroundDampingPerStep;
  double multiplier = 1.0;
  const double modulus = opt.contact.effective_modulus_pa;
  const std::uint64_t max_relax = opt.max_relax_steps, last_relax = max_relax + kExtensionSteps;
  double previous_sigma = std::nan(""), previous_log_multiplier = std::nan("");
  while (relax < last_relax) {
    s.run(kCheckEvery);
    check_health(s, "isotropic stress");
    relax += kCheckEvery;
    const double sigma = mean_wall_stress(s);
    const double ubf = s.unbalanced_force_ratio();
    report(extended ? "isotropic stress (extension)" : "isotropic stress",
           extended ? static_cast<double>(relax - max_relax) / kExtensionSteps : static_cast<double>(relax) / max_relax);
    if (std::fabs(sigma - opt.isotropic_stress_pa) <= opt.isotropic_tolerance * opt.isotropic_stress_pa &&
        stresses_within(s, opt.isotropic_stress_pa, 3.0 * opt.isotropic_tolerance) && ubf < opt.equilibrium_ratio) {
      converged = true;
      break;
    }
    const bool in_band = std::fabs(sigma - opt.isotropic_stress_pa) <= opt.isotropic_tolerance * opt.isotropic_stress_pa;
    if (relax >= max_relax && !extended) {
      // At the step limit: a packing at the stress and nearly at rest is accepted as it always was;
      // one that is not (a large, widely graded packing near jamming creeps up to the stress far more
      // slowly than the affine estimate below assumes: the fine level stopped at 0.047 MPa) gets the
      // extension, in which the servo's gain is the stiffness the packing has shown.
      if (in_band && ubf < 1.5 * opt.equilibrium_ratio) break;
      extended = true;
    }
    if (in_band) {
      // A frictionless packing this close to jamming creeps and collapses in bursts; once the stress
      // is installed, friction switches on so the packing can come to rest at that stress.
      s.material.contact.friction = opt.contact.friction;
      continue;
    }
    // Linear contacts: an affine radius change eps raises the mean stress by about E_c * eps (for
    // z ~ 6, porosity ~ 0.4); step at half that rate so the packing can follow. A loose packing
    // (hardly any wall stress) is grown faster until it jams.
    double gain = 2.0 * modulus;
    if (extended) {  // secant: d sigma / d ln(multiplier) measured over the last check, halved
      const double d_sigma = sigma - previous_sigma, d_log = std::log(multiplier) - previous_log_multiplier;
      if (d_sigma > 0.0 && d_log > 0.0) gain = std::min(gain, 2.0 * d_sigma / d_log);
      previous_sigma = sigma;
      previous_log_multiplier = std::log(multiplier);
    }
    double step = (opt.isotropic_stress_pa - sigma) / gain;
    if (sigma < 0.05 * opt.isotropic_stress_pa) step = 2e-5;
    step = std::clamp(step, -1e-3, 2e-5);
    const double before = multiplier;
    multiplier *= 1.0 + step;
    for (std::size_t i = 0; i < count; ++i) s.particles.radius_m[i] = radius[i] * multiplier;
    // A shrink only opens gaps, so the neighbour list stays valid; a growth counts against the skin
    // like a displacement (with a margin for the rounding of radius * multiplier). Rebuilding after
    // every adjustment (as before issue 13) cost a sixth of a normal-resolution genesis.
    if (multiplier > before) s.note_radius_growth(rmax * (multiplier - before) * (1.0 + 1e-9) + 1e-15);
  }
  const double final_sigma = mean_wall_stress(s), final_ubf = s.unbalanced_force_ratio();
  const bool in_band = std::fabs(final_sigma - opt.isotropic_stress_pa) <= opt.isotropic_tolerance * opt.isotropic_stress_pa;
  // Not converged to the strict ratio but at the stress and nearly at rest: accepted, and the achieved
  // ratio is reported with the packing. Anything worse is an error.
  if (!converged && !(in_band && final_ubf < 1.5 * opt.equilibrium_ratio))
    throw RunError("genesis: no equilibrium at the isotropic stress after " + std::to_string(relax) +
                   " steps (mean wall stress " + std::to_string(final_sigma / units::kMPa) +
                   " MPa, unbalanced-force ratio " + std::to_string(final_ubf) +
                   "); likely cause: an isotropic stress too high or too low for the contact stiffness");
  for (double& r : radius) r *= multiplier;
  rmin *= multiplier;
  rmax *= multiplier;

  // 4. Floaters: particles with fewer than min_coordination neighbours within the bond gap.
  const double gap_tol = opt.bond_gap_ratio * 2.0 * rmin;
  const FloaterCount fc = treat_floaters(s, opt, gap_tol, rmax);

  Packing p;
  p.geometry = g;
  p.seed = opt.seed;
  p.cutoff_m = cutoff;
  p.size_scale = scale * multiplier;
  p.lumped_mass_percent = dist.lumped_mass_percent;
  p.bond_gap_m = gap_tol;
  p.floaters_removed = fc.removed;
  p.floaters_enlarged = fc.enlarged;
  p.floaters_moved = fc.moved;
  p.steps = s.steps;
  p.isotropic_stress_pa = mean_wall_stress(s);
  p.unbalanced_force_ratio = final_ubf;
  if (is_box(g.shape)) {
    p.box_min_m = {s.walls[0].point_m.x, s.walls[2].point_m.y, s.walls[4].point_m.z};
    p.box_max_m = {s.walls[1].point_m.x, s.walls[3].point_m.y, s.walls[5].point_m.z};
  } else {
    p.box_min_m = {s.walls[0].point_m.x, s.walls[0].point_m.y, s.walls[1].point_m.z};
    p.box_max_m = {s.walls[0].radius_m, 0.0, s.walls[2].point_m.z};
  }
  p.vessel_volume_m3 = volume_of(s, g);
  const auto order = spatial_order(s.particles.position_m, 2.0 * (rmin + rmax));
  p.position_m.reserve(order.size());
  p.radius_m.reserve(order.size());
  for (std::size_t i : order) {
    p.position_m.push_back(s.particles.position_m[i]);
    p.radius_m.push_back(s.particles.radius_m[i]);
    p.solid_volume_m3 += 4.0 / 3.0 * units::kPi * std::pow(s.particles.radius_m[i], 3);
  }
  p.porosity = 1.0 - p.solid_volume_m3 / p.vessel_volume_m3;
  p.key = packing_key(fractions, opt);
  p.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report("done", 1.0);
  return p;
}

}  // namespace dem
