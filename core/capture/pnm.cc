#include "core/capture/pnm.h"

#include <cctype>
#include <fstream>
#include <iterator>

namespace affordance::core {
namespace {

struct PnmHeader {
  std::uint32_t width = 0, height = 0, maxval = 0;
  std::size_t data_offset = 0;
};

// Skips whitespace and '#' comments, then reads a decimal number.
bool ReadNumber(std::string_view bytes, std::size_t* pos, std::uint32_t* out) {
  std::size_t p = *pos;
  while (p < bytes.size()) {
    if (bytes[p] == '#') {
      while (p < bytes.size() && bytes[p] != '\n') ++p;
    } else if (std::isspace(static_cast<unsigned char>(bytes[p]))) {
      ++p;
    } else {
      break;
    }
  }
  std::uint64_t value = 0;
  const std::size_t start = p;
  while (p < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[p])) && p - start < 10) {
    value = value * 10 + static_cast<std::uint64_t>(bytes[p] - '0');
    ++p;
  }
  if (p == start || value > 0xffffffffu) return false;
  *out = static_cast<std::uint32_t>(value);
  *pos = p;
  return true;
}

StatusOr<PnmHeader> ParseHeader(std::string_view bytes, std::string_view magic) {
  if (bytes.substr(0, 2) != magic) {
    return InvalidArgument("not a " + std::string(magic) + " image (bad magic)");
  }
  PnmHeader h;
  std::size_t pos = 2;
  if (!ReadNumber(bytes, &pos, &h.width) || !ReadNumber(bytes, &pos, &h.height) ||
      !ReadNumber(bytes, &pos, &h.maxval)) {
    return InvalidArgument("malformed PNM header");
  }
  if (pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[pos]))) {
    return InvalidArgument("PNM header is not followed by a single whitespace");
  }
  h.data_offset = pos + 1;
  if (h.width == 0 || h.height == 0 || h.width > kMaxPnmSide || h.height > kMaxPnmSide) {
    return InvalidArgument("PNM size " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                           " out of range");
  }
  if (h.maxval == 0 || h.maxval > 65535) return InvalidArgument("PNM maxval out of range");
  return h;
}

Status CheckPayload(std::string_view bytes, const PnmHeader& h, std::size_t sample_bytes,
                    std::size_t channels) {
  const std::size_t needed = std::size_t{h.width} * h.height * channels * sample_bytes;
  if (bytes.size() - h.data_offset < needed) {
    return InvalidArgument(
        "PNM payload truncated: " + std::to_string(bytes.size() - h.data_offset) + " bytes for " +
        std::to_string(needed));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<GrayImage16> ParsePgm16(std::string_view bytes) {
  AFF_ASSIGN_OR_RETURN(const PnmHeader h, ParseHeader(bytes, "P5"));
  const std::size_t sample_bytes = h.maxval > 255 ? 2 : 1;
  AFF_RETURN_IF_ERROR(CheckPayload(bytes, h, sample_bytes, 1));
  GrayImage16 image;
  image.width = h.width;
  image.height = h.height;
  image.pixels.resize(std::size_t{h.width} * h.height);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + h.data_offset);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] = sample_bytes == 2
                          ? static_cast<std::uint16_t>(data[2 * i] | (data[2 * i + 1] << 8))
                          : static_cast<std::uint16_t>(data[i]);
  }
  return image;
}

StatusOr<RgbImage8> ParsePpm8(std::string_view bytes) {
  AFF_ASSIGN_OR_RETURN(const PnmHeader h, ParseHeader(bytes, "P6"));
  if (h.maxval > 255) return InvalidArgument("only 8-bit PPM is supported");
  AFF_RETURN_IF_ERROR(CheckPayload(bytes, h, 1, 3));
  RgbImage8 image;
  image.width = h.width;
  image.height = h.height;
  const char* data = bytes.data() + h.data_offset;
  image.pixels.assign(data, data + std::size_t{h.width} * h.height * 3);
  return image;
}

StatusOr<std::string> ReadFileBytes(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return NotFound("cannot open " + path);
  const std::streamoff size = in.tellg();
  if (size < 0) return NotFound("cannot read " + path);
  if (static_cast<std::size_t>(size) > max_bytes) {
    return ResourceExhausted(path + " is larger than " + std::to_string(max_bytes) + " bytes");
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) return NotFound("cannot read " + path);
  return bytes;
}

}  // namespace affordance::core
