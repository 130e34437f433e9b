// KnowledgeEngine: the calls that read the knowledge base to answer a query (Classify,
// ClassifyScene).
#include <mutex>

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

  for (core::SceneObject& object : segmentation.objects) {
    if (cancel()) return ExplainStop(core::Cancelled("cancelled while classifying the scene"));
    SceneObjectResult& answer = result.objects.emplace_back();
    const auto describe_start = Clock::now();
    DescribeTiming stages;
    auto representation = DescribeTimed(ObjectCloud(cloud, object), config_.pipeline, &stages);
    answer.object = std::move(object);
    result.describe_ms += MsSince(describe_start);
    result.preprocess_ms += stages.preprocess_ms;
    result.features_ms += stages.describe_ms;
    if (!representation.ok()) {
      answer.error = representation.status();
      continue;
    }
    answer.preprocessed_points = representation->cloud.size();
    answer.primitives = representation->primitives;

    const auto classify_start = Clock::now();
    auto classification = ClassifyShared(*representation, override_config, cancel);
    result.classify_ms += MsSince(classify_start);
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
                   "scene object " + std::to_string(result.objects.size() - 1));
    result.review_ms += MsSince(review_start);
  }
  return result;
}

}  // namespace affordance::engine
