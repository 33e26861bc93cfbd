// SPDX-License-Identifier: MIT
// The ParaView-ready record of `demcal simulate --h5 run.h5 --snapshots N`: the XDMF sidecar's
// every DataItem names an existing dataset of run.h5 with the declared shape, grid sizes agree
// with the run's particle and bond counts, the snapshots form a time series that ends at the final
// state, and the per-particle broken-bond counts add up to twice the broken bonds (each bond has
// two ends). The stress-strain PNG of --plot is written too. scripts/check_xdmf.sh reads the same
// files with ParaView's own XDMF reader.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <numeric>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dem/io/h5.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using demcal::test::demcal;

struct DataItem {
  std::vector<std::size_t> dims;
  std::string file, path;
};

std::vector<DataItem> data_items(const std::string& xml) {
  std::vector<DataItem> items;
  const std::regex re(R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*Format="HDF">([^:<]+):([^<]+)</DataItem>)re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it) {
    DataItem d;
    std::istringstream dims((*it)[1].str());
    for (std::size_t v; dims >> v;) d.dims.push_back(v);
    d.file = (*it)[2].str();
    d.path = (*it)[3].str();
    items.push_back(std::move(d));
  }
  return items;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(XdmfCli, SidecarReferencesTheHdf5DatasetsWithTheirShapes) {
  const fs::path dir = demcal::test::temp_dir("xdmf_ok");
  const fs::path h5 = dir / "run.h5", xdmf = dir / "run.xdmf", png = dir / "curve.png";
  for (const auto& p : {h5, xdmf, png}) fs::remove(p);
  const auto r = demcal("simulate --mix 'Light N' --pb-strength-mpa 10 --json --snapshots 4 --h5 '" + h5.string() +
                        "' --plot '" + png.string() + "' --width-mm 50 --height-mm 50 --target-particles 250 --quiet --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto particles = j["particles"].get<std::size_t>();
  const auto bonds = j["bonds"].get<std::size_t>();
  const auto broken = j["bonds_broken_tension"].get<std::int64_t>() + j["bonds_broken_shear"].get<std::int64_t>();
  ASSERT_GT(broken, 0);
  ASSERT_TRUE(fs::exists(xdmf));
  const std::string xml = demcal::test::slurp(xdmf);

  auto f = dem::h5::open_file(h5);
  const std::vector<DataItem> items = data_items(xml);
  ASSERT_GT(items.size(), 20u);
  for (const DataItem& d : items) {
    EXPECT_EQ(d.file, "run.h5");
    EXPECT_EQ(dem::h5::dataset_shape(f.id(), d.path), d.dims) << d.path;
  }
  // Grid sizes: particles, bonds (lines of two particle indices), breaks.
  EXPECT_EQ(dem::h5::dataset_shape(f.id(), "/particles/position_m"), (std::vector<std::size_t>{particles, 3}));
  EXPECT_EQ(dem::h5::dataset_shape(f.id(), "/bonds/ends"), (std::vector<std::size_t>{bonds, 2}));
  EXPECT_NE(xml.find("NumberOfElements=\"" + std::to_string(particles) + "\""), std::string::npos);
  EXPECT_NE(xml.find("TopologyType=\"Polyline\" NumberOfElements=\"" + std::to_string(bonds) + "\""), std::string::npos);
  EXPECT_EQ(count(xml, "CollectionType=\"Temporal\""), 2u);
  EXPECT_EQ(count(xml, "<Time Value="), 8u);  // 4 particle and 4 bond states

  // The snapshots: a layout version, times increasing, the last one is the final state.
  auto snaps = dem::h5::open_group(f.id(), "snapshots");
  EXPECT_EQ(dem::h5::read_attr_string(snaps.id(), "layout"), "demcal/snapshots/1");
  EXPECT_EQ(dem::h5::read_attr_int(snaps.id(), "count"), 4);
  double last_time = -1.0;
  for (const char* g : {"0000", "0001", "0002", "0003"}) {
    auto s = dem::h5::open_group(snaps.id(), g);
    const double t = dem::h5::read_attr_double(s.id(), "time_s");
    EXPECT_GT(t, last_time) << g;
    last_time = t;
  }
  const auto final_pos = dem::h5::read_vector(f.id(), "/particles/position_m");
  EXPECT_EQ(dem::h5::read_vector(f.id(), "/snapshots/0003/position_m"), final_pos);
  EXPECT_EQ(dem::h5::read_vector_int(f.id(), "/snapshots/0003/status"), dem::h5::read_vector_int(f.id(), "/bonds/status"));
  // Each broken bond counts at both of its particles.
  const auto per_particle = dem::h5::read_vector_int(f.id(), "/particles/broken_bonds");
  EXPECT_EQ(std::accumulate(per_particle.begin(), per_particle.end(), std::int64_t{0}), 2 * broken);
  const auto first = dem::h5::read_vector_int(f.id(), "/snapshots/0000/broken_bonds");
  EXPECT_LT(std::accumulate(first.begin(), first.end(), std::int64_t{0}), 2 * broken);
  // Displacement = final position - position at the start of loading; the platens squeeze the
  // specimen, so the mean |displacement| grows from the first to the last state.
  auto mean_abs = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += std::abs(x);
    return s / static_cast<double>(v.size());
  };
  EXPECT_LT(mean_abs(dem::h5::read_vector(f.id(), "/snapshots/0000/displacement_m")),
            mean_abs(dem::h5::read_vector(f.id(), "/particles/displacement_m")));
  // The --plot PNG: 900 x 600 (PNG signature, then the IHDR width and height, big-endian).
  const std::string bytes = demcal::test::slurp(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  EXPECT_EQ(be32(16), 900u);
  EXPECT_EQ(be32(20), 600u);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

TEST(XdmfCli, SnapshotsNeedAnHdf5File) {
  const auto r = demcal("simulate --mix 'Light N' --snapshots 3 --width-mm 50 --target-particles 250 --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--snapshots"), std::string::npos) << r.err;
}

}  // namespace
