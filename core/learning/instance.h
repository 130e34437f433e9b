#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/pipeline/representation.h"

namespace affordance::core {

using InstanceId = std::int64_t;

// IB3's classification record of an instance (Aha et al. 1991): how often it was among the
// instances whose similarity was at least that of the chosen neighbour, and how often its
// labels were then right.
struct ClassificationRecord {
  int attempts = 0;
  int successes = 0;
};

struct Instance {
  InstanceId id = 0;
  std::vector<std::string> labels;  // sorted, unique; one or more affordances
  Representation representation;
  ClassificationRecord record;
};

}  // namespace affordance::core
