// SPDX-License-Identifier: MIT
#pragma once
/// The chart font: an embedded 5x7 bitmap font (plus two descender rows) drawn for this project,
/// covering ASCII 32-126 and a few symbols used in engineering labels (° ± µ × · – ² ³ and the
/// Greek letters Δ ε μ ν ρ σ τ φ). Text is proportional: each glyph advances by its ink width plus
/// one column. Scaled by integer factors when drawn (raster.hpp).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace dem::plot::font {

inline constexpr int kColumns = 5;
inline constexpr int kRows = 9;          ///< rows 0..6 stand on the baseline, 7..8 are descenders
inline constexpr int kAscentRows = 7;    ///< cap height
inline constexpr int kSpaceAdvance = 3;  ///< advance of ' ' (a glyph without ink)

/// One glyph: bit (kColumns - 1 - c) of rows[r] is the pixel at column c, row r.
struct Glyph {
  std::array<std::uint8_t, kRows> rows{};
  int first_column = 0;  ///< leftmost inked column
  int last_column = -1;  ///< rightmost inked column; < first_column for a blank glyph
};

/// The glyph of a code point; '?' for one the font lacks.
[[nodiscard]] const Glyph& glyph(char32_t code) noexcept;

/// Horizontal advance in font pixels (unscaled), including the one-column gap.
[[nodiscard]] int advance(const Glyph& g) noexcept;

/// UTF-8 to code points; each invalid byte becomes U+FFFD (drawn as '?').
[[nodiscard]] std::u32string decode_utf8(std::string_view text);

/// Width of a text in font pixels (unscaled), without the gap after the last glyph.
[[nodiscard]] int text_width(std::string_view utf8);

}  // namespace dem::plot::font
