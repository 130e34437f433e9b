#pragma once
// Manifests of labelled clouds or meshes: the one reader behind the daemon's seeding,
// `affordance import` and every evaluation. The rules:
// - a CSV table (core/io/csv_table.h: quoting, '#' comment lines, blank lines skipped);
// - the first line is a header when it names a file column ("file" or "path") and then must name
//   a label column ("label", "labels", "affordance" or "affordances"; names in any case, other
//   columns ignored); otherwise it is the first entry, in the order file,label;
// - a file path relative to the manifest resolves against the manifest's folder;
// - a label field is a label list of the daemon's label syntax (core/learning/label_rule.h:
//   [A-Za-z0-9_.:-], ';' between labels, kept sorted and unique); a row whose label field is
//   empty is an unlabelled object and is skipped;
// - errors are InvalidArgument "MANIFEST line N: ..." for a row without a file, too few columns
//   or a bad label, and for a manifest with no labelled entry; NotFound when it cannot be read.
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace affordance::core {

struct ManifestEntry {
  std::string file;                 // resolved against the manifest's folder
  std::vector<std::string> labels;  // at least one; sorted, unique
  int line = 0;                     // 1-based line in the manifest, for messages
};

// Manifest text; relative paths resolve against `folder` (kept as given when empty); `name`
// (the manifest, for messages).
StatusOr<std::vector<ManifestEntry>> ParseManifest(std::string_view text, const std::string& folder,
                                                   const std::string& name = "manifest");
// The file at `path`, its paths resolved against its folder.
StatusOr<std::vector<ManifestEntry>> ReadManifest(const std::string& path);

}  // namespace affordance::core
