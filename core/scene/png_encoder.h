#pragma once
// Minimal PNG encoder: 8-bit RGB, no interlace, filter type 0, one zlib-compressed IDAT chunk
// (ISO/IEC 15948: signature, IHDR, IDAT, IEND; every chunk with its CRC-32).
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace affordance::core {

// rgb: width*height*3 bytes, row-major from the top-left. InvalidArgument for a size mismatch or
// a zero/oversized dimension; Internal if zlib fails.
StatusOr<std::string> EncodePng(std::uint32_t width, std::uint32_t height,
                                const std::vector<std::uint8_t>& rgb);

}  // namespace affordance::core
