// SPDX-License-Identifier: MIT
#pragma once
/// The HDF5 record of any lab test (schema "demcal/<test>/1", layout in docs/hdf5_schema.md), by the
/// test's traits (dem/lab/test_traits.hpp) and field tables: root provenance, `/parameters` (the
/// material, the result fields the run used, the loading options), `/genesis`, `/summary` (the
/// result fields), `/curve` (one dataset per curve field), `/profile` (with the test's extra
/// columns), `/breaks`, `/particles`, `/bonds`, `/snapshots`, and the XDMF sidecar. Written to a
/// temporary sibling and renamed, so an interrupted run leaves no half-written file.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "dem/genesis.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/record_h5.hpp"
#include "dem/io/schema_h5.hpp"
#include "dem/io/xdmf.hpp"
#include "dem/lab/lab_tests.hpp"
#include "dem/material.hpp"

namespace dem::io {

/// What every lab record shares (the packing, the parameters, provenance).
struct LabRecordContext {
  std::string mix;
  std::string command_line;
  std::uint64_t seed = 0;
  double bulk_density_kg_m3 = 0.0;
  const GenesisOptions* genesis = nullptr;
  const Packing* packing = nullptr;
  const MaterialParams* material = nullptr;
};

/// Writes the record of one run of test T (its traits) to `path`.
template <class T>
void write_lab_h5(const std::filesystem::path& path, const LabRecordContext& c, const typename T::Options& o,
                  const typename T::Result& r) {
  h5::AtomicPath out(path);
  XdmfLayout layout;
  {
    h5::Handle f = h5::create_file(out.tmp());
    write_provenance(f.id(), std::string(T::schema), c.command_line, c.mix, c.seed, c.bulk_density_kg_m3);

    h5::Handle par = h5::create_group(f.id(), "parameters");
    write_material_attrs(par.id(), *c.material);
    write_attrs(par.id(), T::parameter_fields(), r);
    write_attrs(par.id(), T::option_fields(), o);

    write_genesis_group(f.id(), *c.genesis, *c.packing);

    h5::Handle sum = h5::create_group(f.id(), "summary");
    write_attrs(sum.id(), T::result_fields(), r);

    h5::Handle cur = h5::create_group(f.id(), "curve");
    write_columns(cur.id(), T::curve_fields(), std::span<const typename T::Point>(r.curve));

    write_profile_group(f.id(), r.profile);  // with measurement spheres only
    if constexpr (requires { T::profile_columns(r, *c.packing); }) {
      if (!r.profile.spheres.empty()) {
        const lab::ProfileColumns extra = T::profile_columns(r, *c.packing);
        h5::Handle g = h5::open_group(f.id(), "profile");
        h5::write_matrix(g.id(), std::string(extra.name), extra.values, r.profile.spheres.size(), extra.json_keys.size(),
                         std::string(extra.units));
      }
    }
    layout = write_breaks_and_state(f.id(), r.breaks, r.final_position_m, r.final_velocity_mps, r.radius_m,
                                    r.bond_ends, r.bond_status, r.states);
    h5::flush_file(f, out.tmp());
  }
  out.commit();
  write_xdmf(path, layout);
}

}  // namespace dem::io
