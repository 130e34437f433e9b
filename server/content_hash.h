#pragma once
// The content hash an instance keeps of the cloud it was taught from (InstanceSummary.
// content_sha256): SHA-256 in lower-case hex, so that `sha256sum FILE` reproduces it.
#include <string>
#include <string_view>

#include "affordance/v1/affordance.pb.h"

namespace affordance::server {

std::string Sha256Hex(std::string_view bytes);
// A file upload: the file's bytes; a raw upload: its serialized message.
std::string ContentSha256(const v1::Cloud& cloud);
// The hash of a file's bytes (as `sha256sum`); "" when it cannot be read.
std::string FileSha256(const std::string& path);

}  // namespace affordance::server
