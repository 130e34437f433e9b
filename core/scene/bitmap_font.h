#pragma once
// A tiny built-in 5x7 bitmap font (digits, letters -- lower case drawn as upper case -- and a
// few punctuation marks) for labelling rendered images. Unknown characters draw as '?'.
#include <cstdint>
#include <string>

namespace affordance::core {

constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;

// Row r (0 = top) of the glyph of c: bit 4 is the leftmost column.
std::uint8_t GlyphRow(char c, int r);
// Width in pixels of text drawn at the given integer scale.
inline int TextWidth(const std::string& text, int scale) {
  return text.empty() ? 0 : (static_cast<int>(text.size()) * kGlyphAdvance - 1) * scale;
}

}  // namespace affordance::core
