#include "core/io/scalar.h"

#include <cstring>
#include <limits>

#include "core/io/text_scan.h"

namespace affordance::core::io {
namespace {

std::uint64_t LoadBits(const char* p, std::size_t size, bool big_endian) {
  unsigned char bytes[8];
  std::memcpy(bytes, p, size);
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const std::size_t shift = big_endian ? (size - 1 - i) * 8 : i * 8;
    bits |= static_cast<std::uint64_t>(bytes[i]) << shift;
  }
  return bits;
}

std::int64_t SignExtend(std::uint64_t bits, std::size_t size) {
  if (size == 8) return static_cast<std::int64_t>(bits);
  const std::uint64_t sign = std::uint64_t{1} << (size * 8 - 1);
  return static_cast<std::int64_t>((bits ^ sign) - sign);
}

}  // namespace

ScalarValue LoadScalar(const char* p, ScalarType t, bool big_endian) {
  ScalarValue v;
  v.bits = LoadBits(p, t.size, big_endian);
  switch (t.kind) {
    case ScalarKind::kFloat:
      if (t.size == 4) {
        const auto b32 = static_cast<std::uint32_t>(v.bits);
        float f;
        std::memcpy(&f, &b32, 4);
        v.number = f;
      } else {
        double d;
        std::memcpy(&d, &v.bits, 8);
        v.number = d;
      }
      break;
    case ScalarKind::kUnsigned:
      v.integer = v.bits > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                      ? std::numeric_limits<std::int64_t>::max()
                      : static_cast<std::int64_t>(v.bits);
      v.number = static_cast<double>(v.bits);
      break;
    case ScalarKind::kSigned:
      v.integer = SignExtend(v.bits, t.size);
      v.number = static_cast<double>(v.integer);
      break;
  }
  return v;
}

bool ParseScalar(std::string_view token, ScalarType t, ScalarValue* value) {
  switch (t.kind) {
    case ScalarKind::kFloat:
      if (t.size == 4) {
        float f;
        if (!ParseFloat(token, &f)) return false;
        std::uint32_t b32;
        std::memcpy(&b32, &f, 4);
        value->number = f;
        value->bits = b32;
      } else {
        double d;
        if (!ParseDouble(token, &d)) return false;
        value->number = d;
        std::memcpy(&value->bits, &d, 8);
      }
      return true;
    case ScalarKind::kUnsigned: {
      std::uint64_t u;
      if (!ParseUnsigned(token, &u)) return false;
      if (t.size < 8 && u >> (t.size * 8) != 0) return false;
      value->bits = u;
      value->number = static_cast<double>(u);
      value->integer = u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                           ? std::numeric_limits<std::int64_t>::max()
                           : static_cast<std::int64_t>(u);
      return true;
    }
    case ScalarKind::kSigned: {
      std::int64_t s;
      if (!ParseSigned(token, &s)) return false;
      if (t.size < 8) {
        const std::int64_t limit = std::int64_t{1} << (t.size * 8 - 1);
        if (s < -limit || s >= limit) return false;
      }
      value->integer = s;
      value->number = static_cast<double>(s);
      const std::uint64_t mask =
          t.size == 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (t.size * 8)) - 1;
      value->bits = static_cast<std::uint64_t>(s) & mask;
      return true;
    }
  }
  return false;
}

}  // namespace affordance::core::io
