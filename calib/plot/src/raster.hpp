// SPDX-License-Identifier: MIT
#pragma once
/// The drawing surface of a chart: a cairo image surface (cairographics.org) with the few
/// primitives charts need: crisp filled rectangles, anti-aliased strokes of any width (round caps
/// and joins, optional dashes), discs and convex polygons, and text in DejaVu Sans (through
/// cairo, FreeType and fontconfig), left-to-right or rotated to read upwards. Pixel centres are
/// at integer coordinates. Everything is clipped to the canvas and to the current clip rectangle.
#include <memory>
#include <span>
#include <string_view>

#include "dem/plot/chart.hpp"

typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;

namespace dem::plot::raster {

struct Point {
  double x = 0.0, y = 0.0;
};

/// Dash pattern in pixels along the path; on_px <= 0 means solid.
struct Dash {
  double on_px = 0.0, off_px = 0.0;
};

enum class TextDirection { Right, Up };

/// The font family of every chart text.
inline constexpr const char* kFontFamily = "DejaVu Sans";

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] Rgb pixel(int x, int y) const;

  /// Restricts drawing to an inclusive pixel rectangle (intersected with the canvas).
  void set_clip(const PixelRect& clip);
  void clear_clip();

  /// Inclusive integer rectangle, blended with the given opacity.
  void fill_rect(int x0, int y0, int x1, int y1, Rgb colour, double alpha = 1.0);
  /// A polyline of the given width; overlapping parts of one call are painted once.
  void stroke(std::span<const Point> path, double width_px, Rgb colour, Dash dash = {});
  void fill_disc(Point centre, double radius_px, Rgb colour);
  /// A convex polygon (either winding).
  void fill_convex(std::span<const Point> polygon, Rgb colour);

  /// Text of size `scale` (cap height 7 * scale px) with its top-left corner at (x, y) for
  /// Right; for Up the text reads bottom to top and (x, y) is the bottom-left corner of the
  /// rotated box (glyph tops face left).
  void draw_text(int x, int y, std::string_view utf8, int scale, Rgb colour,
                 TextDirection direction = TextDirection::Right);

  [[nodiscard]] Image release() &&;

 private:
  void set_colour(Rgb colour, double alpha = 1.0);
  int width_ = 0, height_ = 0;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/// Text box size in pixels at a scale: advance width of the text, height 9 * scale (7 rows of
/// cap height above the baseline, 2 for descenders).
[[nodiscard]] int text_width(std::string_view utf8, int scale);
[[nodiscard]] int text_height(int scale);

}  // namespace dem::plot::raster
