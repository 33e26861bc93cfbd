// SPDX-License-Identifier: MIT
#include "output.hpp"

#include "dem/lab/measurement.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "dem/error.hpp"
#include "dem/io/h5.hpp"

namespace demcal::cli {

namespace {
thread_local OutputCapture* active_capture = nullptr;
}

OutputCapture::OutputCapture() { active_capture = this; }
OutputCapture::~OutputCapture() { active_capture = nullptr; }
bool capturing() { return active_capture != nullptr; }

void emit_array(std::string name, std::vector<double> data, std::vector<std::size_t> shape) {
  if (active_capture) active_capture->arrays.emplace_back(std::move(name), CapturedArray{std::move(data), std::move(shape)});
}

void print_json(const nlohmann::json& j) {
  if (active_capture) {
    active_capture->json = j;
    return;
  }
  std::cout << j.dump(2) << std::endl;
}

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



std::string count_of(std::size_t count, const std::string& noun, const std::string& plural) {
  return std::to_string(count) + " " + (count == 1 ? noun : plural.empty() ? noun + "s" : plural);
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
