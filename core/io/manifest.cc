#include "core/io/manifest.h"

#include <algorithm>

#include "core/io/csv_table.h"
#include "core/learning/label_rule.h"

namespace affordance::core {
namespace {

StatusOr<std::vector<ManifestEntry>> EntriesOf(const CsvTable& table, const std::string& folder) {
  int file = table.Column({"file", "path"});
  int label = table.Column({"label", "labels", "affordance", "affordances"});
  std::vector<const CsvTable::Row*> rows;
  if (file >= 0) {
    if (label < 0) return table.Error(table.header.line, "the header names no label column");
  } else {  // no header: the first line is an entry
    file = 0;
    label = 1;
    rows.push_back(&table.header);
  }
  for (const CsvTable::Row& row : table.rows) rows.push_back(&row);
  std::vector<ManifestEntry> entries;
  for (const CsvTable::Row* row : rows) {
    if (static_cast<int>(row->fields.size()) <= std::max(file, label))
      return table.Error(row->line, "expected file,label (too few columns)");
    if (row->fields[file].empty()) return table.Error(row->line, "no file");
    ManifestEntry entry;
    entry.line = row->line;
    entry.file = folder.empty() ? row->fields[file] : ResolveAgainst(folder, row->fields[file]);
    StatusOr<std::vector<std::string>> labels = ParseLabelList(row->fields[label]);
    if (!labels.ok()) return table.Error(row->line, labels.status().message());
    if (labels->empty()) continue;  // an unlabelled object
    entry.labels = std::move(labels).value();
    entries.push_back(std::move(entry));
  }
  if (entries.empty()) {
    return InvalidArgument(table.name +
                           ": no entries (a header \"file,label\" and one line per labelled "
                           "object are expected)");
  }
  return entries;
}

}  // namespace

StatusOr<std::vector<ManifestEntry>> ParseManifest(std::string_view text, const std::string& folder,
                                                   const std::string& name) {
  AFF_ASSIGN_OR_RETURN(const CsvTable table, ParseCsvTable(text, name));
  return EntriesOf(table, folder);
}

StatusOr<std::vector<ManifestEntry>> ReadManifest(const std::string& path) {
  AFF_ASSIGN_OR_RETURN(const CsvTable table, ReadCsvTable(path));
  return EntriesOf(table, FolderOf(path));
}

}  // namespace affordance::core
