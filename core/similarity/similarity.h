#pragma once
// Similarities between a query and a stored instance; higher is more similar, every score in
// (0, 1] (the study's larger/smaller ratios are written smaller/larger, eq. 4.1-4.4).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/pipeline/representation.h"
#include "core/registration/icp.h"
#include "core/similarity/similarity_memo.h"

namespace affordance::core {

enum class SimilarityKind {
  kIcp,                // 4.2.1: 1 / (1 + mse / scale^2)
  kPrimGeomCount,      // 4.2.2 method 1: cluster counts
  kPrimGeomTypes,      // 4.2.2 method 2: equal cluster types
  kPrimGeomHeuristic,  // 4.2.2 method 3: eq. 4.1-4.7
  kDescriptor,         // global shape descriptor
  kCascade,            // descriptor shortlist, then reranked (see learner)
};
const char* SimilarityKindName(SimilarityKind kind);
std::optional<SimilarityKind> ParseSimilarityKind(const std::string& name);
// Every name ParseSimilarityKind accepts, in a fixed order.
std::vector<std::string> SimilarityKindNames();

struct SimilarityConfig {
  IcpConfig icp;
  float icp_error_scale_m = 0.01f;    // kIcp: similarity 1/(1 + mse/scale^2)
  bool optimal_pairing = false;       // kPrimGeomHeuristic: eq. 4.6 exactly instead of greedy 4.7
  bool size_weighted_pairing = true;  // kPrimGeomHeuristic: pairs weighted by cluster size
  float primgeom_match_distance_m = 0.02f;  // eq. 4.5: points farther apart count as different
  float descriptor_scale = 1.0f;            // kDescriptor: similarity exp(-distance/scale)
  // When set, the costly similarities (kIcp, kPrimGeomHeuristic) are looked up there before they
  // are computed (core/similarity/similarity_memo.h: the same answers). Null in the daemon.
  std::shared_ptr<SimilarityMemo> memo;
};

// kDescriptor's similarity from a DescriptorDistance: exp(-distance / descriptor_scale), at least
// 1e-9 (and 1e-9 for a non-finite distance).
double DescriptorSimilarity(float distance, const SimilarityConfig& config);

// Not kCascade (the learner handles it). Thread-safe; query and instance need their index built.
double Similarity(SimilarityKind kind, const Representation& query, const Representation& instance,
                  const SimilarityConfig& config);

}  // namespace affordance::core
