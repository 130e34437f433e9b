// KnowledgeEngine: the calls that read the knowledge base to answer a query (Classify,
// ClassifyScene).
#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/util/parallel_for.h"
#include "engine/describe_timed.h"
#include "engine/knowledge_engine.h"
#include "engine/ms_since.h"

namespace affordance::engine {
namespace {

core::Cloud ObjectCloud(const core::Cloud& cloud, const core::SceneObject& object) {
  core::Cloud part;
  part.points.reserve(object.indices.size());
  for (std::uint32_t i : object.indices) part.points.push_back(cloud.points[i]);
  part.width = static_cast<std::uint32_t>(part.points.size());
  return part;
}

// Threads describing and classifying a scene's objects: both cores of the 2-core machines the
// daemon is measured on, fewer where there are fewer.
int SceneObjectThreads() {
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 2u));
}

}  // namespace

core::StatusOr<std::optional<core::LearnerConfig>> KnowledgeEngine::OverrideFor(
    const ClassifyOverrides& overrides) const {
  std::optional<core::SimilarityKind> similarity;
  if (!overrides.similarity.empty()) {
    similarity = core::ParseSimilarityKind(overrides.similarity);
    if (!similarity) {
      std::string names;
      for (const std::string& name : core::SimilarityKindNames())
        names += (names.empty() ? "" : ", ") + name;
      return core::InvalidArgument("unknown similarity '" + overrides.similarity + "' (one of " +
                                   names + ")");
    }
  }
  if (overrides.k < 0 || overrides.k > 1000) {
    return core::InvalidArgument("k must be within [0, 1000] (0 = configured)");
  }
  if (!similarity && overrides.k == 0) return std::optional<core::LearnerConfig>();
  std::shared_lock lock(mutex_);
  core::LearnerConfig override_config = learner_.config();
  if (similarity) override_config.similarity = *similarity;
  if (overrides.k > 0) override_config.k = overrides.k;
  return std::optional<core::LearnerConfig>(override_config);
}

core::Status KnowledgeEngine::CheckClassifiable(const ClassifyOverrides& overrides) const {
  AFF_RETURN_IF_ERROR(CheckServing());
  AFF_RETURN_IF_ERROR(OverrideFor(overrides).status());
  if (size() == 0) return core::FailedPrecondition("the knowledge base is empty: teach first");
  return core::Status::Ok();
}

core::StatusOr<core::Classification> KnowledgeEngine::ClassifyShared(
    const core::Representation& query, const std::optional<core::LearnerConfig>& override_config,
    const core::CancelFn& cancelled) const {
  AFF_RETURN_IF_ERROR(AwaitClouds(override_config, cancelled));
  std::shared_lock lock(mutex_);
  if (override_config) return learner_.Classify(query, cancelled, &*override_config);
  auto classification = learner_.Classify(query, cancelled);
  if (classification.ok())
    classification->open_set = calibration_.Judge(
        *classification, [&] { return learner_.NearestSurface(query.descriptor).distance; });
  return classification;
}

core::StatusOr<ClassifyResult> KnowledgeEngine::Classify(ClassifyInput input,
                                                         const core::CancelFn& cancelled) {
  AFF_RETURN_IF_ERROR(CheckServing());
  AFF_ASSIGN_OR_RETURN(const std::optional<core::LearnerConfig> override_config,
                       OverrideFor(input.overrides));
  ClassifyResult result;
  result.input_points = input.cloud.size();
  for (const core::Cloud& view : input.views) result.input_points += view.size();
  AFF_ASSIGN_OR_RETURN(const core::Cloud cloud,
                       FuseInput(std::move(input.cloud), std::move(input.views), &result.alignments,
                                 &result.timing.fuse_ms));

  DescribeTiming describe_timing;
  AFF_ASSIGN_OR_RETURN(const core::Representation query,
                       DescribeTimed(cloud, config_.pipeline, &describe_timing));
  result.timing.preprocess_ms = describe_timing.preprocess_ms;
  result.timing.describe_ms = describe_timing.describe_ms;
  result.preprocessed_points = describe_timing.preprocessed_points;
  result.object_points = query.cloud.size();
  result.primitives = query.primitives;

  const auto classify_start = Clock::now();
  auto classification = ClassifyShared(query, override_config, WithShutdown(cancelled));
  if (!classification.ok()) return ExplainStop(classification.status());
  result.timing.classify_ms = MsSince(classify_start);
  result.classification = std::move(classification).value();
  OfferForReview(query.cloud, result.classification, "classify");
  return result;
}

core::StatusOr<SceneResult> KnowledgeEngine::ClassifyScene(const core::Cloud& cloud,
                                                           const ClassifyOverrides& overrides,
                                                           const core::CancelFn& cancelled) {
  AFF_RETURN_IF_ERROR(CheckClassifiable(overrides));
  AFF_ASSIGN_OR_RETURN(const std::optional<core::LearnerConfig> override_config,
                       OverrideFor(overrides));
  const core::CancelFn cancel = WithShutdown(cancelled);
  SceneResult result;
  result.input_points = cloud.size();
  result.width = cloud.width;
  result.height = cloud.height;

  const auto segment_start = Clock::now();
  AFF_ASSIGN_OR_RETURN(core::SceneSegmentation segmentation,
                       core::SegmentScene(cloud, config_.scene));
  result.segment_ms = MsSince(segment_start);
  result.segment_profile = segmentation.profile;
  result.has_support = segmentation.has_support;
  result.support = segmentation.support;

  // Objects are described, then classified, in parallel (each answer is the object's alone);
  // their results are gathered, and offered for review, in the segmentation's order. Stage
  // times are the wall time of each parallel phase.
  const std::size_t n = segmentation.objects.size();
  const int threads = SceneObjectThreads();
  std::vector<std::optional<core::StatusOr<core::Representation>>> representations(n);
  std::vector<DescribeTiming> stages(n);
  const auto describe_start = Clock::now();
  core::ParallelFor(n, threads, [&](std::size_t k) {
    if (cancel()) return;
    representations[k].emplace(
        DescribeTimed(ObjectCloud(cloud, segmentation.objects[k]), config_.pipeline, &stages[k]));
  });
  result.describe_ms = MsSince(describe_start);
  if (cancel()) return ExplainStop(core::Cancelled("cancelled while classifying the scene"));
  double stage_sum = 0;
  for (const DescribeTiming& timing : stages) {
    result.preprocess_ms += timing.preprocess_ms;
    result.features_ms += timing.describe_ms;
    stage_sum += timing.preprocess_ms + timing.describe_ms;
  }
  if (stage_sum > result.describe_ms) {  // threads overlapped: shares of the phase's wall time
    // The features' share is what is left of the phase, so the two never sum past it (scaling
    // both would, by a rounding).
    result.preprocess_ms =
        std::min(result.describe_ms, result.preprocess_ms * (result.describe_ms / stage_sum));
    result.features_ms = std::max(0.0, result.describe_ms - result.preprocess_ms);
    while (result.features_ms > 0 && result.preprocess_ms + result.features_ms > result.describe_ms)
      result.features_ms = std::nextafter(result.features_ms, 0.0);
  }

  std::vector<std::optional<core::StatusOr<core::Classification>>> classifications(n);
  const auto classify_start = Clock::now();
  core::ParallelFor(n, threads, [&](std::size_t k) {
    if (!representations[k]->ok() || cancel()) return;
    classifications[k].emplace(ClassifyShared(**representations[k], override_config, cancel));
  });
  result.classify_ms = MsSince(classify_start);

  for (std::size_t k = 0; k < n; ++k) {
    SceneObjectResult& answer = result.objects.emplace_back();
    answer.object = std::move(segmentation.objects[k]);
    core::StatusOr<core::Representation>& representation = *representations[k];
    if (!representation.ok()) {
      answer.error = representation.status();
      continue;
    }
    answer.preprocessed_points = representation->cloud.size();
    answer.primitives = representation->primitives;
    if (!classifications[k]) {
      return ExplainStop(core::Cancelled("cancelled while classifying the scene"));
    }
    core::StatusOr<core::Classification>& classification = *classifications[k];
    if (!classification.ok()) {
      const core::StatusCode code = classification.status().code();
      // The whole call fails when cancelled or when the knowledge base was emptied meanwhile.
      if (code == core::StatusCode::kCancelled || code == core::StatusCode::kFailedPrecondition) {
        return ExplainStop(classification.status());
      }
      answer.error = classification.status();
      continue;
    }
    answer.classification = std::move(classification).value();
    const auto review_start = Clock::now();
    OfferForReview(representation->cloud, *answer.classification,
                   "scene object " + std::to_string(k));
    result.review_ms += MsSince(review_start);
  }
  return result;
}

}  // namespace affordance::engine
