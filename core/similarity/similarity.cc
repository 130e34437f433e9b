#include "core/similarity/similarity.h"

#include <cmath>

#include "core/descriptor/shape_descriptor.h"
#include "core/similarity/primgeom_score.h"

namespace affordance::core {
namespace {

struct KindName {
  SimilarityKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {SimilarityKind::kIcp, "icp"},
    {SimilarityKind::kPrimGeomCount, "primgeom-count"},
    {SimilarityKind::kPrimGeomTypes, "primgeom-types"},
    {SimilarityKind::kPrimGeomHeuristic, "primgeom-heuristic"},
    {SimilarityKind::kDescriptor, "descriptor"},
    {SimilarityKind::kCascade, "cascade"},
};

}  // namespace

const char* SimilarityKindName(SimilarityKind kind) {
  for (const auto& k : kKindNames)
    if (k.kind == kind) return k.name;
  return "unknown";
}

std::vector<std::string> SimilarityKindNames() {
  std::vector<std::string> names;
  for (const auto& k : kKindNames) names.emplace_back(k.name);
  return names;
}

std::optional<SimilarityKind> ParseSimilarityKind(const std::string& name) {
  for (const auto& k : kKindNames)
    if (name == k.name) return k.kind;
  return std::nullopt;
}

double DescriptorSimilarity(float distance, const SimilarityConfig& config) {
  if (!std::isfinite(distance)) return 1e-9;
  return std::max(1e-9, std::exp(-double(distance) / config.descriptor_scale));
}

namespace {

double Score(SimilarityKind kind, const Representation& query, const Representation& instance,
             const SimilarityConfig& config) {
  switch (kind) {
    case SimilarityKind::kIcp: {
      // Section 4.2.1: align the query onto the instance; the error becomes a similarity.
      if (!instance.tree || query.cloud.empty()) return 1e-9;
      const IcpResult fit = AlignIcpRobust(*instance.tree, query.cloud, config.icp);
      const double scale2 = double(config.icp_error_scale_m) * config.icp_error_scale_m;
      return 1.0 / (1.0 + fit.mean_squared_error_m2 / scale2);
    }
    case SimilarityKind::kPrimGeomCount:
      return PrimGeomCountScore(query.primitives, instance.primitives);
    case SimilarityKind::kPrimGeomTypes:
      return PrimGeomTypesScore(query.primitives, instance.primitives);
    case SimilarityKind::kPrimGeomHeuristic:
      return PrimGeomHeuristicScore(query.primitives, instance.primitives, config.icp,
                                    config.optimal_pairing, config.primgeom_match_distance_m,
                                    config.size_weighted_pairing);
    case SimilarityKind::kDescriptor:
    case SimilarityKind::kCascade:
      return DescriptorSimilarity(DescriptorDistance(query.descriptor, instance.descriptor),
                                  config);
  }
  return 1e-9;
}

}  // namespace

double Similarity(SimilarityKind kind, const Representation& query, const Representation& instance,
                  const SimilarityConfig& config) {
  const bool costly = kind == SimilarityKind::kIcp || kind == SimilarityKind::kPrimGeomHeuristic;
  if (!config.memo || !costly) return Score(kind, query, instance, config);
  return config.memo->Get(static_cast<int>(kind), query.tree, instance.tree,
                          [&] { return Score(kind, query, instance, config); });
}

}  // namespace affordance::core
