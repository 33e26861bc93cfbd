// SPDX-License-Identifier: MIT
#include "raster.hpp"

#include <algorithm>
#include <cmath>

#include "font.hpp"

namespace dem::plot::raster {
namespace {

double distance_to_segment(double px, double py, Point a, Point b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (a.x + t * dx), py - (a.y + t * dy));
}

/// Liang-Barsky: clips segment a-b to [x0, x1] x [y0, y1]; false when it lies outside.
bool clip_segment(Point& a, Point& b, double x0, double y0, double x1, double y1) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, r);
    } else {
      t1 = std::min(t1, r);
    }
    if (t0 > t1) return false;
  }
  const Point a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

/// Splits a polyline into the "on" pieces of a dash pattern, carrying the phase across vertices.
std::vector<std::vector<Point>> dash_pieces(std::span<const Point> path, Dash dash) {
  std::vector<std::vector<Point>> pieces;
  if (dash.on_px <= 0.0) {
    pieces.emplace_back(path.begin(), path.end());
    return pieces;
  }
  const double off = std::max(dash.off_px, 0.0);
  bool on = true;
  double left = dash.on_px;  // length left in the current on/off run
  pieces.push_back({path.front()});
  for (std::size_t i = 1; i < path.size(); ++i) {
    Point a = path[i - 1];
    const Point b = path[i];
    double seg = std::hypot(b.x - a.x, b.y - a.y);
    while (seg > left) {
      const double t = left / seg;
      const Point cut{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
      if (on) {
        pieces.back().push_back(cut);
      } else {
        pieces.push_back({cut});
      }
      seg -= left;
      a = cut;
      on = !on;
      left = on ? dash.on_px : off;
      if (left <= 0.0) {  // zero gap: stay on
        on = true;
        left = dash.on_px;
      }
    }
    left -= seg;
    if (on) pieces.back().push_back(b);
  }
  std::erase_if(pieces, [](const std::vector<Point>& p) { return p.size() < 2; });
  return pieces;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width),
      height_(height),
      clip_{0, 0, width - 1, height - 1},
      rgb_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3),
      mask_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f) {
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = static_cast<std::uint8_t>(background >> 16);
    rgb_[i + 1] = static_cast<std::uint8_t>(background >> 8);
    rgb_[i + 2] = static_cast<std::uint8_t>(background);
  }
}

Rgb Canvas::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  return (Rgb{rgb_[i]} << 16) | (Rgb{rgb_[i + 1]} << 8) | Rgb{rgb_[i + 2]};
}

void Canvas::set_clip(const PixelRect& clip) {
  clip_ = {std::max(clip.left, 0), std::max(clip.top, 0), std::min(clip.right, width_ - 1),
           std::min(clip.bottom, height_ - 1)};
}

void Canvas::clear_clip() { clip_ = {0, 0, width_ - 1, height_ - 1}; }

void Canvas::blend(int x, int y, Rgb colour, double alpha) {
  if (x < clip_.left || x > clip_.right || y < clip_.top || y > clip_.bottom) return;
  if (alpha <= 0.0) return;
  alpha = std::min(alpha, 1.0);
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  const double src[3] = {static_cast<double>((colour >> 16) & 0xFF),
                         static_cast<double>((colour >> 8) & 0xFF),
                         static_cast<double>(colour & 0xFF)};
  for (int k = 0; k < 3; ++k) {
    const double v = src[k] * alpha + rgb_[i + static_cast<std::size_t>(k)] * (1.0 - alpha);
    rgb_[i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(v));
  }
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb colour, double alpha) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  for (int y = std::max(y0, clip_.top); y <= std::min(y1, clip_.bottom); ++y) {
    for (int x = std::max(x0, clip_.left); x <= std::min(x1, clip_.right); ++x) {
      blend(x, y, colour, alpha);
    }
  }
}

void Canvas::cover_segment(Point a, Point b, double half_width) {
  const double reach = half_width + 1.5;
  if (!clip_segment(a, b, clip_.left - reach, clip_.top - reach, clip_.right + reach,
                    clip_.bottom + reach)) {
    return;
  }
  auto cover = [&](int x, int y) {
    if (x < clip_.left || x > clip_.right || y < clip_.top || y > clip_.bottom) return;
    const double d = distance_to_segment(x, y, a, b);
    const auto c = static_cast<float>(std::clamp(half_width + 0.5 - d, 0.0, 1.0));
    if (c <= 0.0f) return;
    float& m = mask_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                     static_cast<std::size_t>(x)];
    m = std::max(m, c);
    if (!mask_dirty_) {
      mask_box_ = {x, y, x, y};
      mask_dirty_ = true;
    } else {
      mask_box_ = {std::min(mask_box_.left, x), std::min(mask_box_.top, y),
                   std::max(mask_box_.right, x), std::max(mask_box_.bottom, y)};
    }
  };
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  const double r = half_width + 1.0;
  // Walk the major axis; across it the capsule spans at most r * len / |major| + 1 pixels.
  if (std::abs(dx) >= std::abs(dy)) {
    const double band = (len > 0.0 ? r * len / std::max(std::abs(dx), 1e-12) : r) + 1.0;
    const int xa = static_cast<int>(std::floor(std::min(a.x, b.x) - r));
    const int xb = static_cast<int>(std::ceil(std::max(a.x, b.x) + r));
    for (int x = std::max(xa, clip_.left); x <= std::min(xb, clip_.right); ++x) {
      const double t = dx != 0.0 ? std::clamp((x - a.x) / dx, 0.0, 1.0) : 0.0;
      const double yc = a.y + t * dy;
      const int ya = static_cast<int>(std::floor(yc - band));
      const int yb = static_cast<int>(std::ceil(yc + band));
      for (int y = std::max(ya, clip_.top); y <= std::min(yb, clip_.bottom); ++y) cover(x, y);
    }
  } else {
    const double band = r * len / std::abs(dy) + 1.0;
    const int ya = static_cast<int>(std::floor(std::min(a.y, b.y) - r));
    const int yb = static_cast<int>(std::ceil(std::max(a.y, b.y) + r));
    for (int y = std::max(ya, clip_.top); y <= std::min(yb, clip_.bottom); ++y) {
      const double t = std::clamp((y - a.y) / dy, 0.0, 1.0);
      const double xc = a.x + t * dx;
      const int xa = static_cast<int>(std::floor(xc - band));
      const int xb = static_cast<int>(std::ceil(xc + band));
      for (int x = std::max(xa, clip_.left); x <= std::min(xb, clip_.right); ++x) cover(x, y);
    }
  }
}

void Canvas::composite_mask(Rgb colour) {
  if (!mask_dirty_) return;
  for (int y = mask_box_.top; y <= mask_box_.bottom; ++y) {
    for (int x = mask_box_.left; x <= mask_box_.right; ++x) {
      float& m = mask_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                       static_cast<std::size_t>(x)];
      if (m > 0.0f) blend(x, y, colour, m);
      m = 0.0f;
    }
  }
  mask_dirty_ = false;
}

void Canvas::stroke(std::span<const Point> path, double width_px, Rgb colour, Dash dash) {
  if (path.empty() || !(width_px > 0.0)) return;
  const double half = 0.5 * width_px;
  if (path.size() == 1) {
    cover_segment(path[0], path[0], half);
  } else {
    for (const auto& piece : dash_pieces(path, dash)) {
      for (std::size_t i = 1; i < piece.size(); ++i) cover_segment(piece[i - 1], piece[i], half);
    }
  }
  composite_mask(colour);
}

void Canvas::fill_disc(Point centre, double radius_px, Rgb colour) {
  const int x0 = static_cast<int>(std::floor(centre.x - radius_px - 1.0));
  const int x1 = static_cast<int>(std::ceil(centre.x + radius_px + 1.0));
  const int y0 = static_cast<int>(std::floor(centre.y - radius_px - 1.0));
  const int y1 = static_cast<int>(std::ceil(centre.y + radius_px + 1.0));
  for (int y = std::max(y0, clip_.top); y <= std::min(y1, clip_.bottom); ++y) {
    for (int x = std::max(x0, clip_.left); x <= std::min(x1, clip_.right); ++x) {
      const double d = std::hypot(x - centre.x, y - centre.y);
      blend(x, y, colour, std::clamp(radius_px + 0.5 - d, 0.0, 1.0));
    }
  }
}

void Canvas::fill_convex(std::span<const Point> polygon, Rgb colour) {
  if (polygon.size() < 3) return;
  double area2 = 0.0;
  double xmin = polygon[0].x, xmax = xmin, ymin = polygon[0].y, ymax = ymin;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point& p = polygon[i];
    const Point& q = polygon[(i + 1) % polygon.size()];
    area2 += p.x * q.y - q.x * p.y;
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
  if (area2 == 0.0) return;
  const double orientation = area2 > 0.0 ? 1.0 : -1.0;
  for (int y = std::max(static_cast<int>(std::floor(ymin - 1.0)), clip_.top);
       y <= std::min(static_cast<int>(std::ceil(ymax + 1.0)), clip_.bottom); ++y) {
    for (int x = std::max(static_cast<int>(std::floor(xmin - 1.0)), clip_.left);
         x <= std::min(static_cast<int>(std::ceil(xmax + 1.0)), clip_.right); ++x) {
      // Signed distance to a convex polygon ~ the largest signed distance to its edge lines.
      double sd = -1e300;
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Point& p = polygon[i];
        const Point& q = polygon[(i + 1) % polygon.size()];
        const double ex = q.x - p.x, ey = q.y - p.y;
        const double len = std::hypot(ex, ey);
        if (len == 0.0) continue;
        // Outward normal of edge p->q for the polygon's winding.
        const double nx = orientation * ey / len, ny = -orientation * ex / len;
        sd = std::max(sd, nx * (x - p.x) + ny * (y - p.y));
      }
      blend(x, y, colour, std::clamp(0.5 - sd, 0.0, 1.0));
    }
  }
}

void Canvas::draw_text(int x, int y, std::string_view utf8, int scale, Rgb colour,
                       TextDirection direction) {
  scale = std::max(scale, 1);
  int pen = 0;  // along the text, in canvas pixels
  for (const char32_t code : font::decode_utf8(utf8)) {
    const font::Glyph& g = font::glyph(code);
    for (int row = 0; row < font::kRows; ++row) {
      for (int col = g.first_column; col <= g.last_column; ++col) {
        if (((g.rows[static_cast<std::size_t>(row)] >> (font::kColumns - 1 - col)) & 1u) == 0) {
          continue;
        }
        const int u = pen + (col - g.first_column) * scale;  // along the text
        const int v = row * scale;                           // down from the glyph top
        if (direction == TextDirection::Right) {
          fill_rect(x + u, y + v, x + u + scale - 1, y + v + scale - 1, colour);
        } else {
          fill_rect(x + v, y - u - scale + 1, x + v + scale - 1, y - u, colour);
        }
      }
    }
    pen += font::advance(g) * scale;
  }
}

Image Canvas::release() && { return Image{width_, height_, std::move(rgb_)}; }

int text_width(std::string_view utf8, int scale) { return font::text_width(utf8) * scale; }

int text_height(int scale) { return font::kRows * scale; }

}  // namespace dem::plot::raster
