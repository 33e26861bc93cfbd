// SPDX-License-Identifier: MIT
#pragma once
/// XDMF sidecars for the HDF5 records that hold particles: `run.xdmf` beside `run.h5` describes the
/// record's datasets (it holds no data itself), so `paraview run.xdmf` opens the particles (points
/// with radius, velocity, displacement, broken-bond count), the bonds (lines between particle
/// centres, with status), the breaks (points with mode and time) and, with `--snapshots`, the same
/// particles and bonds as a temporal collection. Format: XDMF 2 (xdmf.org), read by ParaView's and
/// VisIt's XDMF readers; docs/visualisation.md says why XDMF rather than VTK files.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dem::io {

/// Version of the `/snapshots` group layout (attribute `layout` of the group).
inline constexpr const char* kSnapshotsLayout = "demcal/snapshots/1";

/// "0000", "0001", ...: the name of snapshot i under /snapshots.
[[nodiscard]] std::string snapshot_group(std::size_t i);

/// What a record holds, as far as the sidecar references it.
struct XdmfLayout {
  std::size_t particles = 0, bonds = 0, breaks = 0;
  struct Snapshot {
    std::string group;  ///< "/snapshots/0003"
    double time_s = 0.0;
    std::uint64_t step = 0;
  };
  std::vector<Snapshot> snapshots;
};

/// `run.h5` -> `run.xdmf`.
[[nodiscard]] std::filesystem::path xdmf_path(const std::filesystem::path& h5_path);

/// The XDMF text for a record at `h5_path` (referenced by file name only, so the pair can move).
[[nodiscard]] std::string xdmf_text(const std::filesystem::path& h5_path, const XdmfLayout& layout);

/// Writes xdmf_path(h5_path) (temporary sibling, then renamed); nothing when the record holds no
/// particles. InputError naming the file when it cannot be written.
void write_xdmf(const std::filesystem::path& h5_path, const XdmfLayout& layout);

}  // namespace dem::io
