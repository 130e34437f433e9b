#include "core/eval/manifest.h"

#include <algorithm>
#include <fstream>

namespace affordance::core {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(Trim(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(Trim(field));
  return fields;
}

StatusOr<std::vector<ManifestEntry>> ReadManifest(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) return NotFound("cannot open manifest " + csv_path);
  std::string line;
  if (!std::getline(in, line)) return InvalidArgument("manifest " + csv_path + " is empty");
  const std::vector<std::string> header = SplitCsvLine(line);
  const auto file_col = std::find(header.begin(), header.end(), "file") - header.begin();
  const auto label_col = std::find(header.begin(), header.end(), "label") - header.begin();
  if (file_col == static_cast<long>(header.size()) || label_col == static_cast<long>(header.size()))
    return InvalidArgument("manifest " + csv_path + " needs a header with `file` and `label`");
  const std::string base = DirectoryOf(csv_path);
  std::vector<ManifestEntry> entries;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (Trim(line).empty()) continue;
    const std::vector<std::string> fields = SplitCsvLine(line);
    if (static_cast<long>(fields.size()) <= std::max(file_col, label_col))
      return InvalidArgument("manifest " + csv_path + " line " + std::to_string(line_number) +
                             ": too few columns");
    ManifestEntry entry;
    const std::string& file = fields[file_col];
    if (file.empty())
      return InvalidArgument("manifest " + csv_path + " line " + std::to_string(line_number) +
                             ": empty file");
    entry.path = file.front() == '/' ? file : base + "/" + file;
    std::string labels = fields[label_col];
    std::size_t start = 0;
    while (start <= labels.size()) {
      const std::size_t end = std::min(labels.find(';', start), labels.size());
      const std::string label = Trim(labels.substr(start, end - start));
      if (!label.empty()) entry.labels.push_back(label);
      start = end + 1;
    }
    if (entry.labels.empty()) continue;  // unlabelled rows are skipped
    std::sort(entry.labels.begin(), entry.labels.end());
    entry.labels.erase(std::unique(entry.labels.begin(), entry.labels.end()), entry.labels.end());
    entries.push_back(std::move(entry));
  }
  return entries;
}

}  // namespace affordance::core
