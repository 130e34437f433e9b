#pragma once
// CSV tables as the project's manifests and label lists are written: one record a line (no line
// break inside a field), fields separated by ',', RFC 4180 quoting ("a,b" is one field, "" a quote
// inside quotes), white space around a field dropped; blank lines and lines whose first non-blank
// character is '#' are comments. The first other line is the header.
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace affordance::core {

struct CsvTable {
  struct Row {
    int line = 0;  // 1-based line in the file
    std::vector<std::string> fields;
  };
  std::string name;  // the file, for messages
  Row header;
  std::vector<Row> rows;

  // Index of the first header column named one of `names` (ASCII case-insensitive), or -1.
  int Column(std::initializer_list<std::string_view> names) const;
  // "NAME line N: what", the form of every error about a row.
  Status Error(int line, const std::string& what) const;
};

// InvalidArgument (naming the line) for an unterminated quote, or for text without a header.
StatusOr<CsvTable> ParseCsvTable(std::string_view text, std::string name);
// ParseCsvTable of a file: NotFound when it cannot be read, InvalidArgument for a directory.
StatusOr<CsvTable> ReadCsvTable(const std::string& path);

// The folder of `path` ("." for a bare name), and `path` resolved against `folder` (absolute
// paths kept; the result lexically normalised).
std::string FolderOf(const std::string& path);
std::string ResolveAgainst(const std::string& folder, const std::string& path);

}  // namespace affordance::core
