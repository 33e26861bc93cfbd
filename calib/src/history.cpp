// SPDX-License-Identifier: MIT
#include "calib/history.hpp"

#include <span>

#include <cmath>

#include <nlohmann/json.hpp>

#include "calib/calibration_fields.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/schema_h5.hpp"

#ifndef DEMCAL_GIT_REV
#define DEMCAL_GIT_REV "unknown"
#endif

namespace calib {
namespace {

namespace h5 = dem::h5;

std::vector<std::int64_t> flags(const std::vector<bool>& v) { return {v.begin(), v.end()}; }

}  // namespace

void save_history(const std::filesystem::path& path, const History& h) {
  const std::size_t n = h.records.size(), k = h.seeds;
  std::vector<double> peak, run_s, gen_s, pgen_s;
  std::vector<std::int64_t> ok, cached;
  std::vector<std::string> messages;
  for (const auto& r : h.records) {
    DEM_ASSERT(r.peak_pa.size() == k && r.run_ok.size() == k && r.messages.size() == k, "record size != seeds");
    peak.insert(peak.end(), r.peak_pa.begin(), r.peak_pa.end());
    run_s.insert(run_s.end(), r.run_seconds.begin(), r.run_seconds.end());
    gen_s.insert(gen_s.end(), r.genesis_seconds.begin(), r.genesis_seconds.end());
    pgen_s.insert(pgen_s.end(), r.packing_genesis_seconds.begin(), r.packing_genesis_seconds.end());
    const auto o = flags(r.run_ok), c = flags(r.packing_from_cache);
    ok.insert(ok.end(), o.begin(), o.end());
    cached.insert(cached.end(), c.begin(), c.end());
    messages.insert(messages.end(), r.messages.begin(), r.messages.end());
  }
  h5::AtomicPath out(path);
  {
    h5::Handle f = h5::create_file(out.tmp());
    const hid_t root = f.id();
    dem::io::write_root_attrs(root, std::string(kHistorySchema), h.command_line);
    h5::write_attr(root, "format", std::string(kHistoryFormat));  // alias of schema (files before issue 17)
    h5::write_attr(root, "version", kHistoryVersion);
    h5::write_attr(root, "git_rev", DEMCAL_GIT_REV);  // alias of git_revision (files before issue 17)
    dem::io::write_attrs(root, history_fields(), h);
    h5::Handle g = h5::create_group(root, "evaluations");
    const hid_t e = g.id();
    h5::write_attr(e, "count", static_cast<std::int64_t>(n));
    dem::io::write_columns(e, evaluation_fields(), std::span<const EvaluationRecord>(h.records), true);
    h5::write_matrix(e, "peak_pa", peak, n, k, "Pa");
    h5::write_matrix(e, "run_seconds", run_s, n, k, "s");
    h5::write_matrix(e, "genesis_seconds", gen_s, n, k, "s");
    h5::write_matrix(e, "packing_genesis_seconds", pgen_s, n, k, "s");
    h5::write_vector(e, "run_ok", std::span<const std::int64_t>(ok), "");
    h5::write_vector(e, "packing_from_cache", std::span<const std::int64_t>(cached), "");
    h5::write_strings(e, "messages", messages);
    h5::flush_file(f, out.tmp());
  }
  out.commit();
}

History load_history(const std::filesystem::path& path) {
  h5::Handle f = h5::open_file(path);
  const hid_t root = f.id();
  const bool by_schema = h5::has_attr(root, "schema") && h5::read_attr_string(root, "schema") == kHistorySchema;
  const bool by_format = h5::has_attr(root, "format") && h5::read_attr_string(root, "format") == kHistoryFormat;
  if (!by_schema && !by_format) throw dem::InputError(path.string() + ": not a demcal calibration history");
  if (const auto v = h5::read_attr_int(root, "version"); v != kHistoryVersion)
    throw dem::InputError(path.string() + ": history schema version " + std::to_string(v) + ", this build reads " +
                          std::to_string(kHistoryVersion));
  History h;
  dem::io::read_attrs(root, history_fields(), h, path.string());
  if (h5::has_attr(root, "command_line")) h.command_line = h5::read_attr_string(root, "command_line");
  h5::Handle g = h5::open_group(root, "evaluations");
  const hid_t e = g.id();
  const auto n = static_cast<std::size_t>(h5::read_attr_int(e, "count"));
  const std::size_t k = h.seeds;
  dem::io::read_columns(e, evaluation_fields(), h.records, n, path.string() + ": evaluations");
  auto matrix = [&](const char* name) {
    auto m = h5::read_vector(e, name);
    if (m.size() != n * k) throw dem::InputError(path.string() + ": evaluations/" + name + " has the wrong size");
    return m;
  };
  const auto peak = matrix("peak_pa");
  const auto run_s = matrix("run_seconds");
  const auto gen_s = matrix("genesis_seconds");
  const auto pgen_s = matrix("packing_genesis_seconds");
  const auto ok = h5::read_vector_int(e, "run_ok");
  const auto cached = h5::read_vector_int(e, "packing_from_cache");
  const auto messages = h5::read_strings(e, "messages");
  if (ok.size() != n * k || cached.size() != n * k || messages.size() != n * k)
    throw dem::InputError(path.string() + ": evaluation datasets disagree in length");
  for (std::size_t i = 0; i < n; ++i) {
    EvaluationRecord& r = h.records[i];
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t q = i * k + j;
      r.peak_pa.push_back(peak[q]);
      r.run_ok.push_back(ok[q] != 0);
      r.messages.push_back(messages[q]);
      r.run_seconds.push_back(run_s[q]);
      r.packing_from_cache.push_back(cached[q] != 0);
      r.genesis_seconds.push_back(gen_s[q]);
      r.packing_genesis_seconds.push_back(pgen_s[q]);
    }
  }
  return h;
}

std::vector<std::string> differing_inputs(std::string_view a, std::string_view b) {
  using nlohmann::json;
  const json ja = json::parse(a, nullptr, false), jb = json::parse(b, nullptr, false);
  if (ja.is_discarded() || jb.is_discarded() || !ja.is_object() || !jb.is_object()) return {"inputs"};
  std::vector<std::string> keys;
  for (const auto& [key, value] : ja.items())
    if (!jb.contains(key) || jb.at(key) != value) keys.push_back(key);
  for (const auto& [key, value] : jb.items())
    if (!ja.contains(key)) keys.push_back(key);
  return keys;
}

}  // namespace calib
