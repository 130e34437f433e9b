#include "engine/input_rules.h"

#include <algorithm>

#include "core/learning/label_rule.h"
#include "core/util/printable.h"

namespace affordance::engine {
core::Status ValidateLabels(const LabelLimits& limits, std::vector<std::string>* labels) {
  if (labels->empty()) return core::InvalidArgument("at least one label is required");
  if (static_cast<int>(labels->size()) > limits.max_labels) {
    return core::InvalidArgument("at most " + std::to_string(limits.max_labels) +
                                 " labels per instance");
  }
  for (const std::string& label : *labels) {
    if (label.empty()) return core::InvalidArgument("labels must not be empty");
    if (static_cast<int>(label.size()) > limits.max_label_length) {
      return core::InvalidArgument("label longer than " + std::to_string(limits.max_label_length) +
                                   " bytes");
    }
    if (!std::all_of(label.begin(), label.end(), core::IsLabelCharacter)) {
      return core::InvalidArgument("label '" + core::Printable(label, 64) +
                                   "' has characters outside [A-Za-z0-9_.:-]");
    }
  }
  std::sort(labels->begin(), labels->end());
  labels->erase(std::unique(labels->begin(), labels->end()), labels->end());
  return core::Status::Ok();
}

core::Status ValidateMetadata(const storage::InstanceMetadata& metadata) {
  const struct {
    const char* field;
    const std::string& value;
    std::size_t max_bytes;
  } fields[] = {{"name", metadata.name, kMaxNameBytes},
                {"source", metadata.source, kMaxSourceBytes},
                {"note", metadata.note, kMaxNoteBytes}};
  for (const auto& f : fields) {
    if (f.value.size() > f.max_bytes) {
      return core::InvalidArgument(std::string(f.field) + " is " + std::to_string(f.value.size()) +
                                   " bytes, at most " + std::to_string(f.max_bytes) + " allowed");
    }
    if (!core::HasNoControlCharacters(f.value)) {
      return core::InvalidArgument(std::string(f.field) +
                                   " must not contain control characters (newlines, escapes)");
    }
  }
  return core::Status::Ok();
}

}  // namespace affordance::engine
