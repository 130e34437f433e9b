#include "config/manifest.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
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
      const auto file_it = std::find(columns.begin(), columns.end(), "file");
      const auto label_it = std::find(columns.begin(), columns.end(), "label");
      if (file_it != columns.end() && label_it != columns.end()) {
        file_column = static_cast<int>(file_it - columns.begin());
        label_column = static_cast<int>(label_it - columns.begin());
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
  return entries;
}

}  // namespace affordance::config
