// SPDX-License-Identifier: MIT
#include "dem/plot/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace dem::plot {
namespace {

constexpr double kMinStep = 1e-300;
constexpr int kMinExponent = -307;
constexpr int kMaxExponent = 308;

/// The double nearest to 10^e for |e| <= 22 (both operands of the division are exact), so that
/// ticks equal the decimal literals they print as.
double pow10(int e) {
  if (e < -22 || e > 22) return std::pow(10.0, e);
  double p = 1.0;
  for (int i = 0; i < std::abs(e); ++i) p *= 10.0;
  return e >= 0 ? p : 1.0 / p;
}

/// step = mantissa * 10^exponent with mantissa in {1, 2, 5}.
struct Step {
  int mantissa = 1;
  int exponent = 0;
  [[nodiscard]] double multiple(double k) const {
    const double n = k * mantissa;
    return exponent >= 0 ? n * pow10(exponent) : n / pow10(-exponent);
  }
};

Step decompose_nice(double span, int target_count) {
  // Steps below kMinStep would be denormal: a span that thin is widened by the callers anyway.
  const double raw = std::max(span / std::max(1, target_count), kMinStep);
  int e = static_cast<int>(std::floor(std::log10(raw)));
  double f = raw / pow10(e);
  if (f >= 10.0) {  // log10 rounding just below a power of ten
    ++e;
    f /= 10.0;
  }
  // Nearest of 1, 2, 5, 10 in ratio: the thresholds are their geometric means.
  if (f < 1.4142135623730951) return {1, e};
  if (f < 3.1622776601683795) return {2, e};
  if (f < 7.0710678118654755) return {5, e};
  return {1, e + 1};
}

/// Decomposes a step produced by nice_step back into mantissa and exponent.
Step decompose_step(double step) {
  int e = static_cast<int>(std::floor(std::log10(step)));
  for (int guard = 0; guard < 2; ++guard) {
    const double m = step / pow10(e);
    if (m >= 9.5) {
      ++e;
    } else if (m < 0.95) {
      --e;
    } else {
      break;
    }
  }
  const double m = step / pow10(e);
  return {static_cast<int>(std::lround(m)), e};
}

/// floor(log10(v)) for v > 0, exact at powers of ten.
int decade_floor(double v) {
  int e = static_cast<int>(std::floor(std::log10(v)));
  if (pow10(e + 1) <= v) ++e;
  if (pow10(e) > v) --e;
  return e;
}

std::string trim_exponent(const char* s) {  // "2.5e+06" -> "2.5e6", "1e-05" -> "1e-5"
  std::string out(s);
  const auto epos = out.find('e');
  if (epos == std::string::npos) return out;
  std::string mant = out.substr(0, epos);
  if (mant.find('.') != std::string::npos) {  // "1.0e6" -> "1e6", "1.50e6" -> "1.5e6"
    while (mant.back() == '0') mant.pop_back();
    if (mant.back() == '.') mant.pop_back();
  }
  const int exp = std::atoi(out.c_str() + epos + 1);
  return mant + "e" + std::to_string(exp);
}

}  // namespace

double nice_step(double span, int target_count) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const Step s = decompose_nice(span, target_count);
  return s.multiple(1.0);
}

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (!(hi - lo > kMinStep)) {
    const double widen = 0.1 * std::max(std::abs(lo), std::abs(hi));
    const double by = widen > kMinStep ? widen : 1.0;  // 0 and denormals: widen by 1
    lo -= by;
    hi += by;
  }
  const double span = hi - lo;
  if (!std::isfinite(span)) return {lo, hi};
  const Step s = decompose_nice(span, target_count);
  const double step = s.multiple(1.0);
  const double k0 = std::floor(lo / step);
  const double k1 = std::ceil(hi / step);
  std::vector<double> ticks;
  for (double k = k0; k <= k1 && ticks.size() < 1000; k += 1.0) {
    const double v = s.multiple(k);
    ticks.push_back(v == 0.0 ? 0.0 : v);  // no -0
  }
  return ticks;
}

std::vector<double> integer_ticks(double lo, double hi, int target_count) {
  constexpr double kMaxExactInteger = 1e15;  // whole numbers stay exact doubles below 2^53
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (std::abs(lo) > kMaxExactInteger || std::abs(hi) > kMaxExactInteger) return {};
  const double step = hi > lo ? std::max(1.0, nice_step(hi - lo, target_count)) : 1.0;
  const double k0 = std::floor(lo / step), k1 = std::ceil(hi / step);
  std::vector<double> ticks;
  for (double k = k0; k <= k1 && ticks.size() < 1000; k += 1.0) {
    const double v = k * step;
    ticks.push_back(v == 0.0 ? 0.0 : v);
  }
  if (ticks.size() < 2) ticks.push_back(ticks.empty() ? std::floor(lo) : ticks.back() + 1.0);
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi, int max_count) {
  if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) return {};
  // Exponents stay within normal doubles: 1e-307 > DBL_MIN and 1e308 < DBL_MAX.
  const int e0 = std::clamp(decade_floor(lo), kMinExponent, kMaxExponent);
  int e1 = decade_floor(hi);
  if (pow10(e1) < hi) ++e1;
  e1 = std::clamp(e1, e0, kMaxExponent);
  const int n = e1 - e0 + 1;
  const int stride = std::max(1, (n + std::max(1, max_count) - 1) / std::max(1, max_count));
  // Align to multiples of the stride so that 1 (10^0) is a tick whenever it is in range.
  auto floor_div = [](int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  const int first = floor_div(e0, stride) * stride;
  const int last = -floor_div(-e1, stride) * stride;
  std::vector<double> ticks;
  for (int e = first; e <= last; e += stride) ticks.push_back(pow10(e));
  return ticks;
}

std::string format_tick(double value, double step) {
  if (!std::isfinite(value)) return value != value ? "nan" : (value > 0 ? "inf" : "-inf");
  if (!(step > 0.0) || !std::isfinite(step)) step = 1.0;
  const Step s = decompose_step(step);
  if (std::abs(value) < 0.5 * step) return "0";
  char buf[64];
  if (step >= 1e5 || step < 1e-4) {
    const int value_exp = decade_floor(std::abs(value) * (1.0 + 1e-12));
    const int decimals = std::max(0, value_exp - s.exponent);
    std::snprintf(buf, sizeof buf, "%.*e", decimals, value);
    return trim_exponent(buf);
  }
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -s.exponent), value);
  return buf;
}

std::string format_log_tick(double value) {
  if (!(value > 0.0) || !std::isfinite(value)) return format_tick(value, 1.0);
  const int e = decade_floor(value * (1.0 + 1e-12));
  char buf[64];
  if (e >= -4 && e < 6) {
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -e), value);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.0e", value);
  return trim_exponent(buf);
}

}  // namespace dem::plot
