#pragma once
// Validation of a LearnerConfig (core/learning/learner.h), beside it so that the learner's own
// files stay as they are.
#include "core/learning/learner.h"
#include "core/status.h"

namespace affordance::core {

// InvalidArgument naming the field by its configuration key ("learner.k: must be >= 1").
Status ValidateLearnerConfig(const LearnerConfig& config);

}  // namespace affordance::core
