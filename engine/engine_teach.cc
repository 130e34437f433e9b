// KnowledgeEngine: the calls that change the knowledge base (Teach, Forget).
#include <spdlog/spdlog.h>

#include <mutex>

#include "core/io/pcd_writer.h"
#include "engine/calibration_state.h"
#include "engine/describe_timed.h"
#include "engine/input_rules.h"
#include "engine/knowledge_engine.h"
#include "engine/ms_since.h"

namespace affordance::engine {
namespace {

std::int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

core::InstanceId KnowledgeEngine::FindByContent(const std::string& sha256) const {
  if (sha256.empty()) return 0;
  std::shared_lock lock(mutex_);
  for (const auto& [id, metadata] : metadata_) {
    if (metadata.content_sha256 == sha256) return id;
  }
  return 0;
}

core::Status KnowledgeEngine::CheckViewCount(std::size_t count) const {
  if (count <= config_.fusion.max_views) return core::Status::Ok();
  return core::InvalidArgument(std::to_string(count) + " views exceed fusion.max_views (" +
                               std::to_string(config_.fusion.max_views) + ")");
}

core::StatusOr<core::Cloud> KnowledgeEngine::FuseInput(core::Cloud first,
                                                       std::vector<core::Cloud> views,
                                                       std::vector<core::ViewAlignment>* alignments,
                                                       double* fuse_ms) const {
  if (views.empty()) return first;
  const std::size_t count = 1 + views.size();
  AFF_RETURN_IF_ERROR(CheckViewCount(count));
  std::vector<core::Points> points;
  points.reserve(count);
  points.push_back(std::move(first.points));
  for (core::Cloud& view : views) points.push_back(std::move(view.points));
  const auto start = Clock::now();
  AFF_ASSIGN_OR_RETURN(core::FusedViews fused, core::FuseViews(points, config_.fusion));
  *fuse_ms = MsSince(start);
  *alignments = std::move(fused.alignments);
  core::Cloud cloud;
  cloud.points = std::move(fused.points);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

core::StatusOr<TeachResult> KnowledgeEngine::Teach(TeachInput input,
                                                   const core::CancelFn& cancelled) {
  AFF_RETURN_IF_ERROR(CheckServing());
  AFF_RETURN_IF_ERROR(CheckStoreReachable());
  if (input.skip_duplicate) {
    if (const core::InstanceId existing = FindByContent(input.metadata.content_sha256)) {
      TeachResult duplicate;
      duplicate.duplicate_of = existing;
      return duplicate;
    }
  }
  std::vector<core::ViewAlignment> alignments;
  double fuse_ms = 0;
  AFF_ASSIGN_OR_RETURN(
      const core::Cloud cloud,
      FuseInput(std::move(input.cloud), std::move(input.views), &alignments, &fuse_ms));
  auto result = TeachCloud(cloud, std::move(input.labels), input.metadata, input.force_store,
                           WithShutdown(cancelled));
  if (!result.ok()) return ExplainStop(result.status());
  result->alignments = std::move(alignments);
  result->timing.fuse_ms = fuse_ms;
  return result;
}

core::StatusOr<TeachResult> KnowledgeEngine::TeachCloud(const core::Cloud& cloud,
                                                        std::vector<std::string> labels,
                                                        const storage::InstanceMetadata& metadata,
                                                        bool force_store,
                                                        const core::CancelFn& cancelled) {
  AFF_RETURN_IF_ERROR(
      ValidateLabels({config_.limits.max_labels, config_.limits.max_label_length}, &labels));
  AFF_RETURN_IF_ERROR(ValidateMetadata(metadata));
  DescribeTiming timing;
  AFF_ASSIGN_OR_RETURN(core::Representation representation,
                       DescribeTimed(cloud, config_.pipeline, &timing));
  // Kept beside the instance when it is stored, so it can be given back as taught (TaughtCloud).
  const std::string taught_pcd = core::WritePcd(cloud, core::PcdEncoding::kBinaryCompressed);

  // Plan under the shared lock (IB2/IB3 classify the candidate first, which takes as long as a
  // Classify); re-plan under the exclusive lock only if the knowledge base changed meanwhile.
  std::uint64_t planned_generation = 0;
  core::StatusOr<core::TeachPlan> plan = core::Internal("not planned");
  {
    std::shared_lock lock(mutex_);
    planned_generation = generation_;
    plan = learner_.PlanTeach(representation, labels, force_store, cancelled);
  }
  if (!plan.ok()) return plan.status();

  const auto commit_start = Clock::now();
  std::unique_lock lock(mutex_);
  if (!store_) return core::Unavailable("the daemon is shutting down");
  if (generation_ != planned_generation) {
    plan = learner_.PlanTeach(representation, labels, force_store, cancelled);
    if (!plan.ok()) return plan.status();
  }
  storage::InstanceMetadata stamped = metadata;
  if (stamped.created_unix_ms == 0) stamped.created_unix_ms = NowUnixMs();
  AFF_ASSIGN_OR_RETURN(TeachResult result,
                       CommitLocked(*plan, std::move(representation), labels, stamped));
  if (result.stored) {
    // The teach stands without it: the instance is then one that cannot be exported as taught.
    const core::Status kept = NoteStore(store_->PutTaughtCloud(result.id, taught_pcd));
    if (!kept.ok())
      spdlog::warn("instance {}: taught cloud not kept: {}", result.id, kept.ToString());
  }
  result.timing.preprocess_ms = timing.preprocess_ms;
  result.timing.describe_ms = timing.describe_ms;
  result.timing.classify_ms = MsSince(commit_start);
  return result;
}

core::StatusOr<TeachResult> KnowledgeEngine::CommitLocked(
    const core::TeachPlan& plan, core::Representation representation,
    const std::vector<std::string>& labels, const storage::InstanceMetadata& metadata) {
  core::Instance candidate;
  candidate.labels = labels;
  candidate.record = plan.new_record;
  candidate.representation = std::move(representation);
  const std::size_t points = candidate.representation.cloud.size();

  // The learner state persisted with the change is the one Apply will leave; memory is changed
  // only after the store has committed, so a failed commit leaves it untouched.
  core::Learner::TeachState after = learner_.StateAfterTeach(labels);
  const storage::LearnerState state{std::move(after.class_counts), after.taught};
  auto committed = store_->CommitTeach(plan, candidate, metadata, state);
  AFF_RETURN_IF_ERROR(NoteStore(committed.status()));
  const core::InstanceId id = *committed;

  TeachResult result;
  result.stored = plan.store;
  result.correct = plan.correct;
  result.dropped = plan.drops;
  result.preprocessed_points = points;
  if (plan.store) {
    result.id = id;
    candidate.id = id;
    metadata_[id] = metadata;
    calibration_.SetGroup(id, ProvenanceGroup(metadata));
  }
  for (core::InstanceId dropped : plan.drops) metadata_.erase(dropped);
  learner_.Apply(plan, std::move(candidate));
  calibration_.Update(
      learner_, plan.store ? std::vector<core::InstanceId>{id} : std::vector<core::InstanceId>{},
      plan.drops);
  SaveCalibration(*store_, learner_, calibration_);
  SkipOwnCommitsLocked();
  ++generation_;
  return result;
}

core::StatusOr<std::vector<core::InstanceId>> KnowledgeEngine::Forget(
    const ForgetRequest& request) {
  AFF_RETURN_IF_ERROR(CheckServing());
  if (!request.dry_run) AFF_RETURN_IF_ERROR(CheckStoreReachable());
  std::unique_lock lock(mutex_);
  if (!store_) return core::Unavailable("the daemon is shutting down");
  std::vector<core::InstanceId> ids;
  if (const auto* id = std::get_if<core::InstanceId>(&request.target)) {
    if (!learner_.Contains(*id)) {
      return core::NotFound("no instance with id " + std::to_string(*id));
    }
    ids.push_back(*id);
  } else if (const auto* label = std::get_if<std::string>(&request.target)) {
    std::vector<std::string> labels{*label};
    AFF_RETURN_IF_ERROR(
        ValidateLabels({config_.limits.max_labels, config_.limits.max_label_length}, &labels));
    ids = learner_.IdsWithLabel(*label);
    if (ids.empty()) return core::NotFound("no instance carries label '" + *label + "'");
  } else {
    return core::InvalidArgument("give an id or a label to forget");
  }
  if (request.dry_run) return ids;
  AFF_RETURN_IF_ERROR(NoteStore(store_->Remove(ids).status()));
  ForgetLocked(ids);
  return ids;
}

void KnowledgeEngine::ForgetLocked(const std::vector<core::InstanceId>& ids) {
  for (core::InstanceId id : ids) {
    learner_.Remove(id);
    metadata_.erase(id);
  }
  calibration_.Update(learner_, {}, ids);
  SaveCalibration(*store_, learner_, calibration_);
  SkipOwnCommitsLocked();
  ++generation_;
}

}  // namespace affordance::engine
