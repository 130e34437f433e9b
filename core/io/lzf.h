#pragma once
// LZF, the byte format of liblzf that PCD binary_compressed uses. A control byte c < 32 starts a
// literal run of c+1 bytes; otherwise len = c>>5 (7 means "add the next byte"), and the match
// copies len+2 bytes from ((c & 31) << 8 | next byte) + 1 bytes back in the output.
#include <cstddef>
#include <string>
#include <string_view>

#include "core/status.h"

namespace affordance::core::io {

// The largest ratio of output to input bytes LZF can reach: a 3-byte back reference copies at
// most 264 bytes (len 7 + 255 + 2). Decoders bound their allocation by it.
inline constexpr std::size_t kLzfMaxExpansion = 88;

// Decompresses `in` into out[0, out_capacity). Returns the number of bytes written, or
// InvalidArgument naming the defect (truncated run, reference before the start, output overflow).
// Never reads or writes outside the given ranges.
StatusOr<std::size_t> LzfDecompress(std::string_view in, char* out, std::size_t out_capacity);

// Compresses any input (worst case: size + size/32 + 1 bytes); LzfDecompress inverts it.
std::string LzfCompress(std::string_view in);

}  // namespace affordance::core::io
