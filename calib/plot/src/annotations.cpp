// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "draw.hpp"

namespace dem::plot::detail {
namespace {

using raster::Canvas;
using raster::Point;

/// A box in pixels, top-left corner plus size.
struct Box {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
};

std::size_t count_inside(const std::vector<Point>& samples, const Box& b, double margin) {
  return static_cast<std::size_t>(std::count_if(samples.begin(), samples.end(), [&](Point p) {
    return p.x >= b.x - margin && p.x <= b.x + b.width + margin && p.y >= b.y - margin &&
           p.y <= b.y + b.height + margin;
  }));
}

/// The first of the candidate boxes that covers the fewest samples.
Box least_covering(const std::vector<Box>& candidates, const std::vector<Point>& samples,
                   double margin) {
  std::size_t best = 0, best_count = std::numeric_limits<std::size_t>::max();
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::size_t n = count_inside(samples, candidates[k], margin);
    if (n < best_count) {
      best = k;
      best_count = n;
    }
  }
  return candidates[best];
}

/// Marks a placed box as an obstacle for later placements.
void add_obstacle(std::vector<Point>& samples, const Box& b) {
  for (double y = b.y; y <= b.y + b.height; y += 4.0) {
    for (double x = b.x; x <= b.x + b.width; x += 4.0) samples.push_back({x, y});
  }
}

/// One legend row: a series (line/marker sample) or a bar colour of a tornado chart.
struct LegendEntry {
  std::string label;
  std::size_t series = 0;  ///< index into Chart::series when !bar
  bool bar = false;
  Rgb bar_colour = 0;
};

/// Legend box size and entry geometry.
struct Legend {
  std::vector<LegendEntry> entries;
  int width = 0, height = 0, row = 0, sample = 0;
};

Legend measure_legend(const Chart& c, const Metrics& m) {
  Legend g;
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    if (!c.series[i].label.empty()) g.entries.push_back({c.series[i].label, i, false, 0});
  }
  if (c.bar_baseline) {
    if (!c.bar_low_label.empty()) g.entries.push_back({c.bar_low_label, 0, true, palette_colour(1)});
    if (!c.bar_high_label.empty()) g.entries.push_back({c.bar_high_label, 0, true, palette_colour(0)});
  }
  int widest = 0;
  for (const LegendEntry& e : g.entries) widest = std::max(widest, raster::text_width(e.label, m.text));
  g.row = m.text_h() + 2 * m.text;
  g.sample = 18 * m.text;
  g.width = 2 * m.gap + g.sample + 2 * m.gap + widest + 2 * m.gap;
  g.height = 2 * m.gap + static_cast<int>(g.entries.size()) * g.row;
  return g;
}

/// The corner of the plot area whose legend box hides the fewest data pixels and labels.
Box place_legend(const Layout& L, const Legend& g, const std::vector<Point>& obstacles) {
  const PixelRect& a = L.area;
  const double inset = 2.0 * L.m.gap;
  const double w = g.width, h = g.height;
  const std::vector<Box> corners = {
      {a.right - inset - w, a.top + inset, w, h},
      {a.left + inset, a.top + inset, w, h},
      {a.right - inset - w, a.bottom - inset - h, w, h},
      {a.left + inset, a.bottom - inset - h, w, h},
  };
  return least_covering(corners, obstacles, 2.0 * L.m.gap);
}

}  // namespace

void draw_frame_and_ticks(Canvas& cv, const Layout& L) {
  const PixelRect& a = L.area;
  const Metrics& m = L.m;
  const int f = m.frame;
  cv.fill_rect(a.left - f + 1, a.top - f + 1, a.right + f - 1, a.top, kFrame);
  cv.fill_rect(a.left - f + 1, a.bottom, a.right + f - 1, a.bottom + f - 1, kFrame);
  cv.fill_rect(a.left - f + 1, a.top, a.left, a.bottom, kFrame);
  cv.fill_rect(a.right, a.top, a.right + f - 1, a.bottom, kFrame);
  const int label_top = a.bottom + f + m.tick + m.gap;
  for (std::size_t i = 0; i < L.xt.major.size(); ++i) {
    const int col = static_cast<int>(std::lround(L.px(L.xt.major[i])));
    cv.fill_rect(col, a.bottom + f, col + f - 1, a.bottom + f + m.tick - 1, kFrame);
    const int w = raster::text_width(L.xt.labels[i], m.text);
    const int x = std::clamp(col - w / 2, 0, cv.width() - 1 - w);
    cv.draw_text(x, label_top, L.xt.labels[i], m.text, kInk);
  }
  for (std::size_t i = 0; i < L.yt.major.size(); ++i) {
    const int row = static_cast<int>(std::lround(L.py(L.yt.major[i])));
    cv.fill_rect(a.left - f - m.tick + 1, row, a.left - f, row + f - 1, kFrame);
    const int w = raster::text_width(L.yt.labels[i], m.text);
    const int y = std::clamp(row - m.cap_h() / 2, 0, cv.height() - 1 - m.cap_h());
    cv.draw_text(a.left - f - m.tick - m.gap - w, y, L.yt.labels[i], m.text, kInk);
  }
}

std::vector<Point> data_samples(const Chart& c, const Layout& L) {
  std::vector<Point> samples;
  for (const Series& s : c.series) {
    for (const auto& run : pixel_runs(s, L)) {
      for (std::size_t k = 0; k < run.size(); ++k) {
        samples.push_back(run[k]);
        if (k == 0 || s.style == Series::Style::Markers) continue;
        const Point p = run[k - 1], q = run[k];
        const int steps = std::min(200, static_cast<int>(std::hypot(q.x - p.x, q.y - p.y) / 6.0));
        for (int j = 1; j < steps; ++j) {
          const double t = static_cast<double>(j) / steps;
          samples.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
        }
      }
    }
  }
  if (!c.bars.empty()) {
    const std::vector<BarRows> rows = bar_rows(c, L);
    for (std::size_t i = 0; i < c.bars.size(); ++i) {
      double lo = std::min(c.bars[i].low, c.bars[i].high);
      double hi = std::max(c.bars[i].low, c.bars[i].high);
      if (c.bar_baseline) {  // tornado bars start at the baseline
        lo = std::min(lo, *c.bar_baseline);
        hi = std::max(hi, *c.bar_baseline);
      }
      const double x0 = L.px(lo), x1 = L.px(hi);
      for (int y = rows[i].top; y <= rows[i].bottom; y += 4) {
        for (double x = x0; x <= x1; x += 4.0) samples.push_back({x, static_cast<double>(y)});
      }
    }
  }
  return samples;
}

void draw_reference_labels(Canvas& cv, const Chart& c, const Layout& L,
                           std::vector<Point>& obstacles) {
  const Metrics& m = L.m;
  const PixelRect& a = L.area;
  const double w_box_pad = m.text;
  for (const ReferenceLine& r : c.reference_lines) {
    if (r.label.empty()) continue;
    const double w = raster::text_width(r.label, m.text) + 2 * w_box_pad;
    const double h = m.cap_h() + 2 * w_box_pad;
    std::vector<Box> candidates;
    if (L.bar_chart) {
      const double x = L.px(r.value);
      if (std::isnan(x) || x < a.left || x > a.right) continue;
      // In the gaps between bars: above the first, between neighbours, below the last.
      const std::vector<BarRows> rows = bar_rows(c, L);
      std::vector<double> gap_centres{0.5 * (a.top + rows.front().top)};
      for (std::size_t i = 1; i < rows.size(); ++i) {
        gap_centres.push_back(0.5 * (rows[i - 1].bottom + rows[i].top));
      }
      gap_centres.push_back(0.5 * (rows.back().bottom + a.bottom));
      for (const double yc : gap_centres) {
        const double y = std::clamp(yc - 0.5 * h, a.top + 1.0, a.bottom - 1.0 - h);
        if (x + 2 * m.gap + w <= a.right) candidates.push_back({x + 2 * m.gap, y, w, h});
        if (x - 2 * m.gap - w >= a.left) candidates.push_back({x - 2 * m.gap - w, y, w, h});
      }
    } else {
      const double y = L.py(r.value);
      if (std::isnan(y) || y < a.top || y > a.bottom) continue;
      for (const double ty : {y - m.gap - h, y + m.gap}) {
        if (ty < a.top + 1 || ty + h > a.bottom - 1) continue;
        candidates.push_back({a.right - 2 * m.gap - w, ty, w, h});
        candidates.push_back({static_cast<double>(a.left + 2 * m.gap), ty, w, h});
      }
    }
    if (candidates.empty()) continue;
    const Box b = least_covering(candidates, obstacles, 0.0);
    const int x0 = static_cast<int>(std::lround(b.x)), y0 = static_cast<int>(std::lround(b.y));
    cv.fill_rect(x0, y0, x0 + static_cast<int>(b.width) - 1, y0 + static_cast<int>(b.height) - 1,
                 kBackground, 0.85);
    cv.draw_text(x0 + m.text, y0 + m.text, r.label, m.text, kReference);
    add_obstacle(obstacles, b);
  }
}

void draw_legend(Canvas& cv, const Chart& c, const Layout& L, const std::vector<Point>& obstacles) {
  const Metrics& m = L.m;
  const Legend g = measure_legend(c, m);
  if (g.entries.empty()) return;
  const Box o = place_legend(L, g, obstacles);
  const int x0 = static_cast<int>(o.x), y0 = static_cast<int>(o.y);
  cv.fill_rect(x0, y0, x0 + g.width - 1, y0 + g.height - 1, kBackground, 0.9);
  cv.fill_rect(x0, y0, x0 + g.width - 1, y0, kLegendBorder);
  cv.fill_rect(x0, y0 + g.height - 1, x0 + g.width - 1, y0 + g.height - 1, kLegendBorder);
  cv.fill_rect(x0, y0, x0, y0 + g.height - 1, kLegendBorder);
  cv.fill_rect(x0 + g.width - 1, y0, x0 + g.width - 1, y0 + g.height - 1, kLegendBorder);
  for (std::size_t e = 0; e < g.entries.size(); ++e) {
    const LegendEntry& entry = g.entries[e];
    const int row_top = y0 + m.gap + static_cast<int>(e) * g.row;
    const double yc = row_top + 0.5 * g.row;
    const double sx0 = x0 + 2 * m.gap, sx1 = sx0 + g.sample;
    if (entry.bar) {
      cv.fill_rect(static_cast<int>(sx0), static_cast<int>(yc) - 2 * m.text, static_cast<int>(sx1),
                   static_cast<int>(yc) + 2 * m.text, entry.bar_colour);
    } else {
      const std::size_t i = entry.series;
      const Series& s = c.series[i];
      const Rgb colour = series_colour(c, i);
      if (s.style != Series::Style::Markers) {
        const Point line[2] = {{sx0, yc}, {sx1, yc}};
        cv.stroke(line, m.line, colour, series_dash(s, m));
      }
      if (s.style != Series::Style::Line) {
        draw_haloed_marker(cv, i, {0.5 * (sx0 + sx1), yc}, m.marker, 0.6 * m.text, colour);
      }
    }
    cv.draw_text(static_cast<int>(sx1) + 2 * m.gap,
                 static_cast<int>(std::lround(yc)) - m.cap_h() / 2, entry.label, m.text, kInk);
  }
}

void draw_titles(Canvas& cv, const Chart& c, const Layout& L) {
  const Metrics& m = L.m;
  const PixelRect& a = L.area;
  if (!c.title.empty()) {
    const int w = raster::text_width(c.title, m.title);
    int x = (a.left + a.right) / 2 - w / 2;
    if (x + w > cv.width() - m.pad) x = (cv.width() - w) / 2;
    cv.draw_text(std::max(x, 0), m.pad, c.title, m.title, kInk);
  }
  if (!c.x.label.empty()) {
    const int w = raster::text_width(c.x.label, m.text);
    const int x = std::clamp((a.left + a.right) / 2 - w / 2, 0, std::max(0, cv.width() - w));
    cv.draw_text(x, cv.height() - m.pad - m.text_h(), c.x.label, m.text, kInk);
  }
  if (!c.y.label.empty() && !L.bar_chart) {
    const int w = raster::text_width(c.y.label, m.text);
    const int y =
        std::clamp((a.top + a.bottom) / 2 + w / 2, std::min(w, cv.height() - 1), cv.height() - 1);
    cv.draw_text(m.pad, y, c.y.label, m.text, kInk, raster::TextDirection::Up);
  }
}

}  // namespace dem::plot::detail
