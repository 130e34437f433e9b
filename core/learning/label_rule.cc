#include "core/learning/label_rule.h"

#include <algorithm>

#include "core/util/printable.h"

namespace affordance::core {
namespace {

std::string_view TrimBlanks(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

}  // namespace

bool IsLabelCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.' || c == ':';
}

Status CheckLabelSyntax(std::string_view label) {
  if (label.empty()) return InvalidArgument("labels must not be empty");
  if (!std::all_of(label.begin(), label.end(), IsLabelCharacter)) {
    return InvalidArgument("label '" + Printable(label, 64) +
                           "' has characters outside [A-Za-z0-9_.:-]");
  }
  return Status::Ok();
}

StatusOr<std::vector<std::string>> ParseLabelList(std::string_view field) {
  std::vector<std::string> labels;
  if (TrimBlanks(field).empty()) return labels;
  std::size_t start = 0;
  while (start <= field.size()) {
    const std::size_t end = std::min(field.find(';', start), field.size());
    const std::string_view label = TrimBlanks(field.substr(start, end - start));
    if (!label.empty()) {
      AFF_RETURN_IF_ERROR(CheckLabelSyntax(label));
      labels.emplace_back(label);
    }
    start = end + 1;
  }
  if (labels.empty()) return InvalidArgument("no label in '" + Printable(field, 64) + "'");
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  return labels;
}

}  // namespace affordance::core
