// SPDX-License-Identifier: MIT
#pragma once
/// HDF5 files of relaxed, unbonded packings (dem::Packing), so that a packing is generated once per
/// (mix, seed, resolution, genesis options) and reused by every later UCS run with other bond
/// strengths. Schema "demcal-packing" version 1:
///   /            attrs format, version, key, label, shape, width_m, height_m, seed, porosity, ...
///   /position_m  N x 3 float64 [m]      /radius_m  N float64 [m]
///   /box_min_m, /box_max_m  3 float64 [m]
/// Written to a temporary sibling and renamed into place (h5::AtomicPath), so a reader never sees a
/// half-written file, even after kill -9.
#include <filesystem>
#include <string>
#include <string_view>

#include "dem/genesis.hpp"

namespace dem::io {

inline constexpr std::string_view kPackingFormat = "demcal-packing";
inline constexpr int kPackingVersion = 1;

/// Writes `packing` atomically; `label` (e.g. the mix name) is stored for humans only.
/// InputError when the folder does not exist or is not writable.
void save_packing(const Packing& packing, const std::filesystem::path& path, std::string_view label = {});

/// Reads a packing. InputError (naming the file) when it is missing, not a packing file, of another
/// schema version, inconsistent (array lengths), or when `expected_key` is not empty and differs from
/// the stored key (a cache file that does not belong to the requested packing).
[[nodiscard]] Packing load_packing(const std::filesystem::path& path, std::string_view expected_key = {});

/// `dir / "<slug(label)>_<key>.h5"`: the cache file of a packing; the slug keeps [a-z0-9] and
/// turns everything else into '_' ("Crushed A" -> "crushed_a").
[[nodiscard]] std::filesystem::path packing_cache_path(const std::filesystem::path& dir, std::string_view label,
                                                       std::string_view key);

/// Lower-case [a-z0-9_] form of a name, for file names.
[[nodiscard]] std::string slug(std::string_view name);

}  // namespace dem::io
