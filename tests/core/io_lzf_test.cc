// LZF: compressor/decompressor round trips on data of every character, and the decompressor's
// bounds checks on corrupt streams.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/io/lzf.h"

namespace affordance::core::io {
namespace {

std::string RandomBytes(std::size_t n, unsigned alphabet, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<unsigned> byte(0, alphabet - 1);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(byte(rng));
  return s;
}

std::string Decompress(const std::string& compressed, std::size_t expected) {
  std::string out(expected, '\0');
  StatusOr<std::size_t> n = LzfDecompress(compressed, out.data(), out.size());
  EXPECT_TRUE(n.ok()) << n.status().ToString();
  if (!n.ok()) return {};
  out.resize(*n);
  return out;
}

TEST(Lzf, RoundTripsEverySmallSize) {
  for (std::size_t n = 0; n < 300; ++n) {
    const std::string input = RandomBytes(n, 4, static_cast<unsigned>(n));
    EXPECT_EQ(Decompress(LzfCompress(input), input.size()), input) << "size " << n;
  }
}

TEST(Lzf, RoundTripsIncompressibleAndRepetitiveData) {
  const std::string noise = RandomBytes(100000, 256, 7);
  const std::string compressed_noise = LzfCompress(noise);
  EXPECT_LE(compressed_noise.size(), noise.size() + noise.size() / 32 + 1);
  EXPECT_EQ(Decompress(compressed_noise, noise.size()), noise);

  const std::string zeros(1 << 20, '\0');  // long overlapping matches
  const std::string compressed_zeros = LzfCompress(zeros);
  EXPECT_LT(compressed_zeros.size(), zeros.size() / 50);
  EXPECT_EQ(Decompress(compressed_zeros, zeros.size()), zeros);

  std::string pattern;  // matches at distances near the 8 KiB window limit
  const std::string block = RandomBytes(8191, 256, 9);
  for (int i = 0; i < 6; ++i) pattern += block + RandomBytes(3, 256, i);
  EXPECT_EQ(Decompress(LzfCompress(pattern), pattern.size()), pattern);
}

struct CorruptCase {
  const char* name;
  std::string stream;
  std::size_t capacity;
  const char* message;
};

TEST(Lzf, RejectsCorruptStreamsWithoutOverrunning) {
  const CorruptCase cases[] = {
      {"literal_past_input",
       std::string("\x05"
                   "ab",
                   3),
       16, "literal run past the end"},
      {"literal_past_output",
       std::string("\x03"
                   "abcd",
                   5),
       2, "output exceeds"},
      {"reference_before_start", std::string("\x20\x00", 2), 16, "back-reference before"},
      {"reference_too_far",
       std::string("\x00"
                   "a"
                   "\x20\x05",
                   4),
       16, "back-reference before"},
      {"match_past_output",
       std::string("\x00"
                   "a"
                   "\xe0\x10\x00",
                   5),
       8, "output exceeds"},
      {"missing_offset",
       std::string("\x00"
                   "a"
                   "\x20",
                   3),
       16, "truncated match offset"},
      {"missing_length",
       std::string("\x00"
                   "a"
                   "\xe0",
                   3),
       16, "truncated match length"},
  };
  for (const CorruptCase& c : cases) {
    std::string out(c.capacity, '\0');
    StatusOr<std::size_t> n = LzfDecompress(c.stream, out.data(), out.size());
    ASSERT_FALSE(n.ok()) << c.name;
    EXPECT_EQ(n.status().code(), StatusCode::kInvalidArgument) << c.name;
    EXPECT_NE(n.status().message().find(c.message), std::string::npos)
        << c.name << ": " << n.status().message();
  }
}

}  // namespace
}  // namespace affordance::core::io
