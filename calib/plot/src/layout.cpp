// SPDX-License-Identifier: MIT
#include "layout.hpp"

#include <cfloat>
#include <functional>

#include "dem/plot/ticks.hpp"

namespace dem::plot::detail {
namespace {

constexpr double kAutoMargin = 0.04;  ///< fraction of the data span added at each free axis end
constexpr double kMinSpan = 1e-300;   ///< thinner data ranges count as constant

/// Range of the finite (and, on a log axis, positive) values seen.
struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool log = false;
  void add(double v) {
    if (!std::isfinite(v) || (log && !(v > 0.0))) return;
    // Beyond kMaxMagnitude spans overflow; such points still draw, clipped, at the frame.
    v = std::clamp(v, -kMaxMagnitude, kMaxMagnitude);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return lo > hi; }
};

double clamp_finite(double v) { return std::clamp(v, -DBL_MAX, DBL_MAX); }

Scale resolve_linear(const Axis& axis, Extent data) {
  if (data.empty()) {
    data.lo = axis.min ? *axis.min : (axis.max ? *axis.max - 1.0 : 0.0);
    data.hi = data.lo + 1.0;
  }
  if (!(data.hi - data.lo > kMinSpan)) {  // constant data
    const double widen = 0.1 * std::max(std::abs(data.lo), std::abs(data.hi));
    const double by = widen > kMinSpan ? widen : 1.0;  // 0 and denormals: widen by 1
    data.lo -= by;
    data.hi += by;
  }
  const double pad = kAutoMargin * data.hi - kAutoMargin * data.lo;  // no overflow
  const double span = clamp_finite(data.hi - data.lo);
  Scale s;
  s.lo = axis.min ? *axis.min : clamp_finite(data.lo - pad);
  s.hi = axis.max ? *axis.max : clamp_finite(data.hi + pad);
  if (!(s.hi > s.lo)) {  // one end fixed beyond all the data
    if (axis.min) {
      s.hi = clamp_finite(s.lo + span);
    } else {
      s.lo = clamp_finite(s.hi - span);
    }
  }
  return s;
}

double decade_floor(double v) { return log_ticks(v, v).front(); }
double decade_ceil(double v) { return log_ticks(v, v).back(); }

Scale resolve_log(const Axis& axis, Extent data) {
  Scale s;
  s.log = true;
  if (data.empty()) {
    data.lo = axis.min ? *axis.min : (axis.max ? *axis.max / 10.0 : 1.0);
    data.hi = axis.max ? *axis.max : data.lo * 10.0;
  }
  double lo = decade_floor(data.lo);
  double hi = decade_ceil(data.hi);
  if (lo == hi) {
    lo /= 10.0;
    hi *= 10.0;
  }
  s.lo = axis.min ? *axis.min : lo;
  s.hi = axis.max ? *axis.max : hi;
  if (!(s.hi > s.lo)) {
    if (axis.min) {
      s.hi = s.lo * (hi / lo);
    } else {
      s.lo = s.hi / (hi / lo);
    }
  }
  return s;
}

Scale resolve(const Axis& axis, const Extent& data) {
  return axis.log_scale ? resolve_log(axis, data) : resolve_linear(axis, data);
}

bool in_range(const Scale& s, double v) {
  const double tol = 1e-9;
  const double u = s.unit(v);
  return u >= -tol && u <= 1.0 + tol;
}

AxisTicks linear_ticks(const Scale& s, int target, bool integer = false) {
  AxisTicks t;
  const double step = integer ? std::max(1.0, nice_step(s.hi - s.lo, target))
                              : nice_step(s.hi - s.lo, target);
  for (const double v : integer ? integer_ticks(s.lo, s.hi, target) : nice_ticks(s.lo, s.hi, target)) {
    if (!in_range(s, v)) continue;
    t.major.push_back(v);
    t.labels.push_back(format_tick(v, step));
  }
  return t;
}

/// Decade ticks; with `label_2_5` also labels 2 and 5 x 10^k, for ranges of a few decades.
AxisTicks log_axis_ticks(const Scale& s, int max_count, bool label_2_5) {
  AxisTicks t;
  const std::vector<double> decades = log_ticks(s.lo, s.hi, max_count);
  const bool every_decade = decades.size() < 2 || decades[1] / decades[0] < 10.5;
  std::vector<std::pair<double, bool>> ticks;  // value, labelled
  for (const double d : log_ticks(s.lo, s.hi, every_decade ? 1000 : max_count)) {
    if (in_range(s, d)) ticks.emplace_back(d, true);
    if (!every_decade) continue;
    for (int m = 2; m <= 9; ++m) {
      const double v = m * d;
      if (in_range(s, v)) ticks.emplace_back(v, label_2_5 && (m == 2 || m == 5));
    }
  }
  std::sort(ticks.begin(), ticks.end());
  for (const auto& [v, labelled] : ticks) {
    if (labelled) {
      t.major.push_back(v);
      t.labels.push_back(format_log_tick(v));
    } else {
      t.minor.push_back(v);
    }
  }
  if (t.major.size() < 2) {  // less than a decade: plain nice ticks, placed logarithmically
    AxisTicks lin = linear_ticks(Scale{s.lo, s.hi, false}, 4);
    t.major.clear();
    t.labels.clear();
    for (std::size_t i = 0; i < lin.major.size(); ++i) {
      if (lin.major[i] > 0.0) {
        t.major.push_back(lin.major[i]);
        t.labels.push_back(lin.labels[i]);
      }
    }
    t.minor.clear();
  }
  return t;
}

/// The densest ticks whose labels pass `fits` (labels are tried from dense to sparse).
AxisTicks choose_ticks(const Scale& s, int target, bool integer,
                       const std::function<bool(const AxisTicks&)>& fits) {
  if (s.log) {
    for (const bool label_2_5 : {true, false}) {
      for (int max_count = 12; max_count >= 2; --max_count) {
        AxisTicks t = log_axis_ticks(s, max_count, label_2_5);
        if (fits(t)) return t;
      }
    }
    return log_axis_ticks(s, 2, false);
  }
  for (int n = target; n >= 2; --n) {
    AxisTicks t = linear_ticks(s, n, integer);
    if (fits(t)) return t;
  }
  return linear_ticks(s, 1, integer);
}

Extent x_extent(const Chart& c) {
  Extent e;
  e.log = c.x.log_scale;
  for (const Series& s : c.series) {
    for (const double v : s.x) e.add(v);
  }
  for (const Bar& b : c.bars) {
    e.add(b.low);
    e.add(b.high);
  }
  if (c.bar_baseline) e.add(*c.bar_baseline);
  if (!c.bars.empty()) {
    for (const ReferenceLine& r : c.reference_lines) e.add(r.value);
  }
  return e;
}

Extent y_extent(const Chart& c) {
  Extent e;
  e.log = c.y.log_scale;
  for (const Series& s : c.series) {
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i])) continue;
      e.add(s.y[i]);
      if (!s.y_err.empty() && std::isfinite(s.y_err[i])) {
        e.add(s.y[i] - s.y_err[i]);
        e.add(s.y[i] + s.y_err[i]);
      }
    }
  }
  for (const ReferenceLine& r : c.reference_lines) e.add(r.value);
  return e;
}

int max_label_width(const std::vector<std::string>& labels, int scale) {
  int w = 0;
  for (const std::string& l : labels) w = std::max(w, raster::text_width(l, scale));
  return w;
}

}  // namespace

Metrics::Metrics(const Chart& c) {
  text = std::clamp(static_cast<int>(std::lround(std::min(c.width_px, c.height_px) / 300.0)), 1, 8);
  title = text + 1;
  if (!c.title.empty() && raster::text_width(c.title, title) > c.width_px - 10 * text) {
    title = text;
  }
  pad = 6 * text;
  gap = 3 * text;
  tick = 3 * text;
  frame = std::max(1, text / 2);
  line = 1.1 * text + 0.3;
  marker = 2.2 * text + 0.5;
}

Layout compute_layout(const Chart& c) {
  Layout L(c);
  const Metrics& m = L.m;
  L.bar_chart = !c.bars.empty();
  const int w = c.width_px, h = c.height_px;

  const int top = m.pad + (c.title.empty() ? m.gap : raster::text_height(m.title) + 2 * m.gap);
  const int bottom =
      m.pad + m.tick + m.gap + m.text_h() + (c.x.label.empty() ? 0 : m.gap + m.text_h());
  L.area.top = top;
  L.area.bottom = std::max(top + 20, h - 1 - bottom);
  const int plot_h = L.area.bottom - L.area.top;

  L.x = resolve(c.x, x_extent(c));
  int left = m.pad;
  if (L.bar_chart) {
    int widest = 0;
    for (const Bar& b : c.bars) widest = std::max(widest, raster::text_width(b.label, m.text));
    left += widest + 2 * m.gap;
  } else {
    L.y = resolve(c.y, y_extent(c));
    const int min_spacing = m.text_h() + 3 * m.gap;
    L.yt = choose_ticks(L.y, std::clamp(plot_h / (30 * m.text), 2, 10), c.y.integer, [&](const AxisTicks& t) {
      for (std::size_t i = 1; i < t.major.size(); ++i) {
        if (std::abs(L.y.unit(t.major[i]) - L.y.unit(t.major[i - 1])) * plot_h < min_spacing) {
          return false;
        }
      }
      return true;
    });
    left += max_label_width(L.yt.labels, m.text) + m.gap + m.tick;
    if (!c.y.label.empty()) left += m.text_h() + 2 * m.gap;
  }
  left = std::min(left, w / 2);
  L.area.left = left;

  // The right margin must hold half of the last x label; two passes settle it.
  int right_margin = m.pad + 4 * m.text;
  for (int pass = 0; pass < 2; ++pass) {
    L.area.right = std::max(left + 20, w - 1 - right_margin);
    const int plot_w = L.area.right - L.area.left;
    L.xt = choose_ticks(L.x, std::clamp(plot_w / (50 * m.text), 2, 10), c.x.integer, [&](const AxisTicks& t) {
      for (std::size_t i = 1; i < t.major.size(); ++i) {
        const double dist = std::abs(L.x.unit(t.major[i]) - L.x.unit(t.major[i - 1])) * plot_w;
        const double need = 0.5 * (raster::text_width(t.labels[i], m.text) +
                                   raster::text_width(t.labels[i - 1], m.text)) +
                            3 * m.gap;
        if (dist < need) return false;
      }
      return true;
    });
    if (L.xt.major.empty()) break;
    const double last_px = L.area.left + L.x.unit(L.xt.major.back()) * plot_w;
    if (!std::isfinite(last_px)) break;
    const int overhang = static_cast<int>(
        std::ceil(last_px + 0.5 * raster::text_width(L.xt.labels.back(), m.text) - L.area.right));
    const int needed = std::max(m.pad + 4 * m.text, m.pad + overhang);
    if (needed <= right_margin) break;
    right_margin = std::min(needed, w / 4);
  }
  return L;
}

}  // namespace dem::plot::detail
