#include "json_doc.h"

#include <sstream>

#include "daemon_process.h"

namespace affordance::testing {

using nlohmann::json;

// Keys and value kinds, recursively (arrays by their first element); numbers are one kind.
// `label_counts` maps labels (data, not keys) to counts: its shape is {"LABEL": "number"}.
json Shape(const json& value) {
  if (value.is_object()) {
    json out = json::object();
    for (const auto& [key, v] : value.items()) {
      out[key] = key == "label_counts" ? json{{"LABEL", "number"}} : Shape(v);
    }
    return out;
  }
  if (value.is_array()) return value.empty() ? json::array() : json::array({Shape(value[0])});
  if (value.is_number()) return "number";
  return value.type_name();
}

// Differences between a documented and an actual shape ("" when equal); an empty array on
// either side matches any array.
std::string ShapeDiff(const json& doc, const json& actual, const std::string& path) {
  if (doc.is_array() && actual.is_array()) {
    if (doc.empty() || actual.empty()) return "";
    return ShapeDiff(doc[0], actual[0], path + "[]");
  }
  if (doc.is_object() && actual.is_object()) {
    std::string diff;
    for (const auto& [key, v] : doc.items()) {
      if (!actual.contains(key)) {
        diff += path + "." + key + " documented, absent; ";
      } else {
        diff += ShapeDiff(v, actual[key], path + "." + key);
      }
    }
    for (const auto& [key, v] : actual.items()) {
      if (!doc.contains(key)) diff += path + "." + key + " undocumented; ";
    }
    return diff;
  }
  return doc == actual ? "" : path + ": documented " + doc.dump() + ", got " + actual.dump() + "; ";
}

std::map<std::string, json> DocumentedExamples(const std::string& markdown_path) {
  std::map<std::string, json> examples;
  std::istringstream doc(ReadFile(markdown_path));
  std::string line, name, block;
  bool inside = false;
  while (std::getline(doc, line)) {
    if (!inside && line.rfind("```json ", 0) == 0) {
      inside = true;
      name = line.substr(8);
      block.clear();
    } else if (inside && line == "```") {
      inside = false;
      examples[name] = json::parse(block);
    } else if (inside) {
      block += line + "\n";
    }
  }
  return examples;
}

}  // namespace affordance::testing
