#pragma once
// Typed scalars of PCD fields and PLY properties: binary loads (any byte order, unaligned) and
// strict ascii parsing, both yielding the numeric value and the raw bit pattern.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace affordance::core::io {

enum class ScalarKind : std::uint8_t { kFloat, kUnsigned, kSigned };

struct ScalarType {
  ScalarKind kind = ScalarKind::kFloat;
  std::uint8_t size = 4;  // bytes: 1, 2, 4 or 8 (floats: 4 or 8)
};

inline bool IsFloat32(ScalarType t) { return t.kind == ScalarKind::kFloat && t.size == 4; }
inline bool IsFloat64(ScalarType t) { return t.kind == ScalarKind::kFloat && t.size == 8; }
inline bool IsInteger(ScalarType t) { return t.kind != ScalarKind::kFloat; }

struct ScalarValue {
  double number = 0;         // the value (integers above 2^53 rounded)
  std::uint64_t bits = 0;    // the stored bit pattern, zero-extended (e.g. a float-packed rgb)
  std::int64_t integer = 0;  // integers only: exact value (uint64 above INT64_MAX saturates)
};

// Reads t.size bytes at p.
ScalarValue LoadScalar(const char* p, ScalarType t, bool big_endian);
// Parses a whole token as a value of type t: floats via from_chars ("nan"/"inf" accepted), integers
// range-checked against t.size. False on garbage or out-of-range values.
bool ParseScalar(std::string_view token, ScalarType t, ScalarValue* value);

}  // namespace affordance::core::io
