#pragma once
// What a Teach may carry: labels and the instance's descriptive metadata. Checked before any
// work, so that nothing unbounded or unprintable reaches the store, the log or a terminal.
#include <cstddef>
#include <string>
#include <vector>

#include "core/status.h"
#include "storage/knowledge_store.h"

namespace affordance::engine {

struct LabelLimits {
  int max_labels = 16;        // per instance
  int max_label_length = 64;  // bytes
};

// 1..max_labels labels of 1..max_label_length bytes of [A-Za-z0-9_.:-]; sorts them and removes
// duplicates in place. InvalidArgument naming the rule a label breaks.
core::Status ValidateLabels(const LabelLimits& limits, std::vector<std::string>* labels);

constexpr std::size_t kMaxNameBytes = 256;
constexpr std::size_t kMaxSourceBytes = 1024;
constexpr std::size_t kMaxNoteBytes = 4096;

// Name, source and note within their byte bounds and without control characters.
core::Status ValidateMetadata(const storage::InstanceMetadata& metadata);

}  // namespace affordance::engine
