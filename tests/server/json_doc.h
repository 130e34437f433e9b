#pragma once
// Test helper: the JSON examples of docs/CLI.md (fenced blocks "```json NAME") and the comparison
// of a documented example's shape with a real answer's: keys and value kinds, recursively
// (arrays by their first element, numbers as one kind, `label_counts` as a map of labels).
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace affordance::testing {

nlohmann::json Shape(const nlohmann::json& value);
// "" when equal, else each difference ("forget.dry_run documented, absent; ").
std::string ShapeDiff(const nlohmann::json& doc, const nlohmann::json& actual,
                      const std::string& path);
// NAME -> parsed example, for every ```json NAME block of the markdown file.
std::map<std::string, nlohmann::json> DocumentedExamples(const std::string& markdown_path);

}  // namespace affordance::testing
