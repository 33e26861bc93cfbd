// SPDX-License-Identifier: MIT
#include "output.hpp"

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
    if (!f) throw dem::InputError(path.string() + ": write failed");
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

}  // namespace demcal::cli
