#include "core/learning/learner_config_check.h"

#include <string>

namespace affordance::core {

Status ValidateLearnerConfig(const LearnerConfig& n) {
  const auto fail = [](const char* key, const char* why) {
    return InvalidArgument(std::string("learner.") + key + ": " + why);
  };
  if (n.k < 1) return fail("k", "must be >= 1");
  if (n.shortlist < 1) return fail("shortlist", "must be >= 1");
  if (n.threads < 1) return fail("threads", "must be >= 1");
  if (n.rerank == SimilarityKind::kCascade) return fail("rerank", "cannot itself be cascade");
  const SimilarityConfig& s = n.similarity_config;
  if (s.icp.max_iterations < 1) return fail("similarity_config.icp.max_iterations", "must be >= 1");
  if (!(s.icp_error_scale_m > 0))
    return fail("similarity_config.icp_error_scale_m", "must be positive");
  if (!(s.descriptor_scale > 0))
    return fail("similarity_config.descriptor_scale", "must be positive");
  return Status::Ok();
}

}  // namespace affordance::core
