// SPDX-License-Identifier: MIT
#pragma once
/// Groups shared by the HDF5 records of the lab tests (dem/io/lab_h5.hpp): the material parameters
/// as SI attributes, the genesis group, the provenance attributes of the file root, the stress
/// profile, the breaks and the final state.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/bonds.hpp"
#include "dem/genesis.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/xdmf.hpp"
#include "dem/lab/measurement.hpp"
#include "dem/lab/snapshots.hpp"
#include "dem/material.hpp"

namespace dem::io {

/// Every micro-parameter in SI (`contact_*, bond_*, wall_*, local_damping`) as attributes of `group`.
void write_material_attrs(hid_t group, const MaterialParams& m);
/// `/genesis` with the specimen geometry and the packing's figures (README, HDF5 layout).
void write_genesis_group(hid_t file, const GenesisOptions& options, const Packing& packing);
/// Root attributes `schema, demcal_version, git_revision, created_utc, command_line, mix, seed,
/// bulk_density_kg_m3`.
void write_provenance(hid_t file, const std::string& schema, const std::string& command_line, const std::string& mix,
                      std::uint64_t seed, double bulk_density_kg_m3);
/// `/profile`: attrs load_n, time_s, step; datasets centre_m (n x 3), radius_m, stress_pa (n x 9,
/// row-major, symmetric, tension positive), particles, porosity. Nothing is written for an empty profile.
void write_profile_group(hid_t file, const lab::StressProfile& profile);
/// `/breaks` (time_s, position_m, mode, bond), `/particles` (final position_m, velocity_mps, radius_m,
/// displacement_m from the start of loading, broken_bonds), `/bonds` (ends n x 2, status) and, with
/// snapshots, `/snapshots` (layout kSnapshotsLayout, docs/visualisation.md). Returns what the XDMF
/// sidecar references.
XdmfLayout write_breaks_and_state(hid_t file, const std::vector<BreakEvent>& breaks,
                                  const std::vector<Vec3>& position_m, const std::vector<Vec3>& velocity_mps,
                                  const std::vector<double>& radius_m,
                                  const std::vector<std::array<std::uint32_t, 2>>& bond_ends,
                                  const std::vector<BondStatus>& bond_status, const lab::StateHistory& states);

}  // namespace dem::io
