#pragma once
// The content hash of an upload (engine/sha256.h): a file upload hashes the file's bytes, so that
// `sha256sum FILE` reproduces it; a raw upload hashes its serialized message.
#include <string>

#include "affordance/v1/affordance.pb.h"

namespace affordance::server {

std::string ContentSha256(const v1::Cloud& cloud);

}  // namespace affordance::server
