// SPDX-License-Identifier: MIT
// Deterministic mutation fuzzer for demcal's input readers (issue 11): the CSV reader (mix table and
// estimator dataset), the TOML simulation config and the HDF5 history and packing readers. Each seed
// of the corpus is mutated `--iterations` times by a SplitMix64 stream (bit flips, byte edits,
// chunk deletion/duplication, splices of "hostile" tokens: 1e308, -1, NUL, CR, ';', quotes, huge
// counts). A reader may accept the input or throw dem::InputError; anything else (another
// exception, a crash, a sanitizer report) fails, and the input is saved to --crash-dir to become a
// regression case (tests/fuzz/corpus/<reader>/regress-*). Same corpus and seed: same inputs, so a
// CI failure is reproducible: `fuzz_readers tests/fuzz/corpus --iterations N --seed S`.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "calib/history.hpp"
#include "dem/config.hpp"
#include "dem/csv.hpp"
#include "dem/error.hpp"
#include "dem/io/packing_io.hpp"
#include "dem/mix.hpp"
#include "estimator/dataset.hpp"

namespace fs = std::filesystem;

namespace {

struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

const std::vector<std::string> kTokens = {
    "1e308", "-1e308", "1e-320", "-1", "0", "nan", "inf", "-0", "99999999999999999999", "18446744073709551616",
    std::string(1, '\0'), "\r", "\r\n", "\n", ";", ",", "\"", "\"\"", "#", "=", "[", "]", "[[a]]", "\xEF\xBB\xBF",
    "\xFF\xFE", "2.5", "1e8", "frac_0_0", "frac_8_4", "name", "seed = ", "[specimen]", "\\u0000", "'''", "\t"};

std::string mutate(std::string s, SplitMix& rng) {
  const std::size_t edits = 1 + rng.below(4);
  for (std::size_t e = 0; e < edits; ++e) {
    const std::size_t pos = rng.below(s.size() + 1);
    switch (rng.below(7)) {
      case 0:
        if (!s.empty()) s[rng.below(s.size())] ^= static_cast<char>(1u << rng.below(8));
        break;
      case 1:
        if (!s.empty()) s[rng.below(s.size())] = static_cast<char>(rng.below(256));
        break;
      case 2: s.insert(pos, kTokens[rng.below(kTokens.size())]); break;
      case 3:
        if (pos < s.size()) s.erase(pos, 1 + rng.below(std::min<std::size_t>(16, s.size() - pos)));
        break;
      case 4:
        if (pos < s.size()) s.insert(pos, s.substr(pos, 1 + rng.below(64)));
        break;
      case 5: {  // replace a token-sized run with a hostile token
        if (pos < s.size()) s.replace(pos, 1 + rng.below(std::min<std::size_t>(8, s.size() - pos)), kTokens[rng.below(kTokens.size())]);
        break;
      }
      default:
        if (!s.empty()) s.resize(rng.below(s.size()));  // truncation
        break;
    }
  }
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// Feeds one input to one reader. Returns "" when it was accepted or refused as bad input.
std::string feed(const std::string& reader, const std::string& input, const fs::path& scratch) {
  try {
    if (reader == "csv") {
      const auto t = dem::parse_csv(input, "fuzz.csv");
      (void)t;
      spit(scratch / "fuzz.csv", input);
      try {
        (void)dem::load_mix_table(scratch / "fuzz.csv");
      } catch (const dem::InputError&) {
      }
      (void)estimator::parse_dataset(input, "fuzz.csv");
    } else if (reader == "toml") {
      (void)dem::parse_simulation_config(input, scratch / "fuzz.toml");
    } else if (reader == "history") {
      spit(scratch / "fuzz.h5", input);
      (void)calib::load_history(scratch / "fuzz.h5");
    } else if (reader == "packing") {
      spit(scratch / "fuzz.h5", input);
      (void)dem::io::load_packing(scratch / "fuzz.h5");
    }
  } catch (const dem::InputError&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("uncaught ") + typeid(e).name() + ": " + e.what();
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_readers CORPUS_DIR [--iterations N] [--seed S] [--seconds T] [--crash-dir D]\n";
    return 2;
  }
  const fs::path corpus = argv[1];
  std::size_t iterations = 300;
  std::uint64_t seed = 1;
  double seconds = 60.0;
  fs::path crash_dir = fs::temp_directory_path() / "demcal_fuzz_crashes";
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--iterations") iterations = std::stoul(argv[i + 1]);
    else if (k == "--seed") seed = std::stoull(argv[i + 1]);
    else if (k == "--seconds") seconds = std::stod(argv[i + 1]);
    else if (k == "--crash-dir") crash_dir = argv[i + 1];
  }
  const fs::path scratch = fs::temp_directory_path() / ("demcal_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t runs = 0, failures = 0;
  for (const char* reader : {"csv", "toml", "history", "packing"}) {
    if (!fs::is_directory(corpus / reader)) continue;
    std::vector<fs::path> seeds;
    for (const auto& e : fs::directory_iterator(corpus / reader)) seeds.push_back(e.path());
    std::sort(seeds.begin(), seeds.end());
    for (const auto& seed_file : seeds) {
      const std::string original = slurp(seed_file);
      SplitMix rng{seed ^ std::hash<std::string>{}(seed_file.filename().string())};
      for (std::size_t it = 0; it <= iterations; ++it) {
        const std::string input = it == 0 ? original : mutate(original, rng);
        ++runs;
        if (const auto why = feed(reader, input, scratch); !why.empty()) {
          ++failures;
          fs::create_directories(crash_dir);
          const fs::path saved = crash_dir / (std::string(reader) + "-" + seed_file.filename().string() + "-" + std::to_string(it));
          spit(saved, input);
          std::cerr << reader << " " << seed_file.filename().string() << " mutation " << it << ": " << why
                    << " (input saved to " << saved.string() << ")\n";
        }
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) break;
      }
    }
  }
  fs::remove_all(scratch);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "fuzz_readers: " << runs << " inputs in " << dt << " s, " << failures << " failures\n";
  return failures == 0 ? 0 : 1;
}
