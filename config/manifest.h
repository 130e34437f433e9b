#pragma once
// Teaching manifests: CSV with a header line "file,label" (extra columns ignored; "path" for
// file and "labels", "affordance" or "affordances" for label are recognised too, in any case),
// one object per line; without a recognised header the first line is data as file,label. `label`
// may hold several affordances separated by ';'. Relative file paths are relative to the manifest's
// directory. Used by the daemon's seeding and by `affordance import`.
#include <string>
#include <vector>

#include "core/status.h"

namespace affordance::config {

struct ManifestEntry {
  std::string file;                 // resolved path
  std::vector<std::string> labels;  // at least one
  int line = 0;                     // 1-based line in the manifest, for messages
};

// Parses manifest text; `base_dir` resolves relative paths. InvalidArgument names the line of
// the first malformed entry (missing file or label column).
core::StatusOr<std::vector<ManifestEntry>> ParseManifest(const std::string& text,
                                                         const std::string& base_dir);
// Reads the file then ParseManifest with its directory. NotFound when unreadable;
// InvalidArgument for a directory or a manifest without entries (e.g. a header only).
core::StatusOr<std::vector<ManifestEntry>> ReadManifestFile(const std::string& path);

}  // namespace affordance::config
