#include "config/manifest.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace affordance::config {
namespace {

std::string Trim(std::string s) {
  const char* ws = " \t\r\n";
  s.erase(0, s.find_first_not_of(ws));
  const auto end = s.find_last_not_of(ws);
  s.erase(end == std::string::npos ? 0 : end + 1);
  return s;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(Trim(item));
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

// Index of the first column named one of `names` (case-insensitive), or -1.
int FindColumn(const std::vector<std::string>& columns, std::initializer_list<const char*> names) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::string lower = columns[i];
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const char* name : names) {
      if (lower == name) return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace

core::StatusOr<std::vector<ManifestEntry>> ParseManifest(const std::string& text,
                                                         const std::string& base_dir) {
  std::vector<ManifestEntry> entries;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  int file_column = 0;
  int label_column = 1;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> columns = Split(line, ',');
    if (!header_seen) {
      header_seen = true;
      const int file_at = FindColumn(columns, {"file", "path"});
      const int label_at = FindColumn(columns, {"label", "labels", "affordance", "affordances"});
      if (file_at >= 0 && label_at >= 0) {
        file_column = file_at;
        label_column = label_at;
        continue;
      }
      // No header: the first line is data in the default column order.
    }
    const int needed = std::max(file_column, label_column);
    if (static_cast<int>(columns.size()) <= needed || columns[file_column].empty()) {
      return core::InvalidArgument("manifest line " + std::to_string(number) +
                                   ": expected file,label");
    }
    ManifestEntry entry;
    entry.line = number;
    std::filesystem::path file(columns[file_column]);
    entry.file = (file.is_absolute() || base_dir.empty())
                     ? file.string()
                     : (std::filesystem::path(base_dir) / file).lexically_normal().string();
    for (const std::string& label : Split(columns[label_column], ';')) {
      if (!label.empty()) entry.labels.push_back(label);
    }
    if (entry.labels.empty()) {
      return core::InvalidArgument("manifest line " + std::to_string(number) + ": no label");
    }
    entries.push_back(std::move(entry));
  }
  return entries;
}

core::StatusOr<std::vector<ManifestEntry>> ReadManifestFile(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return core::InvalidArgument(path + " is a directory; give the manifest CSV file in it");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound("cannot read manifest " + path);
  std::ostringstream text;
  text << in.rdbuf();
  std::string base = std::filesystem::path(path).parent_path().string();
  if (base.empty()) base = ".";
  auto entries = ParseManifest(text.str(), base);
  if (!entries.ok()) {
    return core::Status(entries.status().code(), path + ": " + entries.status().message());
  }
  if (entries->empty()) {
    return core::InvalidArgument(path +
                                 ": no entries (a header \"file,label\" and one line "
                                 "per object are expected)");
  }
  return entries;
}

}  // namespace affordance::config
