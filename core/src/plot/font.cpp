// SPDX-License-Identifier: MIT
// The glyphs below were drawn for this project and are dedicated to the public domain (CC0).
// Each is up to 9 rows of 5 columns, top to bottom, '#' = ink; missing trailing rows are blank.
#include "font.hpp"

#include <algorithm>
#include <cstddef>

namespace dem::plot::font {
namespace {

struct GlyphArt {
  char32_t code;
  const char* art;
};

// clang-format off
constexpr GlyphArt kArt[] = {
    {U' ', ""},
    {U'!', "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#.."},
    {U'"', ".#.#. .#.#. .#.#."},
    {U'#', ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#."},
    {U'$', "..#.. .#### #.#.. .###. ..#.# ####. ..#.."},
    {U'%', "##..# ##..# ...#. ..#.. .#... #..## #..##"},
    {U'&', ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#"},
    {U'\'', "..#.. ..#.. .#..."},
    {U'(', "...#. ..#.. .#... .#... .#... .#... ..#.. ...#."},
    {U')', ".#... ..#.. ...#. ...#. ...#. ...#. ..#.. .#..."},
    {U'*', "..... ..#.. #.#.# .###. #.#.# ..#.. ....."},
    {U'+', "..... ..#.. ..#.. ##### ..#.. ..#.. ....."},
    {U',', "..... ..... ..... ..... ..... ..#.. ..#.. .#..."},
    {U'-', "..... ..... ..... ####. ..... ..... ....."},
    {U'.', "..... ..... ..... ..... ..... ..... ..#.."},
    {U'/', "....# ....# ...#. ..#.. .#... #.... #...."},
    {U'0', ".###. #...# #..## #.#.# ##..# #...# .###."},
    {U'1', "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'2', ".###. #...# ....# ...#. ..#.. .#... #####"},
    {U'3', "##### ...#. ..#.. ...#. ....# #...# .###."},
    {U'4', "...#. ..##. .#.#. #..#. ##### ...#. ...#."},
    {U'5', "##### #.... ####. ....# ....# #...# .###."},
    {U'6', "..##. .#... #.... ####. #...# #...# .###."},
    {U'7', "##### ....# ...#. ..#.. .#... .#... .#..."},
    {U'8', ".###. #...# #...# .###. #...# #...# .###."},
    {U'9', ".###. #...# #...# .#### ....# ...#. .##.."},
    {U':', "..... ..... ..#.. ..... ..... ..#.. ....."},
    {U';', "..... ..... ..#.. ..... ..... ..#.. ..#.. .#..."},
    {U'<', "...#. ..#.. .#... #.... .#... ..#.. ...#."},
    {U'=', "..... ..... ##### ..... ##### ..... ....."},
    {U'>', ".#... ..#.. ...#. ....# ...#. ..#.. .#..."},
    {U'?', ".###. #...# ....# ...#. ..#.. ..... ..#.."},
    {U'@', ".###. #...# #.### #.#.# #.### #.... .####"},
    {U'A', ".###. #...# #...# ##### #...# #...# #...#"},
    {U'B', "####. #...# #...# ####. #...# #...# ####."},
    {U'C', ".###. #...# #.... #.... #.... #...# .###."},
    {U'D', "####. #...# #...# #...# #...# #...# ####."},
    {U'E', "##### #.... #.... ####. #.... #.... #####"},
    {U'F', "##### #.... #.... ####. #.... #.... #...."},
    {U'G', ".###. #...# #.... #.### #...# #...# .####"},
    {U'H', "#...# #...# #...# ##### #...# #...# #...#"},
    {U'I', ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'J', "..### ...#. ...#. ...#. ...#. #..#. .##.."},
    {U'K', "#...# #..#. #.#.. ##... #.#.. #..#. #...#"},
    {U'L', "#.... #.... #.... #.... #.... #.... #####"},
    {U'M', "#...# ##.## #.#.# #.#.# #...# #...# #...#"},
    {U'N', "#...# #...# ##..# #.#.# #..## #...# #...#"},
    {U'O', ".###. #...# #...# #...# #...# #...# .###."},
    {U'P', "####. #...# #...# ####. #.... #.... #...."},
    {U'Q', ".###. #...# #...# #...# #.#.# #..#. .##.#"},
    {U'R', "####. #...# #...# ####. #.#.. #..#. #...#"},
    {U'S', ".#### #.... #.... .###. ....# ....# ####."},
    {U'T', "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.."},
    {U'U', "#...# #...# #...# #...# #...# #...# .###."},
    {U'V', "#...# #...# #...# #...# #...# .#.#. ..#.."},
    {U'W', "#...# #...# #...# #.#.# #.#.# #.#.# .#.#."},
    {U'X', "#...# #...# .#.#. ..#.. .#.#. #...# #...#"},
    {U'Y', "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.."},
    {U'Z', "##### ....# ...#. ..#.. .#... #.... #####"},
    {U'[', ".###. .#... .#... .#... .#... .#... .#... .###."},
    {U'\\', "#.... #.... .#... ..#.. ...#. ....# ....#"},
    {U']', ".###. ...#. ...#. ...#. ...#. ...#. ...#. .###."},
    {U'^', "..#.. .#.#. #...#"},
    {U'_', "..... ..... ..... ..... ..... ..... ..... #####"},
    {U'`', ".#... ..#.. ...#."},
    {U'a', "..... ..... .###. ....# .#### #...# .####"},
    {U'b', "#.... #.... ####. #...# #...# #...# ####."},
    {U'c', "..... ..... .###. #.... #.... #...# .###."},
    {U'd', "....# ....# .#### #...# #...# #...# .####"},
    {U'e', "..... ..... .###. #...# ##### #.... .###."},
    {U'f', "..##. .#..# .#... ###.. .#... .#... .#..."},
    {U'g', "..... ..... .#### #...# #...# #...# .#### ....# .###."},
    {U'h', "#.... #.... #.##. ##..# #...# #...# #...#"},
    {U'i', "..#.. ..... .##.. ..#.. ..#.. ..#.. .###."},
    {U'j', "...#. ..... ..##. ...#. ...#. ...#. ...#. #..#. .##.."},
    {U'k', "#.... #.... #..#. #.#.. ##... #.#.. #..#."},
    {U'l', ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'm', "..... ..... ##.#. #.#.# #.#.# #.#.# #.#.#"},
    {U'n', "..... ..... #.##. ##..# #...# #...# #...#"},
    {U'o', "..... ..... .###. #...# #...# #...# .###."},
    {U'p', "..... ..... ####. #...# #...# #...# ####. #.... #...."},
    {U'q', "..... ..... .#### #...# #...# #...# .#### ....# ....#"},
    {U'r', "..... ..... #.##. ##..# #.... #.... #...."},
    {U's', "..... ..... .#### #.... .###. ....# ####."},
    {U't', ".#... .#... ###.. .#... .#... .#..# ..##."},
    {U'u', "..... ..... #...# #...# #...# #..## .##.#"},
    {U'v', "..... ..... #...# #...# #...# .#.#. ..#.."},
    {U'w', "..... ..... #...# #...# #.#.# #.#.# .#.#."},
    {U'x', "..... ..... #...# .#.#. ..#.. .#.#. #...#"},
    {U'y', "..... ..... #...# #...# #...# #...# .#### ....# .###."},
    {U'z', "..... ..... ##### ...#. ..#.. .#... #####"},
    {U'{', "...## ..#.. ..#.. .#... ..#.. ..#.. ..#.. ...##"},
    {U'|', "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.."},
    {U'}', "##... ..#.. ..#.. ...#. ..#.. ..#.. ..#.. ##..."},
    {U'~', "..... ..... .#... #.#.# ...#."},
    // Beyond ASCII.
    {U'\u00B0', ".##.. #..#. .##.."},                                   // degree
    {U'\u00B1', "..#.. ..#.. ##### ..#.. ..#.. ..... #####"},           // plus-minus
    {U'\u00B2', "##... ..#.. .#... ###.."},                             // superscript two
    {U'\u00B3', "###.. ..#.. .##.. ..#.. ###.."},                       // superscript three
    {U'\u00B5', "..... ..... #...# #...# #...# #..## ###.# #.... #...."}, // micro
    {U'\u00B7', "..... ..... ..... ..#.. ..... ..... ....."},           // middle dot
    {U'\u00D7', "..... #...# .#.#. ..#.. .#.#. #...# ....."},           // multiplication
    {U'\u0394', "..#.. ..#.. .#.#. .#.#. #...# #...# #####"},           // Delta
    {U'\u03B5', "..... ..... .###. #.... .##.. #.... .###."},           // epsilon
    {U'\u03BC', "..... ..... #...# #...# #...# #..## ###.# #.... #...."}, // mu
    {U'\u03BD', "..... ..... #...# #...# .#..# .#.#. ..#.."},           // nu
    {U'\u03C1', "..... ..... .###. #...# #...# ####. #.... #.... #...."}, // rho
    {U'\u03C3', "..... ..... .#### #..#. #...# #...# .###."},           // sigma
    {U'\u03C4', "..... ..... ##### ..#.. ..#.. ..#.. ...##"},           // tau
    {U'\u03C6', "..... ..#.. .###. #.#.# #.#.# #.#.# .###. ..#.."},     // phi
    {U'\u2013', "..... ..... ..... ##### ..... ..... ....."},           // en dash
};
// clang-format on

constexpr std::size_t kGlyphCount = std::size(kArt);
constexpr char32_t kFirstAscii = U' ';
constexpr char32_t kLastAscii = U'~';

/// Parses one GlyphArt; a malformed one is a compile-time error (throw in a constant expression).
constexpr Glyph parse(const char* art) {
  Glyph g;
  int row = 0;
  int col = 0;
  for (const char* p = art; *p != '\0'; ++p) {
    if (*p == ' ') {
      if (col != kColumns) throw "glyph row must have 5 columns";
      ++row;
      col = 0;
      continue;
    }
    if (row >= kRows || col >= kColumns) throw "glyph has more than 9 rows or 5 columns";
    if (*p == '#') {
      g.rows[static_cast<std::size_t>(row)] |=
          static_cast<std::uint8_t>(1u << (kColumns - 1 - col));
      if (g.last_column < g.first_column) {
        g.first_column = col;
        g.last_column = col;
      } else {
        g.first_column = std::min(g.first_column, col);
        g.last_column = std::max(g.last_column, col);
      }
    } else if (*p != '.') {
      throw "glyph art may hold only '#', '.' and ' '";
    }
    ++col;
  }
  if (col != 0 && col != kColumns) throw "glyph row must have 5 columns";
  return g;
}

constexpr std::array<Glyph, kGlyphCount> build() {
  std::array<Glyph, kGlyphCount> glyphs{};
  for (std::size_t i = 0; i < kGlyphCount; ++i) glyphs[i] = parse(kArt[i].art);
  return glyphs;
}

constexpr std::array<Glyph, kGlyphCount> kGlyphs = build();

constexpr bool ascii_in_order() {
  for (char32_t c = kFirstAscii; c <= kLastAscii; ++c) {
    if (kArt[c - kFirstAscii].code != c) return false;
  }
  return true;
}
static_assert(ascii_in_order(), "kArt must list ASCII 32..126 in order first");

}  // namespace

const Glyph& glyph(char32_t code) noexcept {
  if (code >= kFirstAscii && code <= kLastAscii) return kGlyphs[code - kFirstAscii];
  for (std::size_t i = kLastAscii - kFirstAscii + 1; i < kGlyphCount; ++i) {
    if (kArt[i].code == code) return kGlyphs[i];
  }
  return kGlyphs[U'?' - kFirstAscii];
}

int advance(const Glyph& g) noexcept {
  if (g.last_column < g.first_column) return kSpaceAdvance;
  return g.last_column - g.first_column + 2;
}

std::u32string decode_utf8(std::string_view text) {
  std::u32string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b0 = static_cast<unsigned char>(text[i]);
    int extra = 0;
    char32_t cp = 0;
    if (b0 < 0x80) {
      out.push_back(b0);
      ++i;
      continue;
    }
    if ((b0 & 0xE0) == 0xC0) {
      extra = 1;
      cp = b0 & 0x1Fu;
    } else if ((b0 & 0xF0) == 0xE0) {
      extra = 2;
      cp = b0 & 0x0Fu;
    } else if ((b0 & 0xF8) == 0xF0) {
      extra = 3;
      cp = b0 & 0x07u;
    } else {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    if (i + static_cast<std::size_t>(extra) >= text.size()) {  // truncated sequence
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if ((b & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      cp = (cp << 6) | (b & 0x3Fu);
    }
    if (!ok) {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

int text_width(std::string_view utf8) {
  int width = 0;
  for (const char32_t c : decode_utf8(utf8)) width += advance(glyph(c));
  return width > 0 ? width - 1 : 0;
}

}  // namespace dem::plot::font
