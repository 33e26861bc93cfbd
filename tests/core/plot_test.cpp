// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "dem/error.hpp"
#include "dem/plot/chart.hpp"
#include "dem/plot/ticks.hpp"

namespace {

namespace fs = std::filesystem;
using dem::plot::Chart;
using dem::plot::Rgb;
using dem::plot::Series;

/// A PNG decoded by libpng itself, independent of the writer.
struct Decoded {
  bool ok = false;
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  [[nodiscard]] Rgb at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                          3;
    return (Rgb{rgb[i]} << 16) | (Rgb{rgb[i + 1]} << 8) | Rgb{rgb[i + 2]};
  }
};

Decoded read_png(const fs::path& path) {
  Decoded d;
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&img, path.c_str()) == 0) return d;
  img.format = PNG_FORMAT_RGB;
  d.width = static_cast<int>(img.width);
  d.height = static_cast<int>(img.height);
  d.rgb.resize(PNG_IMAGE_SIZE(img));
  d.ok = png_image_finish_read(&img, nullptr, d.rgb.data(), 0, nullptr) != 0;
  png_image_free(&img);
  return d;
}

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("demcal_plot_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

Series series(std::string label, std::vector<double> x, std::vector<double> y,
              Series::Style style = Series::Style::Line) {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = style;
  return s;
}

bool is_multiple_of_125(double step) {
  const double e = std::floor(std::log10(step) + 1e-9);
  const double m = step / std::pow(10.0, e);
  return std::abs(m - 1.0) < 1e-9 || std::abs(m - 2.0) < 1e-9 || std::abs(m - 5.0) < 1e-9;
}

TEST(Ticks, NiceTicksAre125MultiplesCoveringTheRange) {
  const struct {
    double lo, hi;
    int target;
  } cases[] = {{0.0, 1.0, 5},    {-3.7, 12.2, 6},    {0.013, 0.0172, 5}, {1e6, 7.3e6, 4},
               {-1e-5, 1e-5, 6}, {995.0, 1005.0, 6}, {0.1, 0.7, 6}};
  for (const auto& c : cases) {
    const std::vector<double> t = dem::plot::nice_ticks(c.lo, c.hi, c.target);
    ASSERT_GE(t.size(), 2u) << c.lo << ".." << c.hi;
    EXPECT_LE(t.front(), c.lo);
    EXPECT_GE(t.back(), c.hi);
    const double step = t[1] - t[0];
    EXPECT_TRUE(is_multiple_of_125(step)) << step;
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_NEAR(t[i] / step, std::round(t[i] / step), 1e-6)
          << "tick " << t[i] << " step " << step;
      if (i > 0) {
        EXPECT_NEAR(t[i] - t[i - 1], step, 1e-9 * step);
      }
    }
    // Neither far too many nor too few.
    EXPECT_LE(t.size(), static_cast<std::size_t>(3 * c.target + 2));
  }
}

TEST(Ticks, LabelsHaveNoFloatingPointNoise) {
  const std::vector<double> t = dem::plot::nice_ticks(0.1, 0.7, 6);
  const double step = dem::plot::nice_step(0.6, 6);
  EXPECT_DOUBLE_EQ(step, 0.1);
  std::vector<std::string> labels;
  for (const double v : t) labels.push_back(dem::plot::format_tick(v, step));
  EXPECT_EQ(labels, (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"}));
  EXPECT_EQ(dem::plot::format_tick(-1e-17, 0.5), "0");
  EXPECT_EQ(dem::plot::format_tick(25.0, 5.0), "25");
  EXPECT_EQ(dem::plot::format_tick(1.5e6, 5e5), "1.5e6");
  EXPECT_EQ(dem::plot::format_tick(1e6, 5e5), "1e6");
  EXPECT_EQ(dem::plot::format_tick(-2e-5, 1e-5), "-2e-5");
  EXPECT_EQ(dem::plot::format_log_tick(1e-3), "0.001");
  EXPECT_EQ(dem::plot::format_log_tick(1e-6), "1e-6");
  EXPECT_EQ(dem::plot::format_log_tick(1e8), "1e8");
}

TEST(Ticks, DegenerateRangesAreWidenedOrEmpty) {
  const std::vector<double> t = dem::plot::nice_ticks(3.0, 3.0, 5);
  ASSERT_GE(t.size(), 2u);
  EXPECT_LT(t.front(), 3.0);
  EXPECT_GT(t.back(), 3.0);
  EXPECT_GE(dem::plot::nice_ticks(0.0, 0.0, 5).size(), 2u);
  EXPECT_TRUE(dem::plot::nice_ticks(std::nan(""), 1.0, 5).empty());
  EXPECT_TRUE(dem::plot::log_ticks(0.0, 10.0).empty());
  EXPECT_TRUE(dem::plot::log_ticks(-1.0, 10.0).empty());
}

TEST(Ticks, LogTicksArePowersOfTen) {
  const std::vector<double> t = dem::plot::log_ticks(3e-4, 0.2);
  EXPECT_EQ(t, (std::vector<double>{1e-4, 1e-3, 1e-2, 1e-1, 1.0}));
  const std::vector<double> wide = dem::plot::log_ticks(1e-30, 1e30, 12);
  ASSERT_GE(wide.size(), 2u);
  EXPECT_LE(wide.size(), 13u);
  EXPECT_LE(wide.front(), 1e-30);
  EXPECT_GE(wide.back(), 1e30);
  for (const double v : wide) {
    EXPECT_NEAR(std::log10(v), std::round(std::log10(v)), 1e-9) << v;
  }
  EXPECT_EQ(dem::plot::log_ticks(100.0, 100.0), (std::vector<double>{100.0}));
}

TEST_F(PlotTest, WritesPngWithDeclaredSize) {
  Chart c;
  c.title = "size";
  c.width_px = 640;
  c.height_px = 360;
  c.series.push_back(series("a", {0, 1, 2}, {1, 4, 9}));
  const fs::path p = dir_ / "size.png";
  dem::plot::write_png(c, p);
  const Decoded d = read_png(p);
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.width, 640);
  EXPECT_EQ(d.height, 360);
  // Only the final file is left, no temporary.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(PlotTest, HorizontalSeriesAppearsAtTheMappedRow) {
  constexpr Rgb kColour = 0xD55E00;
  Chart c;
  c.x = {"x", false, 0.0, 1.0};
  c.y = {"y", false, 0.0, 1.0};
  Series s = series("level", {0.0, 1.0}, {0.5, 0.5});
  s.colour = kColour;
  c.series.push_back(s);
  const fs::path p = dir_ / "line.png";
  dem::plot::write_png(c, p);
  const Decoded d = read_png(p);
  ASSERT_TRUE(d.ok);
  const dem::plot::PixelRect a = dem::plot::plot_area(c);
  ASSERT_GT(a.right - a.left, 100);
  ASSERT_GT(a.bottom - a.top, 100);
  const double expected_row = a.bottom - 0.5 * (a.bottom - a.top);
  // Count series-coloured pixels per row over the middle half of the width (away from legend).
  int near = 0, far = 0;
  for (int y = 0; y < d.height; ++y) {
    for (int x = a.left + (a.right - a.left) / 4; x < a.left + 3 * (a.right - a.left) / 4; ++x) {
      if (d.at(x, y) != kColour) continue;
      (std::abs(y - expected_row) <= 2.0 ? near : far) += 1;
    }
  }
  EXPECT_GT(near, (a.right - a.left) / 2 - 2) << "the line spans the sampled columns";
  EXPECT_EQ(far, 0);
}

TEST_F(PlotTest, MarkerAndErrorBarLandAtTheMappedPoint) {
  constexpr Rgb kColour = 0x009E73;
  Chart c;
  c.x = {"", false, 0.0, 10.0};
  c.y = {"", false, 0.0, 10.0};
  Series s = series("", {2.0}, {7.0}, Series::Style::Markers);
  s.y_err = {2.0};
  s.colour = kColour;
  c.series.push_back(s);
  const dem::plot::Image img = dem::plot::render(c);
  const dem::plot::PixelRect a = dem::plot::plot_area(c);
  // An anti-aliased 1-2 px bar may not hit a pixel centre exactly: accept a pixel of the 3x3
  // neighbourhood that is at least half-way from white to the series colour.
  auto tinted = [&](double x, double y) {
    const int cx = static_cast<int>(std::lround(x)), cy = static_cast<int>(std::lround(y));
    for (int py = cy - 1; py <= cy + 1; ++py) {
      for (int px = cx - 1; px <= cx + 1; ++px) {
        const std::size_t i = (static_cast<std::size_t>(py) * static_cast<std::size_t>(img.width) +
                               static_cast<std::size_t>(px)) *
                              3;
        double d_colour = 0.0, d_white = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double want = (kColour >> (16 - 8 * k)) & 0xFF;
          const double v = img.rgb[i + static_cast<std::size_t>(k)];
          d_colour += (v - want) * (v - want);
          d_white += (255.0 - want) * (255.0 - want);
        }
        if (d_colour < 0.25 * d_white) return true;
      }
    }
    return false;
  };
  const double px = a.left + 0.2 * (a.right - a.left);
  auto row = [&](double v) { return a.bottom - v / 10.0 * (a.bottom - a.top); };
  EXPECT_TRUE(tinted(px, row(7.0)));   // marker
  EXPECT_TRUE(tinted(px, row(5.5)));   // error bar between the marker and y - err
  EXPECT_TRUE(tinted(px, row(8.5)));   // and towards y + err
  EXPECT_FALSE(tinted(px, row(3.0)));  // beyond the bar
  EXPECT_FALSE(tinted(a.left + 0.6 * (a.right - a.left), row(7.0)));
}

TEST_F(PlotTest, LogAxisPlacesDecadesEvenly) {
  constexpr Rgb kColour = 0x0072B2;
  Chart c;
  c.x = {"", false, 0.0, 1.0};
  c.y = {"", true, 1e-3, 1.0};
  Series s = series("", {0.5}, {1e-2}, Series::Style::Markers);
  s.colour = kColour;
  c.series.push_back(s);
  const dem::plot::Image img = dem::plot::render(c);
  const dem::plot::PixelRect a = dem::plot::plot_area(c);
  const int x = (a.left + a.right) / 2;
  const int y = static_cast<int>(std::lround(a.bottom - (1.0 / 3.0) * (a.bottom - a.top)));
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                         static_cast<std::size_t>(x)) *
                        3;
  EXPECT_EQ((Rgb{img.rgb[i]} << 16) | (Rgb{img.rgb[i + 1]} << 8) | Rgb{img.rgb[i + 2]}, kColour);
}

TEST_F(PlotTest, UnwritablePathThrowsAndLeavesNoFile) {
  Chart c;
  c.series.push_back(series("a", {0, 1}, {0, 1}));
  const fs::path missing = dir_ / "no_such_folder" / "chart.png";
  EXPECT_THROW(dem::plot::write_png(c, missing), dem::InputError);
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_FALSE(fs::exists(missing.parent_path()));

  // The target is a folder: the rename fails and the temporary sibling is removed.
  const fs::path folder = dir_ / "taken.png";
  fs::create_directory(folder);
  EXPECT_THROW(dem::plot::write_png(c, folder), dem::InputError);
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(PlotTest, ReplacingAnExistingFileKeepsItValid) {
  Chart c;
  c.series.push_back(series("a", {0, 1}, {0, 1}));
  const fs::path p = dir_ / "again.png";
  dem::plot::write_png(c, p);
  c.width_px = 300;
  c.height_px = 200;
  dem::plot::write_png(c, p);
  const Decoded d = read_png(p);
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.width, 300);
  EXPECT_EQ(d.height, 200);
}

TEST_F(PlotTest, DegenerateInputStillWritesValidImages) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Chart> charts(7);
  charts[0].title = "empty";
  charts[1].series.push_back(series("empty series", {}, {}));
  charts[2].series.push_back(series("constant", {1, 2, 3}, {5, 5, 5}));
  charts[3].series.push_back(series("single", {4}, {4}, Series::Style::LineMarkers));
  charts[4].series.push_back(series("nan", {0, 1, nan, 3, inf}, {nan, 2, 3, -inf, 1}));
  charts[4].series[0].y_err = {1, nan, 1, 1, 1};
  charts[5].series.push_back(series("all nan", {nan, nan}, {nan, nan}));
  charts[5].y.log_scale = true;
  charts[6].bars = {{"zero", 0.0, 0.0}};
  charts[6].bar_baseline = 0.0;
  for (std::size_t i = 0; i < charts.size(); ++i) {
    const fs::path p = dir_ / ("degenerate_" + std::to_string(i) + ".png");
    ASSERT_NO_THROW(dem::plot::write_png(charts[i], p)) << i;
    const Decoded d = read_png(p);
    ASSERT_TRUE(d.ok) << i;
    EXPECT_EQ(d.width, 900);
    EXPECT_EQ(d.height, 600);
    const dem::plot::PixelRect a = dem::plot::plot_area(charts[i]);
    EXPECT_LT(a.left, a.right);
    EXPECT_LT(a.top, a.bottom);
  }
}

TEST(Plot, InconsistentInputIsRejected) {
  Chart c;
  c.series.push_back(series("bad", {0, 1, 2}, {0, 1}));
  EXPECT_THROW((void)dem::plot::render(c), dem::InputError);
  c.series[0].y = {0, 1, 2};
  c.series[0].y_err = {1};
  EXPECT_THROW((void)dem::plot::render(c), dem::InputError);
  c.series[0].y_err.clear();
  c.y.min = 2.0;
  c.y.max = 1.0;
  EXPECT_THROW((void)dem::plot::render(c), dem::InputError);
  c.y = {};
  c.y.log_scale = true;
  c.y.min = 0.0;
  EXPECT_THROW((void)dem::plot::render(c), dem::InputError);
  c.y = {};
  c.bars.push_back({"b", -1, 1});
  EXPECT_THROW((void)dem::plot::render(c), dem::InputError);  // bars and series
  c.width_px = 10;
  EXPECT_THROW((void)dem::plot::render(c), dem::InputError);
}

TEST(Plot, TornadoBarsUseBaselineColours) {
  Chart c;
  c.x = {"change", false, -2.0, 2.0};
  c.bars = {{"p", -1.0, 1.5}};
  c.bar_baseline = 0.0;
  const dem::plot::Image img = dem::plot::render(c);
  const dem::plot::PixelRect a = dem::plot::plot_area(c);
  const int row = (a.top + a.bottom) / 2;
  auto at = [&](double v) {
    const int x = static_cast<int>(std::lround(a.left + (v + 2.0) / 4.0 * (a.right - a.left)));
    const std::size_t i = (static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) +
                           static_cast<std::size_t>(x)) *
                          3;
    return (Rgb{img.rgb[i]} << 16) | (Rgb{img.rgb[i + 1]} << 8) | Rgb{img.rgb[i + 2]};
  };
  EXPECT_EQ(at(-0.5), dem::plot::palette_colour(1));
  EXPECT_EQ(at(1.0), dem::plot::palette_colour(0));
  EXPECT_EQ(at(-1.7), 0xFFFFFFu);
  EXPECT_EQ(at(1.8), 0xFFFFFFu);
}

TEST(Ticks, IntegerAxisTicksAreWholeNumbers) {
  // An evaluation axis 1..2 (or 1..9): a plain nice_ticks would give 1.2, 1.4, ...
  for (const auto& [lo, hi] : {std::pair{0.96, 2.04}, std::pair{1.0, 9.0}, std::pair{0.0, 137.0}}) {
    const std::vector<double> t = dem::plot::integer_ticks(lo, hi, 8);
    ASSERT_GE(t.size(), 2u) << lo << ".." << hi;
    EXPECT_LE(t.front(), lo);
    EXPECT_GE(t.back(), hi);
    for (const double v : t) EXPECT_EQ(v, std::round(v)) << v;
  }
  EXPECT_EQ(dem::plot::integer_ticks(0.96, 2.04, 8), (std::vector<double>{0.0, 1.0, 2.0, 3.0}));
  EXPECT_TRUE(dem::plot::integer_ticks(0.0, NAN).empty());
  Chart c;
  c.x = {"x", true, 1.0, 10.0};
  c.x.integer = true;
  EXPECT_THROW((void)dem::plot::render(c), dem::InputError);  // a log axis cannot be integer
}

TEST(Plot, TextAndDataInkTheirRegions) {
  Chart c;
  c.title = "stress–strain σ [MPa]";
  c.x.label = "axial strain [%]";
  c.y.label = "axial stress [MPa]";
  c.series.push_back(series("", {0, 1, 2, 3}, {0, 3, 4, 1}));
  const dem::plot::Image img = dem::plot::render(c);
  const dem::plot::PixelRect a = dem::plot::plot_area(c);
  auto dark = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                               static_cast<std::size_t>(x)) * 3;
        if (img.rgb[i] + img.rgb[i + 1] + img.rgb[i + 2] < 3 * 128) ++n;
      }
    }
    return n;
  };
  EXPECT_GT(dark(a.left, 0, a.right, a.top - 1), 100) << "title glyphs above the frame";
  EXPECT_GT(dark(a.left, a.bottom + 2, a.right, img.height - 1), 100) << "x tick labels and axis title";
  EXPECT_GT(dark(0, a.top, a.left - 2, a.bottom), 100) << "y tick labels and axis title";
  EXPECT_GT(dark(a.left + 2, a.top + 2, a.right - 2, a.bottom - 2), 200) << "the curve";
}

TEST(Plot, TornadoSegmentsStartAtTheBaselineInTheirLegendColours) {
  // Both ends above the baseline: the longer (high, colour 0) is drawn first, the shorter (low,
  // colour 1) on top of it, so each shows where it ends.
  Chart c;
  c.x = {"change", false, -1.0, 2.0};
  c.bars = {{"p", 0.5, 1.5}};
  c.bar_baseline = 0.0;
  c.bar_low_label = "parameter low";
  c.bar_high_label = "parameter high";
  const dem::plot::Image img = dem::plot::render(c);
  const dem::plot::PixelRect a = dem::plot::plot_area(c);
  const int row = (a.top + a.bottom) / 2;
  auto at = [&](double v) {
    const int x = static_cast<int>(std::lround(a.left + (v + 1.0) / 3.0 * (a.right - a.left)));
    const std::size_t i = (static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) +
                           static_cast<std::size_t>(x)) * 3;
    return (Rgb{img.rgb[i]} << 16) | (Rgb{img.rgb[i + 1]} << 8) | Rgb{img.rgb[i + 2]};
  };
  EXPECT_EQ(at(0.25), dem::plot::palette_colour(1));
  EXPECT_EQ(at(1.0), dem::plot::palette_colour(0));
  EXPECT_EQ(at(-0.75), 0xFFFFFFu);
  // The legend: swatches of both colours outside the bar rows.
  int low = 0, high = 0;
  for (int y = a.top; y <= a.bottom; ++y) {
    if (std::abs(y - row) < (a.bottom - a.top) / 3) continue;
    for (int x = a.left; x <= a.right; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                             static_cast<std::size_t>(x)) * 3;
      const Rgb v = (Rgb{img.rgb[i]} << 16) | (Rgb{img.rgb[i + 1]} << 8) | Rgb{img.rgb[i + 2]};
      low += v == dem::plot::palette_colour(1);
      high += v == dem::plot::palette_colour(0);
    }
  }
  EXPECT_GT(low, 20);
  EXPECT_GT(high, 20);
}

TEST(Plot, RenderingIsDeterministic) {
  Chart c;
  c.title = "σ–ε, µm ±5%";
  c.series.push_back(series("a", {0, 1, 2, 3}, {1, 3, 2, 4}, Series::Style::LineMarkers));
  c.series.push_back(series("b", {0, 1, 2, 3}, {2, 1, 3, 1}));
  c.series[1].dashed = true;
  EXPECT_EQ(dem::plot::render(c).rgb, dem::plot::render(c).rgb);
}

}  // namespace
