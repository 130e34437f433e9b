#include "core/util/printable.h"

#include <algorithm>
#include <cstdint>

namespace affordance::core {

namespace {

// Length of the well-formed UTF-8 sequence of 2-4 bytes at text[i] that encodes a printable
// character (not a C1 control, U+0080..U+009F), or 0.
std::size_t PrintableUtf8At(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char lead = byte(0);
  std::size_t length = 0;
  std::uint32_t code = 0;
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2, code = lead & 0x1f;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3, code = lead & 0x0f;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4, code = lead & 0x07;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(k) & 0xc0) != 0x80) return 0;
    code = (code << 6) | (byte(k) & 0x3f);
  }
  const bool overlong = (length == 3 && code < 0x800) || (length == 4 && code < 0x10000);
  const bool invalid = code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff);
  const bool c1_control = code >= 0x80 && code <= 0x9f;
  return overlong || invalid || c1_control ? 0 : length;
}

}  // namespace

std::string Printable(std::string_view text, std::size_t max_bytes, bool escape_backslash) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  const std::size_t n = std::min(text.size(), max_bytes);
  out.reserve(n + 16);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\\' && escape_backslash) {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else if (const std::size_t utf8 = c >= 0x80 ? PrintableUtf8At(text, i) : 0;
               utf8 > 0 && i + utf8 <= n) {
      out.append(text.substr(i, utf8));
      i += utf8 - 1;
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (text.size() > n) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

bool HasNoControlCharacters(std::string_view text) {
  return std::none_of(text.begin(), text.end(), [](char ch) {
    const unsigned char c = static_cast<unsigned char>(ch);
    return c < 0x20 || c == 0x7f;
  });
}

}  // namespace affordance::core
