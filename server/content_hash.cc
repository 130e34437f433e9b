#include "server/content_hash.h"

#include "engine/sha256.h"

namespace affordance::server {

std::string ContentSha256(const v1::Cloud& cloud) {
  if (cloud.data_case() == v1::Cloud::kFile) return engine::Sha256Hex(cloud.file());
  return engine::Sha256Hex(cloud.SerializeAsString());
}

}  // namespace affordance::server
