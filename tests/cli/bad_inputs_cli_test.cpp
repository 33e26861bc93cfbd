// SPDX-License-Identifier: MIT
// `demcal` on the bad inputs of issue 11, as a user would run it: each is refused up front on the
// right channel (2 input, 3 numerical, 1 resource/bug) with a message naming the flag or the file,
// line and field, instead of an abort, a hang, a bad_alloc or a silent acceptance.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

namespace fs = std::filesystem;
using demcal::test::CliRun;
using demcal::test::demcal_in;

namespace {

fs::path dir_for(const std::string& tag) {
  const auto d = demcal::test::temp_dir("bad_" + tag);
  return d;
}

std::string bundled_csv() { return std::string(DEMCAL_SOURCE_DIR) + "/datasets/no_fines_concrete.csv"; }

std::string with_cell(const std::string& column, const std::string& value) {
  // The bundled table with `column` of the first data row replaced by `value`.
  std::ifstream in(bundled_csv());
  std::string header, row, rest, line;
  std::getline(in, header);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (row.empty()) row = line;
    else rest += line + "\n";
  }
  std::vector<std::string> h, r;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string f;
    bool q = false;
    for (char c : s) {
      if (c == '"') q = !q;
      if (c == ',' && !q) {
        out.push_back(f);
        f.clear();
      } else {
        f += c;
      }
    }
    out.push_back(f);
    return out;
  };
  h = split(header);
  r = split(row);
  std::string out;
  for (std::size_t k = 0; k < r.size(); ++k) out += (k ? "," : "") + (h[k] == column ? value : r[k]);
  return header + "\n" + out + "\n" + rest;
}

void expect_refused(const CliRun& r, int code, const std::string& needle) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

}  // namespace

TEST(BadInputs, SeedsAreUnsigned64BitWithoutSentinelOrSaturation) {
  const auto d = dir_for("seed");
  expect_refused(demcal_in(d, "simulate --mix 'Gravel A' --seed -1"), 2, "negative");
  expect_refused(demcal_in(d, "simulate --mix 'Gravel A' --seed 99999999999999999999"), 2, "18446744073709551615");
  expect_refused(demcal_in(d, "simulate --mix 'Gravel A' --seed 1.5"), 2, "whole number");
  expect_refused(demcal_in(d, "calibrate --mix 'Gravel A' --backend standin --first-seed 18446744073709551615 --seeds 2"), 2,
                 "wrap");
  demcal::test::write_file(d / "seed.toml", "mix = \"Gravel A\"\nseed = 1.7\n");
  expect_refused(demcal_in(d, "simulate --config seed.toml"), 2, "seed.toml:2: field 'seed'");
}

TEST(BadInputs, ThreadCountsRangeChecked) {
  const auto d = dir_for("threads");
  expect_refused(demcal_in(d, "simulate --mix 'Gravel A' --threads 1000"), 2, "--threads");
  expect_refused(demcal_in(d, "simulate --mix 'Gravel A' --threads=-1"), 2, "outside [0, ");
  expect_refused(demcal_in(d, "calibrate --mix 'Gravel A' --backend standin --threads 100000"), 2, "--threads");
}

TEST(BadInputs, ConfigDirectoryIsRefused) {
  const auto d = dir_for("cfgdir");
  fs::create_directories(d / "conf");
  expect_refused(demcal_in(d, "simulate --mix 'Gravel A' --config conf"), 2, "is a directory");
}

TEST(BadInputs, AbsurdSizesRefusedUpFrontWithTheMemoryFigure) {
  const auto d = dir_for("size");
  const CliRun flag = demcal_in(d, "simulate --mix 'Gravel A' --target-particles 1e8");
  expect_refused(flag, 2, "GiB of memory");
  EXPECT_LT(flag.seconds, 5.0);  // refused before genesis (not a bad_alloc after a while)
  demcal::test::write_file(d / "big.toml", "mix = \"Gravel A\"\n[specimen]\ntarget_particles = 1e8\n");
  expect_refused(demcal_in(d, "simulate --config big.toml"), 2, "GiB of memory");
  expect_refused(demcal_in(d, "simulate --mix 'Gravel A' --width-mm 1e-300"), 2, "--width-mm: value 1e-300 outside");
}

TEST(BadInputs, CsvValuesRangeCheckedWithFileLineField) {
  const auto d = dir_for("csvrange");
  for (const auto& [col, v] : std::vector<std::pair<std::string, std::string>>{
           {"fc_mpa", "1e308"}, {"pb_strength_mpa", "1e308"}, {"density_kg_m3", "1e-300"}, {"density_kg_m3", "1e308"},
           {"fc_mpa", "1e-320"}}) {
    demcal::test::write_file(d / "t.csv", with_cell(col, v));
    for (const char* cmd : {"estimator fit t.csv", "estimator discover t.csv"}) {
      const CliRun r = demcal_in(d, cmd);
      expect_refused(r, 2, "t.csv:2: field '" + col + "'");
    }
  }
  demcal::test::write_file(d / "t.csv", with_cell("density_kg_m3", "1e308"));
  expect_refused(demcal_in(d, "simulate --data t.csv --mix 'Gravel A'"), 2, "field 'density_kg_m3'");
}

TEST(BadInputs, CsvShapeProblemsGetClearMessages) {
  const auto d = dir_for("csvshape");
  fs::create_directories(d / "folder.csv");
  expect_refused(demcal_in(d, "estimator fit folder.csv"), 2, "is a directory");
  std::string text = demcal::test::slurp(bundled_csv());
  std::string semi = text;
  for (char& c : semi)
    if (c == ',') c = ';';
  demcal::test::write_file(d / "semi.csv", semi);
  expect_refused(demcal_in(d, "estimator fit semi.csv"), 2, "semicolon-separated");
  // CR-only line endings are read as lines: the same fit as the LF file.
  std::string cr = text;
  for (char& c : cr)
    if (c == '\n') c = '\r';
  demcal::test::write_file(d / "cr.csv", cr);
  const CliRun a = demcal_in(d, "estimator fit cr.csv --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CliRun b = demcal_in(d, "estimator fit --json");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja.at("rows"), jb.at("rows"));
  EXPECT_EQ(ja.at("loo_mean_abs_rel_error"), jb.at("loo_mean_abs_rel_error"));
  // A mix name with a NUL byte.
  std::string nul = with_cell("name", std::string("Gravel") + '\0' + "A");
  std::ofstream(d / "nul.csv", std::ios::binary) << nul;
  expect_refused(demcal_in(d, "estimator fit nul.csv"), 2, "NUL");
}

TEST(BadInputs, PlotDirThatIsAFileIsAnInputError) {
  const auto d = dir_for("plotdir");
  demcal::test::write_file(d / "plots", "not a folder");
  const CliRun r = demcal_in(d, "estimator discover --plot-dir plots");
  expect_refused(r, 2, "--plot-dir");
  EXPECT_LT(r.seconds, 5.0);  // checked before the analysis
}

TEST(BadInputs, FullDiskIsAResourceErrorNotAnInputError) {
  const auto d = dir_for("diskfull");
  // A file-size limit of 8 KiB (ulimit -f counts 512-byte blocks in sh) stands for a full disk: the
  // history file outgrows it, write() fails with EFBIG (SIGXFSZ ignored).
  const std::string cmd = "cd '" + d.string() + "' && sh -c \"trap '' XFSZ; ulimit -f 16; exec '" + DEMCAL_BINARY +
                          "' calibrate --mix 'Gravel A' --backend standin --h5 big.h5 --seeds 40 --max-evals 20 "
                          "--json >out.txt 2>err.txt\"";
  const int status = std::system(cmd.c_str());
  const std::string err = demcal::test::slurp(d / "err.txt");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << err;
  EXPECT_NE(err.find("resource error"), std::string::npos) << err;
  for (const auto& e : fs::directory_iterator(d))  // the failed write left no temporary behind
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(BadInputs, CalibratedMaterialColumnsOfValidateNameLineAndColumn) {
  const auto d = dir_for("calibrated_columns");
  const std::string lab = std::string(DEMCAL_SOURCE_DIR) + "/datasets/lab_table2_ec2.csv";
  const std::string mixes = "Gravel A\nGravel C\nGravel N\nCrushed A\nCrushed C\nCrushed N\nLight N\n";
  auto table = [&](const std::string& column, const std::string& gravel_c_value) {
    std::string t = "name,pb_strength_mpa," + column + "\n";
    std::size_t start = 0;
    while (start < mixes.size()) {
      const std::size_t end = mixes.find('\n', start);
      const std::string mix = mixes.substr(start, end - start);
      t += mix + ",7.0," + (mix == "Gravel C" ? gravel_c_value : std::string("30")) + "\n";
      start = end + 1;
    }
    return t;
  };
  demcal::test::write_file(d / "unknown.csv", table("flat_joint.nonsense_mpa", "30"));
  expect_refused(demcal_in(d, "validate " + lab + " --calibrated unknown.csv --backend standin"), 2,
                 "unknown.csv:1: field 'flat_joint.nonsense_mpa': no material parameter of this name");
  demcal::test::write_file(d / "negative.csv", table("flat_joint.cohesion_mpa", "-3"));
  expect_refused(demcal_in(d, "validate " + lab + " --calibrated negative.csv --backend standin"), 2,
                 "negative.csv:3: field 'flat_joint.cohesion_mpa'");
  demcal::test::write_file(d / "words.csv", table("flat_joint.cohesion_mpa", "lots"));
  expect_refused(demcal_in(d, "validate " + lab + " --calibrated words.csv --backend standin"), 2,
                 "words.csv:3: field 'flat_joint.cohesion_mpa'");
}
