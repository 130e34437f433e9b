#pragma once
// Binary PGM (P5) / PPM (P6) images as libfreenect's `record` tool writes them. Note: fakenect
// stores 16-bit PGM samples LITTLE-endian (the host order of the recording machine), unlike the
// Netpbm standard's big-endian; 16-bit samples are read little-endian here. Every header value
// is validated against the payload before anything is allocated.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace affordance::core {

struct GrayImage16 {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint16_t> pixels;  // row-major
};

struct RgbImage8 {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major R,G,B
};

inline constexpr std::uint32_t kMaxPnmSide = 8192;

// P5 with maxval 256..65535 (2 bytes per sample, little-endian) or 1..255 (1 byte).
// InvalidArgument for malformed or truncated input.
StatusOr<GrayImage16> ParsePgm16(std::string_view bytes);
// P6 with maxval 255.
StatusOr<RgbImage8> ParsePpm8(std::string_view bytes);

// Reads a whole file (NotFound when it cannot be opened; at most max_bytes).
StatusOr<std::string> ReadFileBytes(const std::string& path, std::size_t max_bytes = 64u << 20);

}  // namespace affordance::core
