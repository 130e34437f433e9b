#pragma once
// Teaching manifests for the daemon's seeding and `affordance import`: the core's one manifest
// reader (core/io/manifest.h documents its rules), under the names config/ has always offered.
#include <string>
#include <vector>

#include "core/io/manifest.h"

namespace affordance::config {

using ManifestEntry = core::ManifestEntry;

// Manifest text; `base_dir` resolves relative paths.
inline core::StatusOr<std::vector<ManifestEntry>> ParseManifest(const std::string& text,
                                                                const std::string& base_dir) {
  return core::ParseManifest(text, base_dir);
}
// The file at `path`, relative paths resolved against its folder.
inline core::StatusOr<std::vector<ManifestEntry>> ReadManifestFile(const std::string& path) {
  return core::ReadManifest(path);
}

}  // namespace affordance::config
