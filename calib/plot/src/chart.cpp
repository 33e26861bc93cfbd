// SPDX-License-Identifier: MIT
#include "dem/plot/chart.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "dem/error.hpp"
#include "draw.hpp"
#include "layout.hpp"
#include "raster.hpp"

namespace dem::plot {

Rgb palette_colour(std::size_t index) noexcept {
  constexpr Rgb kOkabeIto[] = {0x0072B2, 0xD55E00, 0x009E73, 0xE69F00,
                               0xCC79A7, 0x56B4E9, 0x000000, 0xF0E442};
  return kOkabeIto[index % std::size(kOkabeIto)];
}

namespace {

[[noreturn]] void fail(const Chart& c, const std::string& what) {
  throw InputError("chart '" + c.title + "': " + what);
}

void validate_axis(const Chart& c, const Axis& a, const char* name) {
  const std::string n(name);
  if (a.min && !std::isfinite(*a.min)) fail(c, n + ".min is not finite");
  if (a.max && !std::isfinite(*a.max)) fail(c, n + ".max is not finite");
  for (const auto& [end, value] : {std::pair{".min", a.min}, std::pair{".max", a.max}}) {
    if (value && std::abs(*value) > detail::kMaxMagnitude) {
      fail(c, n + end + " = " + std::to_string(*value) + " outside [-1e300, 1e300]");
    }
  }
  if (a.min && a.max && !(*a.min < *a.max)) {
    fail(c, n + ".min = " + std::to_string(*a.min) + " must be < " + n +
                ".max = " + std::to_string(*a.max));
  }
  if (a.log_scale && a.integer) fail(c, n + " cannot be both logarithmic and integer");
  if (a.log_scale && ((a.min && *a.min <= 0.0) || (a.max && *a.max <= 0.0))) {
    fail(c, n + " is a log axis and needs positive min/max");
  }
}

void validate(const Chart& c) {
  if (c.width_px < kMinSidePx || c.width_px > kMaxSidePx || c.height_px < kMinSidePx ||
      c.height_px > kMaxSidePx) {
    fail(c, "size " + std::to_string(c.width_px) + "x" + std::to_string(c.height_px) +
                " px outside [" + std::to_string(kMinSidePx) + ", " + std::to_string(kMaxSidePx) +
                "]");
  }
  validate_axis(c, c.x, "x");
  validate_axis(c, c.y, "y");
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const Series& s = c.series[i];
    const std::string n = "series[" + std::to_string(i) + "] '" + s.label + "'";
    if (s.x.size() != s.y.size()) {
      fail(c, n + " has " + std::to_string(s.x.size()) + " x values and " +
                  std::to_string(s.y.size()) + " y values");
    }
    if (!s.y_err.empty() && s.y_err.size() != s.y.size()) {
      fail(c, n + " has " + std::to_string(s.y_err.size()) + " y_err values for " +
                  std::to_string(s.y.size()) + " points");
    }
    for (const double e : s.y_err) {
      if (e < 0.0) fail(c, n + " has a negative y_err " + std::to_string(e));
    }
    if (s.colour && *s.colour > 0xFFFFFFu) fail(c, n + " colour is not 0xRRGGBB");
  }
  for (const ReferenceLine& r : c.reference_lines) {
    if (!std::isfinite(r.value)) fail(c, "reference line '" + r.label + "' is not finite");
  }
  if (c.bars.empty()) {
    if (c.bar_baseline) fail(c, "bar_baseline is set but there are no bars");
    return;
  }
  if (!c.series.empty()) fail(c, "a chart holds either bars or series, not both");
  if (c.x.log_scale) fail(c, "a bar chart's value axis (x) cannot be logarithmic");
  if (c.y.log_scale || c.y.min || c.y.max || !c.y.label.empty()) {
    fail(c, "the y axis of a bar chart holds the bar labels and must be left unset");
  }
  if (c.bar_baseline && !std::isfinite(*c.bar_baseline)) fail(c, "bar_baseline is not finite");
  for (const Bar& b : c.bars) {
    if (!std::isfinite(b.low) || !std::isfinite(b.high)) {
      fail(c, "bar '" + b.label + "' has a non-finite end");
    }
  }
}

}  // namespace

PixelRect plot_area(const Chart& chart) {
  validate(chart);
  return detail::compute_layout(chart).area;
}

Image render(const Chart& chart) {
  using namespace detail;
  validate(chart);
  const Layout L = compute_layout(chart);
  raster::Canvas cv(chart.width_px, chart.height_px, kBackground);
  draw_grid(cv, L);
  cv.set_clip(L.area);
  draw_reference_lines(cv, chart, L);
  cv.clear_clip();
  if (L.bar_chart) {
    draw_bars(cv, chart, L);
  } else {
    cv.set_clip(L.area);
    draw_series(cv, chart, L);
    cv.clear_clip();
  }
  draw_frame_and_ticks(cv, L);
  std::vector<raster::Point> obstacles = data_samples(chart, L);
  draw_reference_labels(cv, chart, L, obstacles);
  draw_legend(cv, chart, L, obstacles);
  draw_titles(cv, chart, L);
  return std::move(cv).release();
}

void write_png(const Chart& chart, const std::filesystem::path& path) {
  write_png(render(chart), path);
}

}  // namespace dem::plot
