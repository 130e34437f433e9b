#include "core/io/csv_table.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace affordance::core {
namespace {

std::string Trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string_view::npos) return "";
  return std::string(s.substr(begin, s.find_last_not_of(" \t\r\n") - begin + 1));
}

bool SameIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

// Fields of one line; false for an unterminated quote. A quoted part keeps its white space.
bool SplitFields(std::string_view line, std::vector<std::string>* fields) {
  fields->clear();
  std::string field;
  bool quoted = false, had_quotes = false;
  auto finish = [&] {
    fields->push_back(had_quotes ? field : Trim(field));
    field.clear();
    had_quotes = false;
  };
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
    } else if (c == '"' && Trim(field).empty()) {
      quoted = had_quotes = true;
      field.clear();
    } else if (c == ',') {
      finish();
    } else if (!had_quotes || !std::isspace(static_cast<unsigned char>(c))) {
      field += c;
    }
  }
  finish();
  return !quoted;
}

}  // namespace

int CsvTable::Column(std::initializer_list<std::string_view> names) const {
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    for (std::string_view n : names) {
      if (SameIgnoringCase(header.fields[i], n)) return static_cast<int>(i);
    }
  }
  return -1;
}

Status CsvTable::Error(int line, const std::string& what) const {
  return InvalidArgument(name + " line " + std::to_string(line) + ": " + what);
}

StatusOr<CsvTable> ParseCsvTable(std::string_view text, std::string name) {
  CsvTable table;
  table.name = std::move(name);
  bool have_header = false;
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    CsvTable::Row row;
    row.line = number;
    if (!SplitFields(line, &row.fields)) return table.Error(number, "unterminated quote");
    if (have_header) {
      table.rows.push_back(std::move(row));
    } else {
      table.header = std::move(row);
      have_header = true;
    }
  }
  if (!have_header) return InvalidArgument(table.name + " is empty (no header line)");
  return table;
}

StatusOr<CsvTable> ReadCsvTable(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return InvalidArgument(path + " is a directory; give the CSV file in it");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCsvTable(text.str(), path);
}

std::string FolderOf(const std::string& path) {
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return folder.empty() ? "." : folder;
}

std::string ResolveAgainst(const std::string& folder, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || folder.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(folder) / p).lexically_normal().string();
}

}  // namespace affordance::core
