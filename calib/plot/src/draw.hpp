// SPDX-License-Identifier: MIT
#pragma once
/// The drawing steps of a chart, in the order render() calls them. marks.cpp draws the data
/// (grid, reference lines, series, bars); annotations.cpp draws what explains it (frame, ticks,
/// labels, legend, title), placing movable boxes where they hide the least data.
#include <cstddef>
#include <vector>

#include "layout.hpp"
#include "raster.hpp"

namespace dem::plot::detail {

inline constexpr Rgb kBackground = 0xFFFFFF;
inline constexpr Rgb kInk = 0x222222;
inline constexpr Rgb kFrame = 0x555555;
inline constexpr Rgb kGrid = 0xE2E2E2;
inline constexpr Rgb kMinorGrid = 0xF2F2F2;
inline constexpr Rgb kReference = 0x6B6B6B;
inline constexpr Rgb kLegendBorder = 0xBBBBBB;

// marks.cpp
/// Pixel centre for a crisp horizontal or vertical line of integer width through p.
[[nodiscard]] double crisp(double p, int width);
[[nodiscard]] Rgb series_colour(const Chart& c, std::size_t index);
[[nodiscard]] raster::Dash series_dash(const Series& s, const Metrics& m);
/// Runs of consecutive placeable points of a series, in pixels (a run ends at a skipped point).
[[nodiscard]] std::vector<std::vector<raster::Point>> pixel_runs(const Series& s, const Layout& L);
/// Marker of shape index `shape` (circle, square, triangle, diamond, inverted triangle, ...)
/// with a white halo so that overlapping markers and lines stay distinguishable.
void draw_haloed_marker(raster::Canvas& cv, std::size_t shape, raster::Point centre, double radius,
                        double halo, Rgb colour);
void draw_grid(raster::Canvas& cv, const Layout& L);
void draw_reference_lines(raster::Canvas& cv, const Chart& c, const Layout& L);
void draw_series(raster::Canvas& cv, const Chart& c, const Layout& L);
/// Pixel rows of one bar of a bar chart (inclusive), and its centre row.
struct BarRows {
  int top = 0, bottom = 0, centre = 0;
};
[[nodiscard]] std::vector<BarRows> bar_rows(const Chart& c, const Layout& L);
void draw_bars(raster::Canvas& cv, const Chart& c, const Layout& L);

// annotations.cpp
void draw_frame_and_ticks(raster::Canvas& cv, const Layout& L);
/// Pixels that labels and the legend should not cover: data points, points along lines, bars.
[[nodiscard]] std::vector<raster::Point> data_samples(const Chart& c, const Layout& L);
/// Labels of reference lines, at whichever end hides the least; adds them to `obstacles`.
void draw_reference_labels(raster::Canvas& cv, const Chart& c, const Layout& L,
                           std::vector<raster::Point>& obstacles);
void draw_legend(raster::Canvas& cv, const Chart& c, const Layout& L,
                 const std::vector<raster::Point>& obstacles);
void draw_titles(raster::Canvas& cv, const Chart& c, const Layout& L);

}  // namespace dem::plot::detail
