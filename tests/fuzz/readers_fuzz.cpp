// SPDX-License-Identifier: MIT
// Deterministic mutation fuzzer for demcal's input readers (issue 11): the CSV reader (mix table and
// estimator dataset), the TOML simulation config and the HDF5 history and packing readers. Each seed
// of the corpus is mutated `--iterations` times by a SplitMix64 stream: text seeds by bytes (bit
// flips, byte edits, chunk deletion/duplication, truncation, splices of "hostile" tokens: 1e308, -1,
// NUL, CR, ';', quotes, huge counts), HDF5 seeds by structure (see mutate_h5). A reader may accept the input or throw dem::InputError; anything else (another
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
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include <hdf5.h>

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

// HDF5 seeds are mutated structurally, through the HDF5 API: a dataset or an attribute deleted,
// replaced by one of another type, length or a hostile value, or the file truncated. Flipping raw
// bytes inside an HDF5 file instead tests libhdf5's own parser, and 1.10 hangs in H5HG_read on a
// corrupt global heap, which no reader above it can prevent (docs/bad_inputs.md).
struct H5Objects {
  std::vector<std::string> datasets;
  std::vector<std::pair<std::string, std::string>> attributes;  // (object path, name)
};

herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* op) {
  auto* ctx = static_cast<std::pair<H5Objects*, std::string>*>(op);
  ctx->first->attributes.emplace_back(ctx->second, name);
  return 0;
}

herr_t collect(hid_t obj, const char* name, const H5O_info_t* info, void* op) {
  auto* objs = static_cast<H5Objects*>(op);
  const std::string path = std::string(name) == "." ? "/" : std::string("/") + name;
  if (info->type == H5O_TYPE_DATASET) objs->datasets.push_back(path);
  std::pair<H5Objects*, std::string> ctx{objs, path};
  const hid_t o = H5Oopen(obj, name, H5P_DEFAULT);
  if (o >= 0) {
    hsize_t idx = 0;
    H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr, &ctx);
    H5Oclose(o);
  }
  return 0;
}

const double kHostile[] = {std::numeric_limits<double>::quiet_NaN(), -1.0, 0.0, 1e308, -1e308, 1e-320,
                           std::numeric_limits<double>::infinity(), 3.0e9};

void write_doubles(hid_t loc, const std::string& name, std::size_t n, SplitMix& rng, bool attribute) {
  std::vector<double> v(n);
  for (auto& x : v) x = kHostile[rng.below(std::size(kHostile))];
  const hsize_t dims[1] = {n};
  const hid_t space = n == 1 && rng.below(2) ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr);
  const hid_t id = attribute ? H5Acreate2(loc, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT)
                             : H5Dcreate2(loc, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (id >= 0 && n > 0) {
    if (attribute) H5Awrite(id, H5T_NATIVE_DOUBLE, v.data());
    else H5Dwrite(id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  }
  if (id >= 0) attribute ? H5Aclose(id) : H5Dclose(id);
  H5Sclose(space);
}

void write_string_attr(hid_t loc, const std::string& name, const std::string& value) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(loc, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = value.c_str();
  if (a >= 0) {
    H5Awrite(a, t, &p);
    H5Aclose(a);
  }
  H5Sclose(space);
  H5Tclose(t);
}

// Writes a structurally mutated copy of the HDF5 seed `seed` to `out`.
void mutate_h5(const fs::path& seed, const fs::path& out, SplitMix& rng) {
  fs::copy_file(seed, out, fs::copy_options::overwrite_existing);
  if (rng.below(8) == 0) {  // a truncated copy (an interrupted transfer)
    fs::resize_file(out, rng.below(static_cast<std::size_t>(fs::file_size(out))));
    return;
  }
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  H5Objects objs;
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, collect, &objs);
  const std::size_t edits = 1 + rng.below(3);
  for (std::size_t e = 0; e < edits; ++e) {
    const bool on_attr = rng.below(2) == 0 || objs.datasets.empty();
    if (on_attr && !objs.attributes.empty()) {
      const auto& [obj, name] = objs.attributes[rng.below(objs.attributes.size())];
      const hid_t o = H5Oopen(f, obj.c_str(), H5P_DEFAULT);
      if (o < 0) continue;
      H5Adelete(o, name.c_str());
      switch (rng.below(4)) {
        case 0: break;  // deleted
        case 1: write_doubles(o, name, 1, rng, true); break;
        case 2: write_string_attr(o, name, kTokens[rng.below(kTokens.size())] + "x"); break;
        default: write_doubles(o, name, 1 + rng.below(4), rng, true); break;
      }
      H5Oclose(o);
    } else if (!objs.datasets.empty()) {
      const std::string path = objs.datasets[rng.below(objs.datasets.size())];
      H5Ldelete(f, path.c_str(), H5P_DEFAULT);
      if (rng.below(3) != 0) write_doubles(f, path, rng.below(6), rng, false);
    }
  }
  H5Fclose(f);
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
      (void)calib::load_history(scratch / "fuzz.h5");  // written by mutate_h5
    } else if (reader == "packing") {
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
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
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
      const bool h5 = std::string(reader) == "history" || std::string(reader) == "packing";
      for (std::size_t it = 0; it <= iterations; ++it) {
        std::string input;
        if (h5) {
          if (it == 0) fs::copy_file(seed_file, scratch / "fuzz.h5", fs::copy_options::overwrite_existing);
          else mutate_h5(seed_file, scratch / "fuzz.h5", rng);
          input = slurp(scratch / "fuzz.h5");
        } else {
          input = it == 0 ? original : mutate(original, rng);
        }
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
