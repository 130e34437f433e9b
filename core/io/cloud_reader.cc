// Format sniffing and bounded file reading; the parsers live in pcd_reader.cc and ply_reader.cc.
#include "core/io/cloud_reader.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace affordance::core {

StatusOr<Cloud> ReadCloud(std::string_view bytes, const ReadLimits& limits) {
  if (bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n") {
    return ReadPly(bytes, limits);
  }
  return ReadPcd(bytes, limits);
}

StatusOr<Cloud> ReadCloudFile(const std::string& path, const ReadLimits& limits) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) return NotFound("cannot open '" + path + "': " + std::strerror(errno));
  // Read in chunks up to max_bytes + 1 (works for pipes too, where the size is unknown up front).
  std::string bytes;
  constexpr std::size_t kChunk = 1 << 20;
  while (true) {
    const std::size_t room = limits.max_bytes + 1 - bytes.size();
    if (room == 0) break;
    const std::size_t want = room < kChunk ? room : kChunk;
    const std::size_t old = bytes.size();
    bytes.resize(old + want);
    const std::size_t got = std::fread(bytes.data() + old, 1, want, file.get());
    bytes.resize(old + got);
    if (got < want) break;
  }
  if (std::ferror(file.get())) {
    return InvalidArgument("cannot read '" + path + "': " + std::strerror(errno));
  }
  if (bytes.size() > limits.max_bytes) {
    return ResourceExhausted("'" + path + "' is larger than the limit of " +
                             std::to_string(limits.max_bytes) + " bytes");
  }
  return ReadCloud(bytes, limits);
}

}  // namespace affordance::core
