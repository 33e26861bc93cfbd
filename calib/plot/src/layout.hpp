// SPDX-License-Identifier: MIT
#pragma once
/// Chart layout: text and stroke sizes, axis ranges (automatic with a margin, or fixed), tick
/// choice (dense as the labels allow) and the plot frame in pixels. Internal to dem::plot.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dem/plot/chart.hpp"
#include "raster.hpp"

namespace dem::plot::detail {

/// Largest |value| an axis may span, so that spans and paddings stay finite doubles.
inline constexpr double kMaxMagnitude = 1e300;

/// A resolved axis: its range in data units and the map to [0, 1] along it.
struct Scale {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  /// 0 at lo, 1 at hi; NaN for a value that cannot be placed (non-finite, <= 0 on a log axis).
  [[nodiscard]] double unit(double v) const {
    if (!std::isfinite(v)) return std::numeric_limits<double>::quiet_NaN();
    if (!log) return (v - lo) / (hi - lo);
    if (!(v > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
  }
};

/// Ticks of one axis, in data units.
struct AxisTicks {
  std::vector<double> major;
  std::vector<std::string> labels;  ///< one per major tick
  std::vector<double> minor;        ///< unlabelled (log axes: 2..9 x 10^k)
};

/// Sizes derived from the chart size: text scale, paddings, stroke widths.
struct Metrics {
  int text = 1;         ///< text size of labels: cap height 7 * text px (raster.hpp)
  int title = 2;        ///< scale for the title
  int pad = 5;          ///< outer padding
  int gap = 3;          ///< between related elements
  int tick = 4;         ///< tick length
  int frame = 1;        ///< frame line width
  double line = 1.5;    ///< series line width
  double marker = 3.0;  ///< marker radius
  explicit Metrics(const Chart& c);
  [[nodiscard]] int text_h() const { return raster::text_height(text); }
  [[nodiscard]] int cap_h() const { return 7 * text; }
};

/// Everything the drawing steps need to place data: sizes, the frame, axis maps and ticks.
struct Layout {
  Metrics m;
  bool bar_chart = false;
  PixelRect area;
  Scale x, y;        ///< y is unused in a bar chart (rows are bar slots)
  AxisTicks xt, yt;  ///< yt is empty in a bar chart
  explicit Layout(const Chart& c) : m(c) {}
  /// Data to pixel coordinates; NaN where Scale::unit is, clamped far outside so that the
  /// raster's clipping sees finite numbers.
  [[nodiscard]] double px(double v) const {
    const double u = x.unit(v);
    return std::clamp(area.left + u * (area.right - area.left), -1e7, 1e7);
  }
  [[nodiscard]] double py(double v) const {
    const double u = y.unit(v);
    return std::clamp(area.bottom - u * (area.bottom - area.top), -1e7, 1e7);
  }
};

/// Layout of a chart that passed validation.
[[nodiscard]] Layout compute_layout(const Chart& c);

}  // namespace dem::plot::detail
