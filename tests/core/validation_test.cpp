// SPDX-License-Identifier: MIT
// Bad inputs refused at the edge (issue 11): CSV and TOML readers, seeds, the size guards, the
// modulus window, the bond-strength draw, the advisory lock and stale temporaries.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dem/config.hpp"
#include "dem/csv.hpp"
#include "dem/error.hpp"
#include "dem/file_lock.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/packing_io.hpp"
#include "dem/lab/load_curve.hpp"
#include "dem/mix.hpp"
#include "dem/resources.hpp"
#include "dem/system.hpp"
#include "dem/validate.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& tag) {
  const auto d = fs::temp_directory_path() / ("demcal_validation_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The message of the InputError `f` throws ("" if none).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const dem::InputError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kMixHeader = "name,aggregate,grading,density_kg_m3,fc_mpa,frac_4_8\n";

}  // namespace

TEST(Csv, CrOnlyLineEndingsAreLines) {
  const auto t = dem::parse_csv("a,b\r1,2\r3,4\r", "cr.csv");
  ASSERT_EQ(t.header.size(), 2u);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.text(1, 1), "4");
  EXPECT_EQ(t.line_numbers[1], 3u);
}

TEST(Csv, SemicolonHeaderGetsAHint) {
  const auto t = dem::parse_csv("name;aggregate;grading\nA;gravel;A\n", "semi.csv");
  const auto msg = input_error([&] { (void)t.require_column("aggregate"); });
  EXPECT_NE(msg.find("semicolon-separated"), std::string::npos) << msg;
}

TEST(Csv, NulByteRefusedWithItsLine) {
  const std::string text = std::string("a,b\n1,2\nx") + '\0' + "y,3\n";
  const auto msg = input_error([&] { (void)dem::parse_csv(text, "nul.csv"); });
  EXPECT_NE(msg.find("nul.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NUL"), std::string::npos) << msg;
}

TEST(Csv, DirectoryIsNotAnEmptyFile) {
  const auto d = scratch("csvdir");
  const auto msg = input_error([&] { (void)dem::read_csv(d); });
  EXPECT_NE(msg.find("is a directory"), std::string::npos) << msg;
}

TEST(MixTable, DensityAndStrengthRangeNamesFileLineField) {
  const auto d = scratch("mixrange");
  for (const char* bad : {"1e308", "1e-300", "1e-320"}) {
    std::ofstream(d / "m.csv") << kMixHeader << "A,gravel,A," << bad << ",10,100\n";
    const auto msg = input_error([&] { (void)dem::load_mix_table(d / "m.csv"); });
    EXPECT_NE(msg.find("m.csv:2: field 'density_kg_m3'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("outside [1, 30000] kg/m^3"), std::string::npos) << msg;
    std::ofstream(d / "m.csv") << kMixHeader << "A,gravel,A,1900," << bad << ",100\n";
    const auto fc = input_error([&] { (void)dem::load_mix_table(d / "m.csv"); });
    EXPECT_NE(fc.find("field 'fc_mpa'"), std::string::npos) << fc;
  }
}

TEST(MixTable, NameWithControlCharacterRefused) {
  const auto d = scratch("mixnul");
  std::ofstream(d / "m.csv") << kMixHeader << "\"Gravel\tA\x01\",gravel,A,1900,10,100\n";
  const auto msg = input_error([&] { (void)dem::load_mix_table(d / "m.csv"); });
  EXPECT_NE(msg.find("control character"), std::string::npos) << msg;
}

TEST(Seed, UnsignedSixtyFourBitsNoWrapNoSaturation) {
  EXPECT_EQ(dem::validate::parse_seed("0", "--seed"), 0u);
  EXPECT_EQ(dem::validate::parse_seed("18446744073709551615", "--seed"), 18446744073709551615ull);
  EXPECT_FALSE(dem::validate::seed_problem("-1").empty());
  EXPECT_FALSE(dem::validate::seed_problem("18446744073709551616").empty());
  EXPECT_FALSE(dem::validate::seed_problem("99999999999999999999").empty());
  EXPECT_FALSE(dem::validate::seed_problem("1.7").empty());
  EXPECT_FALSE(dem::validate::seed_problem("").empty());
  // Seeds first .. first + K - 1 must not wrap to 0.
  EXPECT_NE(input_error([] { dem::validate::seed_span(18446744073709551615ull, 2, "--first-seed"); }), "");
  EXPECT_EQ(input_error([] { dem::validate::seed_span(18446744073709551614ull, 2, "--first-seed"); }), "");
  EXPECT_NE(input_error([] { dem::validate::seed_span(0, 1, "--first-seed"); }), "");
}

TEST(Config, WholeNumbersAreNotTruncated) {
  for (const char* text : {"seed = 1.7\n", "seed = -1\n", "seed = 1.0\n", "[genesis]\nmin_coordination = 2.5\n",
                           "[specimen]\nvoid_count = 2.5\n", "[specimen]\ntarget_particles = 2000.5\n"}) {
    const auto msg = input_error([&] { (void)dem::parse_simulation_config(text, "c.toml"); });
    EXPECT_NE(msg.find("c.toml:"), std::string::npos) << text << " -> " << msg;
  }
  EXPECT_EQ(dem::parse_simulation_config("seed = 7\n", "c.toml").seed, 7u);
  EXPECT_EQ(*dem::parse_simulation_config("[specimen]\ntarget_particles = 2e3\n", "c.toml").genesis.target_particles, 2000.0);
  EXPECT_EQ(dem::parse_simulation_config("[genesis]\nmin_coordination = 4\n", "c.toml").genesis.min_coordination, 4);
}

TEST(Config, PhysicalRangesAndNames) {
  const auto w = input_error([] { (void)dem::parse_simulation_config("[specimen]\nwidth_mm = 1e-300\n", "c.toml"); });
  EXPECT_NE(w.find("c.toml:2: field 'specimen.width_mm'"), std::string::npos) << w;
  const auto n = input_error([] { (void)dem::parse_simulation_config("mix = \"Gravel\\u0000A\"\n", "c.toml"); });
  EXPECT_NE(n.find("NUL"), std::string::npos) << n;
}

TEST(Config, DirectoryRefused) {
  const auto d = scratch("cfgdir");
  const auto msg = input_error([&] { (void)dem::load_simulation_config(d); });
  EXPECT_NE(msg.find("is a directory"), std::string::npos) << msg;
}

TEST(SizeGuard, AbsurdParticleCountRefusedWithTheFigure) {
  dem::GenesisOptions g;
  g.target_particles = 1e8;
  const auto e = dem::resources::estimate_run(g);
  EXPECT_GT(e.bytes, 1e11);  // ~6 kB per particle: 1e8 particles are hundreds of GB
  const auto msg = input_error([&] { dem::resources::require_fits(e, false, "simulate"); });
  EXPECT_NE(msg.find("GiB of memory"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  EXPECT_EQ(input_error([&] { dem::resources::require_fits(e, true, "simulate"); }), "");
  g.target_particles = 2000;  // the coarse cube fits anywhere this suite runs
  EXPECT_EQ(input_error([&] { dem::resources::require_fits(dem::resources::estimate_run(g), false, "simulate"); }), "");
  // The resolution's count scales with the specimen volume, as genesis does it.
  dem::GenesisOptions cube;
  cube.geometry.width_m = cube.geometry.height_m = 0.3;
  EXPECT_DOUBLE_EQ(dem::resources::expected_particles(cube), 8.0 * 2000.0);
}

TEST(ModulusWindow, DegenerateWindowIsFlagged) {
  const std::vector<double> none, one{1e-4}, same{1e-4, 1e-4}, two{1e-4, 2e-4};
  EXPECT_TRUE(dem::lab::degenerate_window(none));
  EXPECT_TRUE(dem::lab::degenerate_window(one));
  EXPECT_TRUE(dem::lab::degenerate_window(same));
  EXPECT_FALSE(dem::lab::degenerate_window(two));
}

TEST(BondStrengths, NoPositiveDrawIsAnErrorNotMeanTimes1e3) {
  dem::System s;
  s.particles.add({0, 0, 0}, 1e-3, 1.0);
  s.particles.add({2e-3, 0, 0}, 1e-3, 1.0);
  s.material.bond.tensile_strength_pa = 0.0;  // no positive draw exists
  s.material.bond.tensile_sdev_fraction = 0.3;
  const auto msg = input_error([&] { (void)s.install_bonds(1e-9, 7); });
  EXPECT_NE(msg.find("no positive strength"), std::string::npos) << msg;
}

TEST(FileLock, SecondHolderIsRefusedOrWaits) {
  const auto d = scratch("lock");
  const auto target = d / "history.h5";
  {
    dem::FileLock first(target, "calibration history");
    EXPECT_TRUE(first.was_free());
    // flock is per open file description: a second holder in this process conflicts as another process would.
    const auto msg = input_error([&] { dem::FileLock second(target, "calibration history", dem::FileLock::Mode::Fail); });
    EXPECT_NE(msg.find("in use by another demcal process (pid " + std::to_string(::getpid()) + ")"), std::string::npos) << msg;
    // Another process waits until the first holder lets go.
    const pid_t child = ::fork();
    if (child == 0) {
      for (int fd = 3; fd < 1024; ++fd) ::close(fd);  // not the parent's lock descriptor (fork shares it)
      dem::FileLock waited(target, "calibration history", dem::FileLock::Mode::Wait, true);
      ::_exit(waited.was_free() ? 1 : 0);  // it had to wait
    }
    ::usleep(200000);
  }  // first released here
  int status = 0;
  ASSERT_GT(::waitpid(-1, &status, 0), 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  dem::FileLock again(target, "calibration history", dem::FileLock::Mode::Fail);  // free again
  EXPECT_TRUE(again.was_free());
}

TEST(StaleTemporaries, RemovedWhenTheirWriterIsGone) {
  const auto d = scratch("stale");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a pid that no longer exists
  const auto dead = d / (".out.h5.tmp-" + std::to_string(child) + "-0");
  const auto alive = d / (".out.h5.tmp-" + std::to_string(::getppid()) + "-0");
  const auto other = d / ".notes.tmp-x";
  for (const auto& p : {dead, alive, other}) std::ofstream(p) << "x";
  { dem::h5::AtomicPath next(d / "out.h5"); }  // any writer in this folder
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(alive));  // its writer is still running
  EXPECT_TRUE(fs::exists(other));  // not ours
}

// Found by fuzz_readers: an attribute with three values where the reader expects one made H5Aread
// write past a single double (a segfault in load_packing); now an InputError naming it.
TEST(FuzzRegression, MultiValuedAttributeInAPackingIsRefused) {
  const auto d = scratch("fuzzattr");
  const auto file = d / "p.h5";
  fs::copy_file(fs::path(DEMCAL_SOURCE_DIR) / "tests/fuzz/corpus/packing/standin_packing.h5", file);
  (void)dem::io::load_packing(file);  // the seed itself reads
  {
    dem::h5::Handle f = dem::h5::open_file(file, true);
    H5Adelete(f.id(), "width_m");
    const double three[3] = {1e308, -1.0, 0.0};
    const hsize_t dims[1] = {3};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t a = H5Acreate2(f.id(), "width_m", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, three);
    H5Aclose(a);
    H5Sclose(space);
  }
  const auto msg = input_error([&] { (void)dem::io::load_packing(file); });
  EXPECT_NE(msg.find("width_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("single-valued"), std::string::npos) << msg;
}
