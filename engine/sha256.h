#pragma once
// The content hash an instance keeps of what it was taught from (InstanceMetadata::
// content_sha256): SHA-256 in lower-case hex, so that `sha256sum FILE` reproduces it.
#include <string>
#include <string_view>

namespace affordance::engine {

std::string Sha256Hex(std::string_view bytes);
// The hash of a file's bytes (as `sha256sum`); "" when it cannot be read.
std::string FileSha256(const std::string& path);

}  // namespace affordance::engine
