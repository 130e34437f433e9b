#pragma once
// Labelled-cloud manifests: CSV with a header holding at least `file` and `label` columns (others
// ignored); paths relative to the manifest; `label` may hold several labels separated by ';';
// rows with an empty label are skipped. Quoted fields ("a,b") are supported.
#include <string>
#include <vector>

#include "core/status.h"

namespace affordance::core {

struct ManifestEntry {
  std::string path;                 // resolved against the manifest's directory
  std::vector<std::string> labels;  // sorted, unique
};

StatusOr<std::vector<ManifestEntry>> ReadManifest(const std::string& csv_path);
// Splits a CSV line into fields (RFC 4180 quoting). Exposed for tests.
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace affordance::core
