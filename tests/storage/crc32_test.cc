// storage/crc32 against the standard check value and against zlib's crc32 (the reference).
#include "storage/crc32.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <random>
#include <string>

namespace affordance::storage {
namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(Crc32(std::string_view("123456789")), 0xCBF43926u);
  EXPECT_EQ(Crc32(std::string_view()), 0u);
}

TEST(Crc32, MatchesZlibOnRandomData) {
  std::mt19937 rng(7);
  for (std::size_t size : {1u, 3u, 7u, 8u, 9u, 15u, 64u, 1000u, 65537u}) {
    std::string data(size, '\0');
    for (char& c : data) c = static_cast<char>(rng());
    const auto reference = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
    EXPECT_EQ(Crc32(data), reference) << "size " << size;
  }
}

TEST(Crc32, ContinuesARunningChecksum) {
  const std::string a = "instance-based ", b = "learning of affordances";
  EXPECT_EQ(Crc32(b, Crc32(a)), Crc32(a + b));
}

}  // namespace
}  // namespace affordance::storage
