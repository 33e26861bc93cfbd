// SPDX-License-Identifier: MIT
#include "output.hpp"

#include "dem/lab/measurement.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "dem/error.hpp"
#include "dem/io/h5.hpp"

namespace demcal::cli {

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  dem::h5::AtomicPath out(path);
  {
    std::ofstream f(out.tmp(), std::ios::binary);
    if (!f) throw dem::InputError(path.string() + ": cannot write");
    f << text;
    if (!f) throw dem::ResourceError(path.string() + ": write failed (disk full?)");
  }
  out.commit();
}

std::string TextTable::render() const {
  std::vector<std::size_t> w(header.size(), 0);
  for (std::size_t c = 0; c < header.size(); ++c) w[c] = header[c].size();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
  std::ostringstream os;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < w.size(); ++c) {
      const std::string& s = c < r.size() ? r[c] : std::string();
      if (c == 0) {
        os << s << std::string(w[c] - s.size(), ' ');
      } else {
        os << "  " << std::string(w[c] - s.size(), ' ') << s;
      }
    }
    os << '\n';
  };
  line(header);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  os << std::string(total > 2 ? total - 2 : 0, '-') << '\n';
  for (const auto& r : rows) line(r);
  return os.str();
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// Measurement-sphere profile as JSON (MPa, mm), tension positive.
nlohmann::json profile_json(const dem::lab::StressProfile& p, const char* line) {
  nlohmann::json spheres = nlohmann::json::array();
  for (std::size_t k = 0; k < p.spheres.size(); ++k) {
    const auto& sp = p.spheres[k];
    const auto& st = p.stress[k].stress_pa;
    spheres.push_back({{"x_mm", sp.centre_m.x * 1e3},
                       {"y_mm", sp.centre_m.y * 1e3},
                       {"z_mm", sp.centre_m.z * 1e3},
                       {"radius_mm", sp.radius_m * 1e3},
                       {"particles", p.stress[k].particles},
                       {"porosity", p.stress[k].porosity},
                       {"sxx_mpa", st(0, 0) / 1e6},
                       {"syy_mpa", st(1, 1) / 1e6},
                       {"szz_mpa", st(2, 2) / 1e6},
                       {"sxy_mpa", st(0, 1) / 1e6},
                       {"syz_mpa", st(1, 2) / 1e6},
                       {"szx_mpa", st(2, 0) / 1e6}});
  }
  return {{"line", line}, {"load_kn", p.load_n / 1e3}, {"step", p.step}, {"spheres", spheres}};
}


}  // namespace demcal::cli
