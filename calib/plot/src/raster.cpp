// SPDX-License-Identifier: MIT
// The chart canvas on cairo: cairo rasterises (anti-aliased paths, dashes, clipping) and draws
// text through FreeType; this file only maps the chart's pixel conventions onto it.
#include "raster.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dem/error.hpp"

namespace dem::plot::raster {
namespace {

constexpr int kCapRows = 7;  ///< cap height in text-scale units
constexpr int kRows = 9;     ///< text box height in text-scale units
/// DejaVu Sans cap height is 0.729 em, so this font size gives a cap height of 7 * scale px.
constexpr double kFontPxPerScale = kCapRows / 0.729;

void set_font(cairo_t* cr, int scale) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, kFontPxPerScale * std::max(scale, 1));
  cairo_font_options_t* options = cairo_font_options_create();
  // Unhinted metrics: a text measures the same wherever it is drawn.
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
}

/// A 1x1 surface on which texts are measured (one per thread: cairo contexts are not shared).
cairo_t* measuring_context() {
  struct Holder {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
    cairo_t* cr = cairo_create(s);
    ~Holder() {
      cairo_destroy(cr);
      cairo_surface_destroy(s);
    }
  };
  thread_local Holder holder;
  return holder.cr;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background) : width_(width), height_(height) {
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cr_ = cairo_create(surface_);
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cairo: cannot create a ") + std::to_string(width) + "x" +
                std::to_string(height) + " px canvas: " + cairo_status_to_string(cairo_status(cr_)));
  }
  // Pixel centres at integer coordinates.
  cairo_translate(cr_, 0.5, 0.5);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  set_colour(background);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::set_colour(Rgb colour, double alpha) {
  cairo_set_source_rgba(cr_, ((colour >> 16) & 0xFF) / 255.0, ((colour >> 8) & 0xFF) / 255.0,
                        (colour & 0xFF) / 255.0, std::clamp(alpha, 0.0, 1.0));
}

Rgb Canvas::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0;
  cairo_surface_flush(surface_);
  const unsigned char* row =
      cairo_image_surface_get_data(surface_) + static_cast<std::ptrdiff_t>(y) *
                                                   cairo_image_surface_get_stride(surface_);
  std::uint32_t v = 0;
  std::copy_n(row + 4 * x, 4, reinterpret_cast<unsigned char*>(&v));
  return v & 0xFFFFFF;  // RGB24 stores 0x00RRGGBB in native endianness
}

void Canvas::set_clip(const PixelRect& clip) {
  cairo_reset_clip(cr_);
  const int l = std::max(clip.left, 0), t = std::max(clip.top, 0);
  const int r = std::min(clip.right, width_ - 1), b = std::min(clip.bottom, height_ - 1);
  cairo_rectangle(cr_, l - 0.5, t - 0.5, std::max(r - l + 1, 0), std::max(b - t + 1, 0));
  cairo_clip(cr_);
}

void Canvas::clear_clip() { cairo_reset_clip(cr_); }

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb colour, double alpha) {
  if (alpha <= 0.0) return;
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  cairo_rectangle(cr_, x0 - 0.5, y0 - 0.5, x1 - x0 + 1, y1 - y0 + 1);
  set_colour(colour, alpha);
  cairo_fill(cr_);
}

void Canvas::stroke(std::span<const Point> path, double width_px, Rgb colour, Dash dash) {
  if (path.empty() || !(width_px > 0.0)) return;
  cairo_new_path(cr_);
  cairo_move_to(cr_, path[0].x, path[0].y);
  if (path.size() == 1) {
    cairo_line_to(cr_, path[0].x, path[0].y);  // a dot with the round cap
  }
  for (std::size_t i = 1; i < path.size(); ++i) cairo_line_to(cr_, path[i].x, path[i].y);
  if (dash.on_px > 0.0) {
    const double pattern[2] = {dash.on_px, std::max(dash.off_px, 0.0)};
    cairo_set_dash(cr_, pattern, pattern[1] > 0.0 ? 2 : 1, 0.0);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
  }
  cairo_set_line_width(cr_, width_px);
  set_colour(colour);
  cairo_stroke(cr_);
  cairo_set_dash(cr_, nullptr, 0, 0.0);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

void Canvas::fill_disc(Point centre, double radius_px, Rgb colour) {
  if (!(radius_px > 0.0)) return;
  cairo_new_path(cr_);
  cairo_arc(cr_, centre.x, centre.y, radius_px, 0.0, 2.0 * std::numbers::pi);
  set_colour(colour);
  cairo_fill(cr_);
}

void Canvas::fill_convex(std::span<const Point> polygon, Rgb colour) {
  if (polygon.size() < 3) return;
  cairo_new_path(cr_);
  cairo_move_to(cr_, polygon[0].x, polygon[0].y);
  for (std::size_t i = 1; i < polygon.size(); ++i) cairo_line_to(cr_, polygon[i].x, polygon[i].y);
  cairo_close_path(cr_);
  set_colour(colour);
  cairo_fill(cr_);
}

void Canvas::draw_text(int x, int y, std::string_view utf8, int scale, Rgb colour,
                       TextDirection direction) {
  scale = std::max(scale, 1);
  const std::string text(utf8);
  cairo_save(cr_);
  cairo_translate(cr_, x - 0.5, y - 0.5);  // box corner, not a pixel centre
  if (direction == TextDirection::Up) cairo_rotate(cr_, -0.5 * std::numbers::pi);
  set_font(cr_, scale);
  set_colour(colour);
  cairo_move_to(cr_, 0.0, kCapRows * scale);  // baseline below the cap height
  cairo_show_text(cr_, text.c_str());
  cairo_restore(cr_);
}

Image Canvas::release() && {
  cairo_surface_flush(surface_);
  Image image{width_, height_, {}};
  image.rgb.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface_);
  const int stride = cairo_image_surface_get_stride(surface_);
  std::size_t k = 0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      std::uint32_t v = 0;
      std::copy_n(data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4,
                  reinterpret_cast<unsigned char*>(&v));
      image.rgb[k++] = static_cast<std::uint8_t>(v >> 16);
      image.rgb[k++] = static_cast<std::uint8_t>(v >> 8);
      image.rgb[k++] = static_cast<std::uint8_t>(v);
    }
  }
  return image;
}

int text_width(std::string_view utf8, int scale) {
  if (utf8.empty()) return 0;
  cairo_t* cr = measuring_context();
  set_font(cr, scale);
  const std::string text(utf8);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return static_cast<int>(std::ceil(e.x_advance));
}

int text_height(int scale) { return kRows * std::max(scale, 1); }

}  // namespace dem::plot::raster
