#include "core/scene/png_encoder.h"

#include <zlib.h>

namespace affordance::core {
namespace {

void PutU32(std::string* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out->push_back(static_cast<char>((v >> shift) & 0xff));
}

// Length, type, data, CRC-32 over type and data.
void PutChunk(std::string* out, const char type[4], const std::string& data) {
  PutU32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out->append(body);
  PutU32(out, static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(body.data()),
                                               static_cast<uInt>(body.size()))));
}

}  // namespace

StatusOr<std::string> EncodePng(std::uint32_t width, std::uint32_t height,
                                const std::vector<std::uint8_t>& rgb) {
  constexpr std::uint32_t kMaxSide = 1u << 14;
  if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide) {
    return InvalidArgument("PNG dimensions must be in 1.." + std::to_string(kMaxSide));
  }
  const std::size_t row = std::size_t{width} * 3;
  if (rgb.size() != row * height) return InvalidArgument("PNG pixel buffer size mismatch");
  std::string raw;  // each scanline: filter byte 0 (None), then its pixels
  raw.reserve((row + 1) * height);
  for (std::uint32_t y = 0; y < height; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(rgb.data() + y * row), row);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&packed[0]), &packed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                6) != Z_OK) {
    return Internal("zlib compress2 failed");
  }
  packed.resize(packed_size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  PutU32(&ihdr, width);
  PutU32(&ihdr, height);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // depth 8, RGB, deflate, filter 0, no interlace
  PutChunk(&png, "IHDR", ihdr);
  PutChunk(&png, "IDAT", packed);
  PutChunk(&png, "IEND", std::string());
  return png;
}

}  // namespace affordance::core
