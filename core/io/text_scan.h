#pragma once
// Strict text scanning shared by the PCD and PLY readers: lines, whitespace tokens and numbers that
// must consume the whole token (std::from_chars: no locale, no leading '+' or blanks, no junk).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace affordance::core::io {

// The line starting at *pos, without its "\n" (or "\r\n"); advances *pos past the newline.
std::string_view NextLine(std::string_view text, std::size_t* pos);
// Splits on spaces and tabs into *tokens (cleared first, so one vector serves every line).
void SplitTokens(std::string_view line, std::vector<std::string_view>* tokens);
// True when the line holds only blanks.
bool IsBlank(std::string_view line);

bool ParseUnsigned(std::string_view token, std::uint64_t* value);
bool ParseSigned(std::string_view token, std::int64_t* value);
bool ParseFloat(std::string_view token, float* value);
bool ParseDouble(std::string_view token, double* value);

// Overflow-checked arithmetic on sizes read from untrusted headers.
inline bool CheckedMul(std::uint64_t a, std::uint64_t b, std::uint64_t* out) {
  return !__builtin_mul_overflow(a, b, out);
}
inline bool CheckedAdd(std::uint64_t a, std::uint64_t b, std::uint64_t* out) {
  return !__builtin_add_overflow(a, b, out);
}

// 'token' for an error message: at most 32 characters, non-printable bytes shown as '?'.
std::string Quote(std::string_view token);

}  // namespace affordance::core::io
