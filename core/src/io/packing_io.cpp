// SPDX-License-Identifier: MIT
#include "dem/io/packing_io.hpp"

#include <cctype>
#include <vector>

#include "dem/error.hpp"
#include "dem/io/h5.hpp"

namespace dem::io {
namespace {

std::vector<double> xyz(const Vec3& v) { return {v.x, v.y, v.z}; }

// Spelled here rather than with dem::to_string(Shape): dem::io does not link dem::core.
constexpr const char* kCube = "cube";
constexpr const char* kCylinder = "cylinder";
constexpr const char* kPrism = "prism";
constexpr const char* kHollowBlock = "hollow-block";

const char* shape_name(Shape s) {
  switch (s) {
    case Shape::Cube: return kCube;
    case Shape::Cylinder: return kCylinder;
    case Shape::Prism: return kPrism;
    case Shape::HollowBlock: return kHollowBlock;
  }
  return kCube;
}

Vec3 vec3_of(const std::vector<double>& v, const std::filesystem::path& path, const char* name) {
  if (v.size() != 3) throw InputError(path.string() + ": packing dataset '" + name + "' must hold 3 values");
  return {v[0], v[1], v[2]};
}

}  // namespace

std::string slug(std::string_view name) {
  std::string s;
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    s += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : '_';
  }
  return s.empty() ? std::string("packing") : s;
}

std::filesystem::path packing_cache_path(const std::filesystem::path& dir, std::string_view label,
                                         std::string_view key) {
  return dir / (slug(label) + "_" + std::string(key) + ".h5");
}

void save_packing(const Packing& p, const std::filesystem::path& path, std::string_view label) {
  DEM_ASSERT(p.position_m.size() == p.radius_m.size(), "packing arrays differ in length");
  h5::AtomicPath out(path);
  {
    h5::Handle f = h5::create_file(out.tmp());
    const hid_t r = f.id();
    h5::write_attr(r, "format", std::string(kPackingFormat));
    h5::write_attr(r, "version", kPackingVersion);
    h5::write_attr(r, "key", p.key);
    h5::write_attr(r, "label", std::string(label));
    h5::write_attr(r, "shape", std::string(shape_name(p.geometry.shape)));
    h5::write_attr(r, "width_m", p.geometry.width_m);
    h5::write_attr(r, "height_m", p.geometry.height_m);
    if (p.geometry.shape == Shape::Prism || p.geometry.shape == Shape::HollowBlock)
      h5::write_attr(r, "depth_m", p.geometry.depth_m);
    if (p.geometry.shape == Shape::HollowBlock) {
      h5::write_attr(r, "void_count", static_cast<std::int64_t>(p.geometry.void_count));
      h5::write_attr(r, "void_diameter_m", p.geometry.void_diameter_m);
    }
    h5::write_attr(r, "vessel_volume_m3", p.vessel_volume_m3);
    h5::write_attr(r, "solid_volume_m3", p.solid_volume_m3);
    h5::write_attr(r, "porosity", p.porosity);
    h5::write_attr(r, "cutoff_m", p.cutoff_m);
    h5::write_attr(r, "size_scale", p.size_scale);
    h5::write_attr(r, "lumped_mass_percent", p.lumped_mass_percent);
    h5::write_attr(r, "bond_gap_m", p.bond_gap_m);
    h5::write_attr(r, "seed", static_cast<std::int64_t>(p.seed));
    h5::write_attr(r, "floaters_removed", static_cast<std::int64_t>(p.floaters_removed));
    h5::write_attr(r, "floaters_enlarged", static_cast<std::int64_t>(p.floaters_enlarged));
    h5::write_attr(r, "floaters_moved", static_cast<std::int64_t>(p.floaters_moved));
    h5::write_attr(r, "steps", static_cast<std::int64_t>(p.steps));
    h5::write_attr(r, "wall_seconds", p.wall_seconds);
    h5::write_attr(r, "isotropic_stress_pa", p.isotropic_stress_pa);
    std::vector<double> pos;
    pos.reserve(3 * p.position_m.size());
    for (const Vec3& x : p.position_m) {
      pos.push_back(x.x);
      pos.push_back(x.y);
      pos.push_back(x.z);
    }
    h5::write_matrix(r, "position_m", pos, p.position_m.size(), 3, "m");
    h5::write_vector(r, "radius_m", std::span<const double>(p.radius_m), "m");
    h5::write_vector(r, "box_min_m", std::span<const double>(xyz(p.box_min_m)), "m");
    h5::write_vector(r, "box_max_m", std::span<const double>(xyz(p.box_max_m)), "m");
    h5::flush_file(f, out.tmp());
  }
  out.commit();
}

Packing load_packing(const std::filesystem::path& path, std::string_view expected_key) {
  h5::Handle f = h5::open_file(path);
  const hid_t r = f.id();
  if (!h5::has_attr(r, "format") || h5::read_attr_string(r, "format") != kPackingFormat)
    throw InputError(path.string() + ": not a demcal packing file");
  if (const auto v = h5::read_attr_int(r, "version"); v != kPackingVersion)
    throw InputError(path.string() + ": packing schema version " + std::to_string(v) + ", this build reads " +
                     std::to_string(kPackingVersion));
  Packing p;
  p.key = h5::read_attr_string(r, "key");
  if (!expected_key.empty() && p.key != expected_key)
    throw InputError(path.string() + ": packing key " + p.key + " does not match the requested " +
                     std::string(expected_key));
  const std::string shape = h5::read_attr_string(r, "shape");
  if (shape == kCube) {
    p.geometry.shape = Shape::Cube;
  } else if (shape == kCylinder) {
    p.geometry.shape = Shape::Cylinder;
  } else if (shape == kPrism) {
    p.geometry.shape = Shape::Prism;
  } else if (shape == kHollowBlock) {
    p.geometry.shape = Shape::HollowBlock;
  } else {
    throw InputError(path.string() + ": unknown specimen shape '" + shape + "'");
  }
  p.geometry.width_m = h5::read_attr_double(r, "width_m");
  p.geometry.height_m = h5::read_attr_double(r, "height_m");
  if (p.geometry.shape == Shape::Prism || p.geometry.shape == Shape::HollowBlock)
    p.geometry.depth_m = h5::read_attr_double(r, "depth_m");
  if (p.geometry.shape == Shape::HollowBlock) {
    p.geometry.void_count = static_cast<int>(h5::read_attr_int(r, "void_count"));
    p.geometry.void_diameter_m = h5::read_attr_double(r, "void_diameter_m");
  }
  p.vessel_volume_m3 = h5::read_attr_double(r, "vessel_volume_m3");
  p.solid_volume_m3 = h5::read_attr_double(r, "solid_volume_m3");
  p.porosity = h5::read_attr_double(r, "porosity");
  p.cutoff_m = h5::read_attr_double(r, "cutoff_m");
  p.size_scale = h5::read_attr_double(r, "size_scale");
  p.lumped_mass_percent = h5::read_attr_double(r, "lumped_mass_percent");
  p.bond_gap_m = h5::read_attr_double(r, "bond_gap_m");
  p.seed = static_cast<std::uint64_t>(h5::read_attr_int(r, "seed"));
  p.floaters_removed = static_cast<std::size_t>(h5::read_attr_int(r, "floaters_removed"));
  if (h5::has_attr(r, "floaters_enlarged"))  // absent in files written before floater enlargement
    p.floaters_enlarged = static_cast<std::size_t>(h5::read_attr_int(r, "floaters_enlarged"));
  if (h5::has_attr(r, "floaters_moved")) p.floaters_moved = static_cast<std::size_t>(h5::read_attr_int(r, "floaters_moved"));
  p.steps = static_cast<std::uint64_t>(h5::read_attr_int(r, "steps"));
  p.wall_seconds = h5::read_attr_double(r, "wall_seconds");
  p.isotropic_stress_pa = h5::read_attr_double(r, "isotropic_stress_pa");
  std::size_t rows = 0, cols = 0;
  const std::vector<double> pos = h5::read_matrix(r, "position_m", rows, cols);
  p.radius_m = h5::read_vector(r, "radius_m");
  if (cols != 3 || rows != p.radius_m.size())
    throw InputError(path.string() + ": position_m (" + std::to_string(rows) + " x " + std::to_string(cols) +
                     ") does not match radius_m (" + std::to_string(p.radius_m.size()) + ")");
  p.position_m.resize(rows);
  for (std::size_t i = 0; i < rows; ++i) p.position_m[i] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
  p.box_min_m = vec3_of(h5::read_vector(r, "box_min_m"), path, "box_min_m");
  p.box_max_m = vec3_of(h5::read_vector(r, "box_max_m"), path, "box_max_m");
  return p;
}

}  // namespace dem::io
