#include "core/io/text_scan.h"

#include <charconv>
#include <system_error>

namespace affordance::core::io {
namespace {

template <typename T>
bool ParseWhole(std::string_view token, T* value) {
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

std::string_view NextLine(std::string_view text, std::size_t* pos) {
  const std::size_t start = *pos;
  std::size_t newline = text.find('\n', start);
  if (newline == std::string_view::npos) newline = text.size();
  *pos = newline < text.size() ? newline + 1 : text.size();
  std::string_view line = text.substr(start, newline - start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

void SplitTokens(std::string_view line, std::vector<std::string_view>* tokens) {
  tokens->clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) tokens->push_back(line.substr(start, i - start));
  }
}

bool IsBlank(std::string_view line) {
  return line.find_first_not_of(" \t") == std::string_view::npos;
}

bool ParseUnsigned(std::string_view token, std::uint64_t* value) {
  return ParseWhole(token, value);
}
bool ParseSigned(std::string_view token, std::int64_t* value) { return ParseWhole(token, value); }
bool ParseFloat(std::string_view token, float* value) { return ParseWhole(token, value); }
bool ParseDouble(std::string_view token, double* value) { return ParseWhole(token, value); }

std::string Quote(std::string_view token) {
  constexpr std::size_t kMax = 32;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kMax) out += "...";
  out += "'";
  return out;
}

}  // namespace affordance::core::io
