#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF): the
// checksum of zlib, PNG and gzip. Check value: Crc32("123456789") == 0xCBF43926.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace affordance::storage {

// Continues a running CRC: Crc32(b, Crc32(a)) == Crc32(a + b). Start with crc = 0.
std::uint32_t Crc32(const void* data, std::size_t size, std::uint32_t crc = 0);
inline std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc = 0) {
  return Crc32(bytes.data(), bytes.size(), crc);
}

}  // namespace affordance::storage
