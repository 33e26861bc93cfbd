// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>

#include "draw.hpp"

namespace dem::plot::detail {
namespace {

using raster::Canvas;
using raster::Point;

void draw_marker(Canvas& cv, std::size_t shape, Point c, double r, Rgb colour) {
  std::vector<Point> poly;
  switch (shape % 5) {
    case 0:
      cv.fill_disc(c, r, colour);
      return;
    case 1: {
      const double a = 0.9 * r;
      poly = {{c.x - a, c.y - a}, {c.x + a, c.y - a}, {c.x + a, c.y + a}, {c.x - a, c.y + a}};
      break;
    }
    case 2:
      poly = {
          {c.x, c.y - 1.25 * r}, {c.x + 1.1 * r, c.y + 0.7 * r}, {c.x - 1.1 * r, c.y + 0.7 * r}};
      break;
    case 3:
      poly = {
          {c.x, c.y - 1.3 * r}, {c.x + 1.1 * r, c.y}, {c.x, c.y + 1.3 * r}, {c.x - 1.1 * r, c.y}};
      break;
    default:
      poly = {
          {c.x, c.y + 1.25 * r}, {c.x + 1.1 * r, c.y - 0.7 * r}, {c.x - 1.1 * r, c.y - 0.7 * r}};
      break;
  }
  cv.fill_convex(poly, colour);
}

}  // namespace

double crisp(double p, int width) { return std::round(p) + (width % 2 == 0 ? 0.5 : 0.0); }

void draw_haloed_marker(Canvas& cv, std::size_t shape, Point c, double r, double halo, Rgb colour) {
  draw_marker(cv, shape, c, r + halo, kBackground);
  draw_marker(cv, shape, c, r, colour);
}

Rgb series_colour(const Chart& c, std::size_t i) {
  return c.series[i].colour.value_or(palette_colour(i));
}

raster::Dash series_dash(const Series& s, const Metrics& m) {
  if (!s.dashed) return {};
  return {6.0 * m.text, 4.0 * m.text};
}

std::vector<std::vector<Point>> pixel_runs(const Series& s, const Layout& L) {
  std::vector<std::vector<Point>> runs(1);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const double x = L.px(s.x[i]), y = L.py(s.y[i]);
    if (std::isnan(x) || std::isnan(y)) {
      if (!runs.back().empty()) runs.emplace_back();
      continue;
    }
    runs.back().push_back({x, y});
  }
  if (runs.back().empty()) runs.pop_back();
  return runs;
}

void draw_grid(Canvas& cv, const Layout& L) {
  const PixelRect& a = L.area;
  for (const double v : L.xt.minor) {
    const int col = static_cast<int>(std::lround(L.px(v)));
    cv.fill_rect(col, a.top + 1, col, a.bottom - 1, kMinorGrid);
  }
  for (const double v : L.yt.minor) {
    const int row = static_cast<int>(std::lround(L.py(v)));
    cv.fill_rect(a.left + 1, row, a.right - 1, row, kMinorGrid);
  }
  for (const double v : L.xt.major) {
    const int col = static_cast<int>(std::lround(L.px(v)));
    cv.fill_rect(col, a.top + 1, col, a.bottom - 1, kGrid);
  }
  for (const double v : L.yt.major) {
    const int row = static_cast<int>(std::lround(L.py(v)));
    cv.fill_rect(a.left + 1, row, a.right - 1, row, kGrid);
  }
}

void draw_reference_lines(Canvas& cv, const Chart& c, const Layout& L) {
  const Metrics& m = L.m;
  const PixelRect& a = L.area;
  const raster::Dash dash{5.0 * m.text, 3.0 * m.text};
  const int width = std::max(1, m.text / 2 + (m.text > 2 ? 1 : 0));
  for (const ReferenceLine& r : c.reference_lines) {
    if (L.bar_chart) {
      const double x = L.px(r.value);
      if (std::isnan(x) || x < a.left || x > a.right) continue;
      const Point line[2] = {{crisp(x, width), double(a.top)}, {crisp(x, width), double(a.bottom)}};
      cv.stroke(line, width, kReference, dash);
    } else {
      const double y = L.py(r.value);
      if (std::isnan(y) || y < a.top || y > a.bottom) continue;
      const Point line[2] = {{double(a.left), crisp(y, width)}, {double(a.right), crisp(y, width)}};
      cv.stroke(line, width, kReference, dash);
    }
  }
}

void draw_series(Canvas& cv, const Chart& c, const Layout& L) {
  const Metrics& m = L.m;
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const Series& s = c.series[i];
    const Rgb colour = series_colour(c, i);
    if (s.style != Series::Style::Markers) {
      for (const auto& run : pixel_runs(s, L)) cv.stroke(run, m.line, colour, series_dash(s, m));
    }
    if (!s.y_err.empty()) {
      const double cap = 2.5 * m.text;
      const double w = std::max(1.0, 0.6 * m.text);
      for (std::size_t k = 0; k < s.y.size(); ++k) {
        const double x = L.px(s.x[k]), y = L.py(s.y[k]);
        if (std::isnan(x) || std::isnan(y) || !std::isfinite(s.y_err[k]) || s.y_err[k] == 0.0) {
          continue;
        }
        double y_lo = L.py(s.y[k] - s.y_err[k]);
        const double y_hi = L.py(s.y[k] + s.y_err[k]);
        if (std::isnan(y_lo)) y_lo = L.area.bottom + 10.0;  // below zero on a log axis
        const Point bar[2] = {{x, y_lo}, {x, y_hi}};
        const Point cap_lo[2] = {{x - cap, y_lo}, {x + cap, y_lo}};
        const Point cap_hi[2] = {{x - cap, y_hi}, {x + cap, y_hi}};
        cv.stroke(bar, w, colour);
        cv.stroke(cap_lo, w, colour);
        cv.stroke(cap_hi, w, colour);
      }
    }
    if (s.style != Series::Style::Line) {
      for (const auto& run : pixel_runs(s, L)) {
        for (const Point& p : run) draw_haloed_marker(cv, i, p, m.marker, 0.6 * m.text, colour);
      }
    }
  }
}

std::vector<BarRows> bar_rows(const Chart& c, const Layout& L) {
  const PixelRect& a = L.area;
  const double slot = static_cast<double>(a.bottom - a.top) / static_cast<double>(c.bars.size());
  const double thickness = std::clamp(0.62 * slot, 1.0, 40.0 * L.m.text);
  std::vector<BarRows> rows;
  for (std::size_t i = 0; i < c.bars.size(); ++i) {
    const double centre = a.top + (static_cast<double>(i) + 0.5) * slot;
    const int top = static_cast<int>(std::lround(centre - 0.5 * thickness));
    rows.push_back({top, std::max(top, static_cast<int>(std::lround(centre + 0.5 * thickness)) - 1),
                    static_cast<int>(std::lround(centre))});
  }
  return rows;
}

void draw_bars(Canvas& cv, const Chart& c, const Layout& L) {
  const Metrics& m = L.m;
  const PixelRect& a = L.area;
  const Rgb above = palette_colour(0), below = palette_colour(1);
  auto span = [&](double from, double to, const BarRows& r, Rgb colour) {
    const int x0 = static_cast<int>(std::lround(L.px(from)));
    const int x1 = static_cast<int>(std::lround(L.px(to)));
    cv.fill_rect(std::min(x0, x1), r.top, std::max(x0, x1), r.bottom, colour);
  };
  const std::vector<BarRows> rows = bar_rows(c, L);
  for (std::size_t i = 0; i < c.bars.size(); ++i) {
    const Bar& b = c.bars[i];
    const double lo = std::min(b.low, b.high), hi = std::max(b.low, b.high);
    cv.set_clip({a.left + 1, a.top + 1, a.right - 1, a.bottom - 1});
    if (c.bar_baseline) {
      const double base = *c.bar_baseline;
      // Longer segment first: when both ends lie on one side, the shorter stays visible on top.
      if (std::abs(b.low - base) >= std::abs(b.high - base)) {
        span(base, b.low, rows[i], below);
        span(base, b.high, rows[i], above);
      } else {
        span(base, b.high, rows[i], above);
        span(base, b.low, rows[i], below);
      }
    } else {
      span(lo, hi, rows[i], above);
    }
    cv.clear_clip();
    const int w = raster::text_width(b.label, m.text);
    cv.draw_text(a.left - m.frame - 2 * m.gap - w, rows[i].centre - m.cap_h() / 2, b.label, m.text,
                 kInk);
  }
  if (c.bar_baseline) {
    const int col = static_cast<int>(std::lround(L.px(*c.bar_baseline)));
    if (col > a.left && col < a.right) {
      cv.fill_rect(col, a.top + 1, col + m.frame - 1, a.bottom - 1, kInk);
    }
  }
}

}  // namespace dem::plot::detail
