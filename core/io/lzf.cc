#include "core/io/lzf.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace affordance::core::io {
namespace {

constexpr std::size_t kMaxLiteral = 32;      // control byte 0..31
constexpr std::size_t kMaxOffset = 1 << 13;  // 13-bit back-reference distance (minus one)
constexpr std::size_t kMinMatch = 3;
constexpr std::size_t kMaxMatch = 7 + 255 + 2;  // 264
constexpr int kHashBits = 14;

std::uint32_t Hash3(const unsigned char* p) {
  const std::uint32_t v = (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
  return (v * 2654435761u) >> (32 - kHashBits);
}

void AppendLiterals(std::string_view in, std::size_t begin, std::size_t end, std::string* out) {
  while (begin < end) {
    const std::size_t run = std::min(kMaxLiteral, end - begin);
    out->push_back(static_cast<char>(run - 1));
    out->append(in.data() + begin, run);
    begin += run;
  }
}

// Writes dst[k] = dst[k - back] for k in [0, len): a back-reference, which overlaps its own
// output when back < len. Bytes of dst past len but below room may be overwritten (they are
// written later); nothing at or past room is.
void CopyMatch(char* dst, std::size_t back, std::size_t len, std::size_t room) {
  constexpr std::size_t kWord = 8;
  if (back >= kWord && len + kWord <= room) {
    // Each word reads bytes at least a word behind the one it writes: all of them final.
    for (std::size_t k = 0; k < len; k += kWord) std::memcpy(dst + k, dst + k - back, kWord);
    return;
  }
  // The first period, then doubling copies of the periodic prefix (its length a multiple of
  // back, so the copy continues the period).
  std::size_t done = std::min(back, len);
  std::memcpy(dst, dst - back, done);
  while (done < len) {
    const std::size_t chunk = std::min(done, len - done);
    std::memcpy(dst + done, dst, chunk);
    done += chunk;
  }
}

}  // namespace

StatusOr<std::size_t> LzfDecompress(std::string_view in, char* out, std::size_t out_capacity) {
  const auto* ip = reinterpret_cast<const unsigned char*>(in.data());
  const std::size_t in_size = in.size();
  std::size_t i = 0;
  std::size_t o = 0;
  while (i < in_size) {
    const unsigned ctrl = ip[i++];
    if (ctrl < kMaxLiteral) {
      const std::size_t run = ctrl + 1;
      if (run > in_size - i) return InvalidArgument("LZF: literal run past the end of the input");
      if (run > out_capacity - o) return InvalidArgument("LZF: output exceeds the expected size");
      if (kMaxLiteral <= in_size - i && kMaxLiteral <= out_capacity - o) {
        std::memcpy(out + o, ip + i, kMaxLiteral);  // fixed size: a few vector moves
      } else {
        std::memcpy(out + o, ip + i, run);
      }
      i += run;
      o += run;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (i >= in_size) return InvalidArgument("LZF: truncated match length");
      len += ip[i++];
    }
    if (i >= in_size) return InvalidArgument("LZF: truncated match offset");
    const std::size_t back = ((std::size_t{ctrl} & 0x1f) << 8) + ip[i++] + 1;
    len += 2;
    if (back > o) return InvalidArgument("LZF: back-reference before the start of the output");
    if (len > out_capacity - o) return InvalidArgument("LZF: output exceeds the expected size");
    CopyMatch(out + o, back, len, out_capacity - o);
    o += len;
  }
  return o;
}

std::string LzfCompress(std::string_view in) {
  std::string out;
  out.reserve(in.size() + in.size() / kMaxLiteral + 16);
  const auto* p = reinterpret_cast<const unsigned char*>(in.data());
  const std::size_t n = in.size();
  std::vector<std::uint32_t> table(std::size_t{1} << kHashBits, 0);  // position + 1; 0 = empty
  std::size_t anchor = 0;                                            // first byte not yet emitted
  std::size_t i = 0;
  while (i + kMinMatch <= n) {
    const std::uint32_t h = Hash3(p + i);
    const std::size_t candidate = table[h];
    table[h] = static_cast<std::uint32_t>(i + 1);
    if (candidate != 0 && i - candidate < kMaxOffset &&
        std::memcmp(p + candidate - 1, p + i, kMinMatch) == 0) {
      const std::size_t ref = candidate - 1;
      const std::size_t max_len = std::min(kMaxMatch, n - i);
      std::size_t len = kMinMatch;
      while (len < max_len && p[ref + len] == p[i + len]) ++len;
      AppendLiterals(in, anchor, i, &out);
      const std::size_t offset = i - ref - 1;
      const std::size_t code = len - 2;
      if (code < 7) {
        out.push_back(static_cast<char>((code << 5) | (offset >> 8)));
      } else {
        out.push_back(static_cast<char>((7 << 5) | (offset >> 8)));
        out.push_back(static_cast<char>(code - 7));
      }
      out.push_back(static_cast<char>(offset & 0xff));
      i += len;
      anchor = i;
      if (i + kMinMatch <= n) table[Hash3(p + i - 1)] = static_cast<std::uint32_t>(i);  // i-1, +1
    } else {
      ++i;
    }
  }
  AppendLiterals(in, anchor, n, &out);
  return out;
}

}  // namespace affordance::core::io
