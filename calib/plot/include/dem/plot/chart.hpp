// SPDX-License-Identifier: MIT
#pragma once
/// PNG charts for reports, drawn with cairo (docs/visualisation.md):
///   * x-y charts: lines and/or markers, optional symmetric error bars, optional log axes,
///     reference lines (targets, tolerance bands) and a legend;
///   * horizontal bar charts (tornado charts) when Chart::bars is non-empty.
/// Pixel coordinates: (0, 0) is the top-left pixel, x to the right, y downwards. Rendering is
/// deterministic (same Chart, same bytes) and uses no global state.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dem::plot {

/// A colour as 0xRRGGBB.
using Rgb = std::uint32_t;

/// The default series colours, Okabe & Ito (2008) "Color Universal Design", safe for the common
/// colour-vision deficiencies: blue, vermillion, bluish green, orange, reddish purple, sky blue,
/// black, yellow. Cycles past the end.
[[nodiscard]] Rgb palette_colour(std::size_t index) noexcept;

/// One data series of an x-y chart.
struct Series {
  enum class Style { Line, Markers, LineMarkers };
  std::string label;          ///< legend text (UTF-8); empty keeps the series out of the legend
  std::vector<double> x, y;   ///< same length; a point with a NaN/inf coordinate (or <= 0 on a
                              ///< log axis) is skipped, and a line is broken there
  std::vector<double> y_err;  ///< empty, or one half-width per point: bar from y - e to y + e
  Style style = Style::Line;
  std::optional<Rgb> colour;  ///< unset: palette_colour(index of the series in Chart::series)
  bool dashed = false;
};

/// One bar of a horizontal bar chart. Without a baseline it spans [min(low, high),
/// max(low, high)] on the value axis. With Chart::bar_baseline set (a tornado chart) it is two
/// segments from the baseline: to `low` in palette colour 1 and to `high` in palette colour 0
/// (the longer one drawn first, so both stay visible when they point the same way).
struct Bar {
  std::string label;  ///< category text drawn left of the bar
  double low = 0.0;
  double high = 0.0;
};

/// A reference line: horizontal at y = value in an x-y chart, vertical at x = value (the value
/// axis) in a bar chart. Drawn dashed, with its label (if any) next to it.
struct ReferenceLine {
  double value = 0.0;
  std::string label;
};

/// An axis. min/max fix the range; unset ends follow the data with a small margin.
struct Axis {
  std::string label;
  bool log_scale = false;  ///< decade ticks; needs positive limits
  std::optional<double> min, max;
  bool integer = false;  ///< whole-number ticks only (counts, evaluation numbers); linear axes
};

/// A whole chart. With bars, it is a horizontal bar chart: bars are drawn top to bottom in the
/// given order (sort by span for a classic tornado), x is the value axis, y and series must be
/// unused. With bar_baseline set, each bar is drawn from the baseline to its two ends (Bar), the
/// baseline is drawn, and bar_low_label / bar_high_label (when not empty) name the two colours in
/// a legend; unset, bars are one colour.
struct Chart {
  std::string title;
  Axis x, y;
  std::vector<Series> series;
  std::vector<Bar> bars;
  std::optional<double> bar_baseline;
  std::string bar_low_label;   ///< legend text of palette colour 1 (Bar::low) in a tornado chart
  std::string bar_high_label;  ///< legend text of palette colour 0 (Bar::high) in a tornado chart
  std::vector<ReferenceLine> reference_lines;
  int width_px = 900;   ///< in [kMinSidePx, kMaxSidePx]
  int height_px = 600;  ///< in [kMinSidePx, kMaxSidePx]
};

inline constexpr int kMinSidePx = 160;
inline constexpr int kMaxSidePx = 8000;

/// Inclusive pixel bounds of the plot frame. Data maps linearly (or log-linearly) from axis min
/// to pixel column `left` and axis max to `right`; y from min to `bottom` and max to `top`, with
/// pixel centres at integer coordinates.
struct PixelRect {
  int left = 0, top = 0, right = 0, bottom = 0;
};

/// An 8-bit RGB raster, rows top to bottom, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Where render() puts the plot frame for this chart. InputError as for render().
[[nodiscard]] PixelRect plot_area(const Chart& chart);

/// Draws the chart. InputError, naming the field, on inconsistent input: size out of range;
/// x/y/y_err lengths that differ; a negative y_err; a colour above 0xFFFFFF; an axis min/max that
/// is non-finite, beyond ±1e300, not min < max, or non-positive on a log axis; a non-finite
/// reference line; bars mixed with series; a log value axis or any y setting in a bar chart;
/// non-finite bar ends or baseline; a baseline without bars. Empty or constant data still
/// renders (axes widened around the value, or 0..1); NaN/inf points are skipped.
[[nodiscard]] Image render(const Chart& chart);

/// Renders and writes a PNG. The image goes to a temporary sibling of `path` first and is renamed
/// over it, so no partial file is ever left at `path`. InputError when the file cannot be written
/// (missing or read-only folder, path is a folder, disk full); nothing is left behind then.
void write_png(const Chart& chart, const std::filesystem::path& path);

/// Writes an image as PNG with the same temporary-then-rename guarantee and errors.
void write_png(const Image& image, const std::filesystem::path& path);

}  // namespace dem::plot
