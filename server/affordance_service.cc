#include "server/affordance_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <thread>

#include "config/manifest.h"
#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"
#include "core/util/printable.h"
#include "server/calibration_state.h"
#include "server/cloud_decode.h"
#include "server/content_hash.h"
#include "server/describe_timed.h"
#include "server/proto_convert.h"
#include "server/request_log.h"
#include "server/scene_handlers.h"
#include "server/status_mapping.h"
#include "server/view_upload.h"

#ifndef AFFORDANCE_VERSION
#define AFFORDANCE_VERSION "unknown"
#endif

namespace affordance::server {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool LabelCharOk(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.' || c == ':';
}

// Overload answer: RESOURCE_EXHAUSTED before any work was done (so any call may be retried), with
// gRPC's retry pushback so that clients with a retry policy wait before they try again.
constexpr int kRetryPushbackMs = 200;

grpc::Status Busy(grpc::ServerContext* context) {
  context->AddTrailingMetadata("grpc-retry-pushback-ms", std::to_string(kRetryPushbackMs));
  return grpc::Status(
      grpc::StatusCode::RESOURCE_EXHAUSTED,
      "too many requests in flight; retry in " + std::to_string(kRetryPushbackMs) + " ms");
}

// Privilege follows what a call touches: frames from the Kinect need the capture right.
Access AccessFor(v1::CloudSource source) {
  return source == v1::CLOUD_SOURCE_UPLOAD ? Access::kRead : Access::kCapture;
}

// The handlers' last step: maps the status once, tells retrying clients not to retry a
// RESOURCE_EXHAUSTED that is not overload (a cloud over the limits), logs it.
grpc::Status Answer(grpc::ServerContext* context, RequestLog* log, const core::Status& status) {
  if (status.code() == core::StatusCode::kResourceExhausted) {
    context->AddTrailingMetadata("grpc-retry-pushback-ms", "-1");
  }
  return log->Done(ToGrpcStatus(status));
}

}  // namespace

AffordanceService::AffordanceService(DaemonConfig config,
                                     std::unique_ptr<storage::KnowledgeStore> store,
                                     FrameSourceFactory frame_source)
    : config_(std::move(config)),
      admission_(config_.limits.max_concurrent_requests),
      store_(std::move(store)),
      learner_(config_.learner),
      calibration_(config_.open_set),
      camera_(config_.capture,
              frame_source ? std::move(frame_source) : FreenectSourceFactory(config_.capture)) {}

AffordanceService::~AffordanceService() = default;

core::Status AffordanceService::Load() {
  auto stored = store_->LoadAll();
  if (!stored.ok()) return stored.status();
  auto state = store_->LoadLearnerState();
  if (!state.ok()) return state.status();
  std::unique_lock lock(mutex_);
  for (storage::StoredInstance& s : stored.value()) {
    metadata_[s.instance.id] = s.metadata;
    learner_.Add(std::move(s.instance));
  }
  learner_.RestoreState(state->class_counts, state->taught);
  LoadCalibration(*store_, learner_, &calibration_);
  ++generation_;
  return core::Status::Ok();
}

core::Status AffordanceService::SeedIfEmpty(const std::string& manifest_path,
                                            const std::atomic<bool>& stop) {
  if (manifest_path.empty()) return core::Status::Ok();
  // Seeding is all or nothing: a "pending" marker is set before the first instance and cleared
  // after the last, so a start that finds it set discards the partial seed and seeds again.
  auto marker = store_->GetMarker("seed");
  if (!marker.ok()) return marker.status();
  if (*marker == "pending") {
    AFF_RETURN_IF_ERROR(DiscardPartialSeed());
  } else if (size() > 0) {
    return core::Status::Ok();
  }
  auto entries = config::ReadManifestFile(manifest_path);
  if (!entries.ok()) return entries.status();
  AFF_RETURN_IF_ERROR(store_->SetMarker("seed", "pending"));
  core::ReadLimits read_limits;
  read_limits.max_points = config_.limits.max_points;
  read_limits.max_bytes = config_.limits.max_cloud_bytes;
  const core::CancelFn cancelled = [&stop] { return stop.load(); };
  int stored = 0;
  for (const config::ManifestEntry& entry : *entries) {
    if (stop) return core::Cancelled("seeding interrupted");
    auto cloud = core::ReadCloudFile(entry.file, read_limits);
    if (!cloud.ok()) {
      return core::Status(cloud.status().code(), entry.file + ": " + cloud.status().message());
    }
    storage::InstanceMetadata metadata;
    metadata.name = std::filesystem::path(entry.file).filename().string();
    metadata.source = "seed:" + manifest_path;
    metadata.content_sha256 = FileSha256(entry.file);
    auto outcome = TeachCloud(*cloud, entry.labels, metadata, /*force_store=*/true, cancelled);
    if (!outcome.ok()) {
      return core::Status(outcome.status().code(), entry.file + ": " + outcome.status().message());
    }
    stored += outcome->stored ? 1 : 0;
  }
  AFF_RETURN_IF_ERROR(store_->SetMarker("seed", ""));
  spdlog::info("seeded {} instances from {}", stored, manifest_path);
  return core::Status::Ok();
}

core::Status AffordanceService::DiscardPartialSeed() {
  std::unique_lock lock(mutex_);
  std::vector<core::InstanceId> ids;
  for (const auto& instance : learner_.instances()) ids.push_back(instance->id);
  spdlog::warn("an earlier seed was interrupted: discarding its {} instances and seeding again",
               ids.size());
  auto removed = store_->Remove(ids);
  if (!removed.ok()) return removed.status();
  for (core::InstanceId id : ids) {
    learner_.Remove(id);
    metadata_.erase(id);
  }
  learner_.RestoreState({}, 0);
  ++generation_;
  return core::Status::Ok();
}

bool AffordanceService::WaitIdle(Clock::time_point deadline) const {
  while (admission_.in_flight() > 0) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

void AffordanceService::Close() {
  std::unique_lock lock(mutex_);
  store_.reset();
}

std::size_t AffordanceService::size() const {
  std::shared_lock lock(mutex_);
  return learner_.size();
}

core::Status AffordanceService::CheckServing() const {
  switch (state_.load()) {
    case State::kServing:
      return core::Status::Ok();
    case State::kLoading:
      return core::Unavailable("the knowledge base is still loading");
    case State::kStopping:
      break;
  }
  return core::Unavailable("the daemon is shutting down");
}

core::CancelFn AffordanceService::CancelFor(grpc::ServerContext* context) const {
  return [this, context] { return context->IsCancelled() || state_ == State::kStopping; };
}

core::Status AffordanceService::ValidateMetadata(const storage::InstanceMetadata& metadata) const {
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

core::Status AffordanceService::ValidateLabels(std::vector<std::string>* labels) const {
  if (labels->empty()) return core::InvalidArgument("at least one label is required");
  if (static_cast<int>(labels->size()) > config_.limits.max_labels) {
    return core::InvalidArgument("at most " + std::to_string(config_.limits.max_labels) +
                                 " labels per instance");
  }
  for (const std::string& label : *labels) {
    if (label.empty()) return core::InvalidArgument("labels must not be empty");
    if (static_cast<int>(label.size()) > config_.limits.max_label_length) {
      return core::InvalidArgument("label longer than " +
                                   std::to_string(config_.limits.max_label_length) + " bytes");
    }
    if (!std::all_of(label.begin(), label.end(), LabelCharOk)) {
      return core::InvalidArgument("label '" + core::Printable(label, 64) +
                                   "' has characters outside [A-Za-z0-9_.:-]");
    }
  }
  std::sort(labels->begin(), labels->end());
  labels->erase(std::unique(labels->begin(), labels->end()), labels->end());
  return core::Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// Teach

core::InstanceId AffordanceService::FindByContent(const std::string& sha256) const {
  if (sha256.empty()) return 0;
  std::shared_lock lock(mutex_);
  for (const auto& [id, metadata] : metadata_) {
    if (metadata.content_sha256 == sha256) return id;
  }
  return 0;
}

core::StatusOr<TeachOutcome> AffordanceService::TeachCloud(
    const core::Cloud& cloud, std::vector<std::string> labels,
    const storage::InstanceMetadata& metadata, bool force_store, const core::CancelFn& cancelled) {
  AFF_RETURN_IF_ERROR(ValidateLabels(&labels));
  AFF_RETURN_IF_ERROR(ValidateMetadata(metadata));
  DescribeTiming timing;
  auto representation = DescribeTimed(cloud, config_.pipeline, &timing);
  if (!representation.ok()) return representation.status();

  // Plan under the shared lock (IB2/IB3 classify the candidate first, which takes as long as a
  // Classify); re-plan under the exclusive lock only if the knowledge base changed meanwhile.
  std::uint64_t planned_generation = 0;
  core::StatusOr<core::TeachPlan> plan = core::Internal("not planned");
  {
    std::shared_lock lock(mutex_);
    planned_generation = generation_;
    plan = learner_.PlanTeach(*representation, labels, force_store, cancelled);
  }
  if (!plan.ok()) return plan.status();

  const auto commit_start = Clock::now();
  std::unique_lock lock(mutex_);
  if (!store_) return core::Unavailable("the daemon is shutting down");
  if (generation_ != planned_generation) {
    plan = learner_.PlanTeach(*representation, labels, force_store, cancelled);
    if (!plan.ok()) return plan.status();
  }
  storage::InstanceMetadata stamped = metadata;
  if (stamped.created_unix_ms == 0) stamped.created_unix_ms = NowUnixMs();
  auto outcome = CommitLocked(*plan, std::move(representation).value(), labels, stamped);
  if (!outcome.ok()) return outcome.status();
  outcome->preprocess_ms = timing.preprocess_ms;
  outcome->describe_ms = timing.describe_ms;
  outcome->commit_ms = MsSince(commit_start);
  return outcome;
}

core::StatusOr<TeachOutcome> AffordanceService::CommitLocked(
    const core::TeachPlan& plan, core::Representation representation,
    const std::vector<std::string>& labels, const storage::InstanceMetadata& metadata) {
  core::Instance candidate;
  candidate.labels = labels;
  candidate.record = plan.new_record;
  candidate.representation = std::move(representation);
  const std::size_t points = candidate.representation.cloud.size();

  // The learner state to persist is the one after Apply; compute it on a copy so that a failed
  // commit leaves memory untouched (copying shares the instances, it does not copy them).
  core::Learner trial = learner_;
  core::Instance trial_instance = candidate;
  trial_instance.id = learner_.next_id();
  trial.Apply(plan, std::move(trial_instance));
  const storage::LearnerState state{trial.class_counts(), trial.taught()};

  auto id = store_->CommitTeach(plan, candidate, metadata, state);
  if (!id.ok()) return id.status();

  TeachOutcome outcome;
  outcome.stored = plan.store;
  outcome.correct = plan.correct;
  outcome.dropped = plan.drops;
  outcome.preprocessed_points = points;
  if (plan.store) {
    outcome.id = *id;
    candidate.id = *id;
    metadata_[*id] = metadata;
  }
  for (core::InstanceId dropped : plan.drops) metadata_.erase(dropped);
  learner_.Apply(plan, std::move(candidate));
  calibration_.Update(
      learner_, plan.store ? std::vector<core::InstanceId>{*id} : std::vector<core::InstanceId>{},
      plan.drops);
  SaveCalibration(*store_, learner_, calibration_);
  ++generation_;
  return outcome;
}

grpc::Status AffordanceService::Teach(grpc::ServerContext* context, const v1::TeachRequest* request,
                                      v1::TeachResponse* response) {
  RequestLog log("Teach", context);
  const CallPermit permit = EnterCall(guard_, context, "Teach");
  if (!permit.ok()) return log.Done(permit.status());
  auto ticket = admission_.TryEnter();
  if (!ticket) return log.Done(Busy(context));
  core::Status status = CheckServing();
  const std::string content_sha256 = ContentSha256(request->cloud());
  if (status.ok() && request->skip_duplicate()) {
    const core::InstanceId existing = FindByContent(content_sha256);
    if (existing != 0) {
      response->set_duplicate_of(existing);
      return log.Done(grpc::Status::OK);
    }
  }
  if (status.ok()) {
    const auto start = Clock::now();
    auto cloud = DecodeCloud(request->cloud(), config_.limits);
    double fuse_ms = 0;
    if (cloud.ok() && request->views_size() > 0) {
      auto fused = FuseUploadedViews(std::move(cloud).value(), request->views(), config_.limits,
                                     config_.fusion);
      if (fused.ok()) {
        fuse_ms = fused->fuse_ms;
        for (const core::ViewAlignment& a : fused->alignments) ToProto(a, response->add_views());
        cloud = std::move(fused->cloud);
      } else {
        cloud = fused.status();
      }
    }
    const double decode_ms = MsSince(start) - fuse_ms;
    if (!cloud.ok()) {
      status = cloud.status();
    } else {
      log.set_points(cloud->size());
      storage::InstanceMetadata metadata;
      metadata.name = request->name();
      metadata.source = request->source();
      metadata.note = request->note();
      metadata.content_sha256 = content_sha256;
      std::vector<std::string> labels(request->labels().begin(), request->labels().end());
      auto outcome = TeachCloud(*cloud, std::move(labels), metadata, request->force_store(),
                                CancelFor(context));
      if (!outcome.ok()) {
        status = outcome.status();
      } else {
        response->set_id(outcome->id);
        response->set_stored(outcome->stored);
        response->set_correct(outcome->correct);
        for (core::InstanceId id : outcome->dropped) response->add_dropped(id);
        v1::Timing* t = response->mutable_timing();
        t->set_decode_ms(decode_ms);
        t->set_fuse_ms(fuse_ms);
        t->set_preprocess_ms(outcome->preprocess_ms);
        t->set_describe_ms(outcome->describe_ms);
        t->set_classify_ms(outcome->commit_ms);
        t->set_total_ms(MsSince(start));
      }
    }
  }
  if (status.code() == core::StatusCode::kCancelled && state_ == State::kStopping) {
    status = core::Unavailable("the daemon is shutting down");
  }
  return Answer(context, &log, status);
}

// ---------------------------------------------------------------------------------------------
// Classify

core::StatusOr<std::optional<core::LearnerConfig>> AffordanceService::OverrideFor(
    const v1::ClassifyOptions& options) const {
  std::optional<core::SimilarityKind> similarity;
  if (!options.similarity().empty()) {
    similarity = core::ParseSimilarityKind(options.similarity());
    if (!similarity) {
      return core::InvalidArgument("unknown similarity '" + options.similarity() + "'");
    }
  }
  if (options.k() < 0 || options.k() > 1000) {
    return core::InvalidArgument("k must be within [0, 1000] (0 = configured)");
  }
  if (!similarity && options.k() == 0) return std::optional<core::LearnerConfig>();
  std::shared_lock lock(mutex_);
  core::LearnerConfig override_config = learner_.config();
  if (similarity) override_config.similarity = *similarity;
  if (options.k() > 0) override_config.k = options.k();
  return std::optional<core::LearnerConfig>(override_config);
}

core::StatusOr<core::Classification> AffordanceService::ClassifyShared(
    const core::Representation& query, const std::optional<core::LearnerConfig>& override_config,
    const core::CancelFn& cancelled) const {
  std::shared_lock lock(mutex_);
  if (override_config) return learner_.Classify(query, cancelled, &*override_config);
  // The calibration holds for the configured learner only: overridden calls stay uncalibrated.
  auto classification = learner_.Classify(query, cancelled);
  if (classification.ok()) classification->open_set = calibration_.Judge(*classification);
  return classification;
}

core::StatusOr<core::Cloud> AffordanceService::AcquireCloud(
    v1::CloudSource source, const v1::Cloud& upload, const v1::KinectOptions& kinect,
    grpc::ServerContext* context, double* capture_ms, CapturedCloud* captured) {
  switch (source) {
    case v1::CLOUD_SOURCE_UPLOAD:
      return DecodeCloud(upload, config_.limits);
    case v1::CLOUD_SOURCE_KINECT: {
      auto frame = camera_.Capture(kinect.frames(), kinect.frame_timeout_ms(), context->deadline(),
                                   CancelFor(context));
      if (!frame.ok()) return frame.status();
      *capture_ms = frame->capture_ms;
      core::Cloud cloud = std::move(frame->cloud);
      if (captured != nullptr) *captured = std::move(frame).value();  // without its cloud
      return cloud;
    }
    default:
      break;
  }
  return core::InvalidArgument("unknown cloud source " + std::to_string(source));
}

core::Status AffordanceService::ExplainCancelled(core::Status status,
                                                 const grpc::ServerContext* context) const {
  if (status.code() != core::StatusCode::kCancelled) return status;
  if (state_ == State::kStopping) return core::Unavailable("the daemon is shutting down");
  if (context->deadline() <= std::chrono::system_clock::now()) {
    return core::DeadlineExceeded("deadline exceeded: " + status.message());
  }
  return status;
}

core::StatusOr<v1::ClassifyResponse> AffordanceService::DoClassify(
    const v1::ClassifyRequest& request, grpc::ServerContext* context, std::size_t* points) {
  auto override_config = OverrideFor(request.options());
  if (!override_config.ok()) return override_config.status();

  if (request.views_size() > 0 && request.source() != v1::CLOUD_SOURCE_UPLOAD) {
    return core::InvalidArgument("views need an uploaded first cloud (source UPLOAD)");
  }
  const auto start = Clock::now();
  double capture_ms = 0;
  auto cloud =
      AcquireCloud(request.source(), request.cloud(), request.kinect(), context, &capture_ms);
  if (!cloud.ok()) return cloud.status();
  *points = cloud->size();
  v1::ClassifyResponse response;
  v1::Timing* timing = response.mutable_timing();
  response.set_input_points(cloud->size());
  if (request.views_size() > 0) {
    auto fused = FuseUploadedViews(std::move(cloud).value(), request.views(), config_.limits,
                                   config_.fusion);
    if (!fused.ok()) return fused.status();
    *points = fused->input_points;
    response.set_input_points(fused->input_points);
    timing->set_fuse_ms(fused->fuse_ms);
    for (const core::ViewAlignment& a : fused->alignments) ToProto(a, response.add_views());
    cloud = std::move(fused->cloud);
  }
  timing->set_decode_ms(MsSince(start) - timing->fuse_ms());  // with a Kinect frame's capture

  DescribeTiming describe_timing;
  auto query = DescribeTimed(*cloud, config_.pipeline, &describe_timing);
  if (!query.ok()) return query.status();
  timing->set_preprocess_ms(describe_timing.preprocess_ms);
  timing->set_describe_ms(describe_timing.describe_ms);
  response.set_preprocessed_points(describe_timing.preprocessed_points);
  response.set_object_points(query->cloud.size());
  for (const core::Primitive& p : query->primitives) ToProto(p, response.add_primitives());

  const auto classify_start = Clock::now();
  auto classification = ClassifyShared(*query, *override_config, CancelFor(context));
  if (!classification.ok()) return classification.status();
  timing->set_classify_ms(MsSince(classify_start));
  ToProto(*classification, &response);
  timing->set_total_ms(MsSince(start));
  return response;
}

template <typename Response, typename Work>
grpc::Status AffordanceService::RunAdmitted(const char* method, Access access,
                                            grpc::ServerContext* context, Response* response,
                                            Work&& work) {
  RequestLog log(method, context);
  const CallPermit permit = EnterCall(guard_, context, method, access);
  if (!permit.ok()) return log.Done(permit.status());
  auto ticket = admission_.TryEnter();
  if (!ticket) return log.Done(Busy(context));
  core::Status status = CheckServing();
  if (status.ok()) {
    std::size_t points = 0;
    auto result = work(&points);
    log.set_points(points);
    if (result.ok()) {
      *response = std::move(result).value();
    } else {
      status = result.status();
    }
  }
  return Answer(context, &log, ExplainCancelled(status, context));
}

grpc::Status AffordanceService::Classify(grpc::ServerContext* context,
                                         const v1::ClassifyRequest* request,
                                         v1::ClassifyResponse* response) {
  return RunAdmitted("Classify", AccessFor(request->source()), context, response,
                     [&](std::size_t* points) { return DoClassify(*request, context, points); });
}

// ---------------------------------------------------------------------------------------------
// Forget

core::StatusOr<std::vector<core::InstanceId>> AffordanceService::DoForget(
    const v1::ForgetRequest& request) {
  std::unique_lock lock(mutex_);
  if (!store_) return core::Unavailable("the daemon is shutting down");
  std::vector<core::InstanceId> ids;
  switch (request.target_case()) {
    case v1::ForgetRequest::kId: {
      const auto& all = learner_.instances();
      const bool known =
          std::any_of(all.begin(), all.end(), [&](const auto& i) { return i->id == request.id(); });
      if (!known) return core::NotFound("no instance with id " + std::to_string(request.id()));
      ids.push_back(request.id());
      break;
    }
    case v1::ForgetRequest::kLabel: {
      std::vector<std::string> labels{request.label()};
      AFF_RETURN_IF_ERROR(ValidateLabels(&labels));
      ids = learner_.IdsWithLabel(request.label());
      if (ids.empty()) return core::NotFound("no instance carries label '" + request.label() + "'");
      break;
    }
    case v1::ForgetRequest::TARGET_NOT_SET:
      return core::InvalidArgument("give an id or a label to forget");
  }
  if (request.dry_run()) return ids;
  auto removed = store_->Remove(ids);
  if (!removed.ok()) return removed.status();
  for (core::InstanceId id : ids) {
    learner_.Remove(id);
    metadata_.erase(id);
  }
  calibration_.Update(learner_, {}, ids);
  SaveCalibration(*store_, learner_, calibration_);
  ++generation_;
  return ids;
}

grpc::Status AffordanceService::Forget(grpc::ServerContext* context,
                                       const v1::ForgetRequest* request,
                                       v1::ForgetResponse* response) {
  RequestLog log("Forget", context);
  const CallPermit permit = EnterCall(guard_, context, "Forget");
  if (!permit.ok()) return log.Done(permit.status());
  auto ticket = admission_.TryEnter();
  if (!ticket) return log.Done(Busy(context));
  core::Status status = CheckServing();
  if (status.ok()) {
    auto removed = DoForget(*request);
    if (removed.ok()) {
      for (core::InstanceId id : *removed) response->add_removed(id);
    } else {
      status = removed.status();
    }
  }
  return Answer(context, &log, status);
}

// ---------------------------------------------------------------------------------------------
// Inspection

core::StatusOr<v1::ListInstancesResponse> AffordanceService::DoList(
    const v1::ListInstancesRequest& request) {
  if (request.page_size() < 0) return core::InvalidArgument("page_size must be >= 0");
  const int page_size = request.page_size() == 0 ? 100 : std::min(request.page_size(), 1000);
  core::InstanceId after = 0;
  if (!request.page_token().empty()) {
    try {
      std::size_t used = 0;
      after = std::stoll(request.page_token(), &used);
      if (used != request.page_token().size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      return core::InvalidArgument("malformed page_token");
    }
  }
  std::vector<const core::Instance*> matching;
  v1::ListInstancesResponse response;
  std::shared_lock lock(mutex_);
  for (const auto& instance : learner_.instances()) {
    const auto& labels = instance->labels;
    if (!request.label().empty() &&
        std::find(labels.begin(), labels.end(), request.label()) == labels.end()) {
      continue;
    }
    matching.push_back(instance.get());
  }
  std::sort(matching.begin(), matching.end(),
            [](const core::Instance* a, const core::Instance* b) { return a->id < b->id; });
  response.set_total(static_cast<std::int64_t>(matching.size()));
  auto it =
      std::upper_bound(matching.begin(), matching.end(), after,
                       [](core::InstanceId id, const core::Instance* i) { return id < i->id; });
  for (int n = 0; it != matching.end() && n < page_size; ++it, ++n) {
    const auto meta = metadata_.find((*it)->id);
    ToProto(**it, meta == metadata_.end() ? storage::InstanceMetadata{} : meta->second,
            learner_.RecordOf((*it)->id), response.add_instances());
  }
  if (it != matching.end()) response.set_next_page_token(std::to_string((*(it - 1))->id));
  return response;
}

grpc::Status AffordanceService::ListInstances(grpc::ServerContext* context,
                                              const v1::ListInstancesRequest* request,
                                              v1::ListInstancesResponse* response) {
  RequestLog log("ListInstances", context);
  const CallPermit permit = EnterCall(guard_, context, "ListInstances");
  if (!permit.ok()) return log.Done(permit.status());
  auto ticket = admission_.TryEnter();
  if (!ticket) return log.Done(Busy(context));
  core::Status status = CheckServing();
  if (status.ok()) {
    auto list = DoList(*request);
    if (list.ok()) {
      *response = std::move(list).value();
    } else {
      status = list.status();
    }
  }
  return Answer(context, &log, status);
}

core::StatusOr<v1::GetInstanceResponse> AffordanceService::DoGetInstance(
    const v1::GetInstanceRequest& request) {
  std::shared_ptr<const core::Instance> instance;
  v1::GetInstanceResponse response;
  {
    std::shared_lock lock(mutex_);
    for (const auto& i : learner_.instances()) {
      if (i->id == request.id()) instance = i;
    }
    if (!instance) return core::NotFound("no instance with id " + std::to_string(request.id()));
    const auto meta = metadata_.find(instance->id);
    ToProto(*instance, meta == metadata_.end() ? storage::InstanceMetadata{} : meta->second,
            learner_.RecordOf(instance->id), response.mutable_instance());
  }
  // The instance is immutable and shared: the rest needs no lock.
  const core::Representation& rep = instance->representation;
  for (const core::Primitive& p : rep.primitives) ToProto(p, response.add_primitives());
  for (float d : rep.descriptor) response.add_shape_descriptor(d);
  if (request.include_cloud()) {
    core::Cloud cloud;
    cloud.points = rep.cloud;
    cloud.width = static_cast<std::uint32_t>(rep.cloud.size());
    response.set_cloud_pcd(core::WritePcd(cloud, core::PcdEncoding::kBinary));
  }
  return response;
}

grpc::Status AffordanceService::GetInstance(grpc::ServerContext* context,
                                            const v1::GetInstanceRequest* request,
                                            v1::GetInstanceResponse* response) {
  RequestLog log("GetInstance", context);
  const CallPermit permit = EnterCall(guard_, context, "GetInstance");
  if (!permit.ok()) return log.Done(permit.status());
  auto ticket = admission_.TryEnter();
  if (!ticket) return log.Done(Busy(context));
  core::Status status = CheckServing();
  if (status.ok()) {
    auto got = DoGetInstance(*request);
    if (got.ok()) {
      *response = std::move(got).value();
      log.set_points(response->instance().points());
    } else {
      status = got.status();
    }
  }
  return Answer(context, &log, status);
}

grpc::Status AffordanceService::GetStatus(grpc::ServerContext* context,
                                          const v1::GetStatusRequest* /*request*/,
                                          v1::GetStatusResponse* response) {
  // Not admission-controlled: monitoring must work under load. Answers while loading too.
  RequestLog log("GetStatus", context);
  const CallPermit permit = EnterCall(guard_, context, "GetStatus");
  if (!permit.ok()) return log.Done(permit.status());
  response->set_version(AFFORDANCE_VERSION);
  response->set_uptime_s(MsSince(started_) / 1000.0);
  response->set_serving(state_ == State::kServing);
  response->set_in_flight(admission_.in_flight());
  ToProto(config_.limits, response->mutable_limits());
  response->set_schema_version(storage::KnowledgeStore::SchemaVersion());
  std::shared_lock lock(mutex_);
  const core::LearnerConfig& lc = learner_.config();
  response->set_similarity(core::SimilarityKindName(lc.similarity));
  response->set_learner(core::LearnerKindName(lc.learner));
  response->set_k(lc.k);
  response->set_instances(static_cast<std::int64_t>(learner_.size()));
  for (const auto& [label, count] : learner_.LabelCounts()) {
    (*response->mutable_labels())[label] = count;
  }
  if (store_) {
    response->set_store_path(store_->path());
    response->set_store_size_bytes(store_->SizeBytes());
  }
  return log.Done(grpc::Status::OK);
}

grpc::Status AffordanceService::Backup(grpc::ServerContext* context,
                                       const v1::BackupRequest* request,
                                       v1::BackupResponse* response) {
  RequestLog log("Backup", context);
  const CallPermit permit = EnterCall(guard_, context, "Backup");
  if (!permit.ok()) return log.Done(permit.status());
  auto ticket = admission_.TryEnter();
  if (!ticket) return log.Done(Busy(context));
  core::Status status = CheckServing();
  if (status.ok() && !request->destination_path().empty()) {
    status = core::InvalidArgument(
        "the daemon names backups itself, in its backup directory (backup_directory); leave "
        "destination_path empty");
  }
  if (status.ok()) {
    const auto start = Clock::now();
    auto written = BackupIntoDirectory();
    if (written.ok()) {
      std::error_code error;
      response->set_path(*written);
      response->set_size_bytes(
          static_cast<std::int64_t>(std::filesystem::file_size(*written, error)));
      response->set_duration_ms(MsSince(start));
    } else {
      // The cause (paths, errno) stays in the daemon's log; the client learns only the class.
      spdlog::error("backup failed: {}", core::Printable(written.status().ToString(), 512));
      status = core::Status(written.status().code() == core::StatusCode::kResourceExhausted
                                ? core::StatusCode::kResourceExhausted
                                : core::StatusCode::kInternal,
                            "backup failed; the daemon's log has the cause");
    }
  }
  return Answer(context, &log, status);
}

core::StatusOr<std::string> AffordanceService::BackupIntoDirectory() {
  const std::filesystem::path directory =
      config_.backup_directory.empty()
          ? std::filesystem::path(store_->path()).parent_path() / "backups"
          : std::filesystem::path(config_.backup_directory);
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) return core::Internal("cannot create " + directory.string() + ": " + error.message());
  // affordance-YYYYMMDDTHHMMSSZ-N.db: sortable by time; N makes names unique within a second.
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", &utc);
  for (int n = 1; n < 1000; ++n) {
    const std::string name = std::string("affordance-") + stamp + "-" + std::to_string(n) + ".db";
    const std::filesystem::path path = directory / name;
    if (std::filesystem::exists(path, error)) continue;
    // No lock: the store's backup uses its own connection and may run beside writes; the store
    // stays open until the gRPC server has finished every handler (Close).
    const core::Status status = store_->Backup(path.string());
    if (status.code() == core::StatusCode::kFailedPrecondition) continue;  // taken meanwhile
    if (!status.ok()) return status;
    return path.string();
  }
  return core::Internal("no free backup name in " + directory.string());
}

// ---------------------------------------------------------------------------------------------
// Scenes and the Kinect

core::StatusOr<v1::ClassifySceneResponse> AffordanceService::DoClassifyScene(
    const v1::ClassifySceneRequest& request, grpc::ServerContext* context, std::size_t* points) {
  auto override_config = OverrideFor(request.options());
  if (!override_config.ok()) return override_config.status();
  if (size() == 0) return core::FailedPrecondition("the knowledge base is empty: teach first");

  const auto start = Clock::now();
  double capture_ms = 0;
  auto cloud =
      AcquireCloud(request.source(), request.cloud(), request.kinect(), context, &capture_ms);
  if (!cloud.ok()) return cloud.status();
  *points = cloud->size();
  v1::ClassifySceneResponse response;
  response.mutable_timing()->set_capture_ms(capture_ms);
  response.mutable_timing()->set_decode_ms(MsSince(start) - capture_ms);

  const core::CancelFn cancelled = CancelFor(context);
  auto classify = [&](const core::Representation& query) {
    return ClassifyShared(query, *override_config, cancelled);
  };
  AFF_RETURN_IF_ERROR(
      ClassifySceneCloud(*cloud, config_.scene, config_.pipeline, classify, cancelled, &response));
  if (request.include_cloud()) {
    response.set_cloud_pcd(core::WritePcd(*cloud, core::PcdEncoding::kBinary));
  }
  response.mutable_timing()->set_total_ms(MsSince(start));
  return response;
}

grpc::Status AffordanceService::ClassifyScene(grpc::ServerContext* context,
                                              const v1::ClassifySceneRequest* request,
                                              v1::ClassifySceneResponse* response) {
  return RunAdmitted(
      "ClassifyScene", AccessFor(request->source()), context, response,
      [&](std::size_t* points) { return DoClassifyScene(*request, context, points); });
}

core::StatusOr<v1::CaptureResponse> AffordanceService::DoCapture(const v1::CaptureRequest& request,
                                                                 grpc::ServerContext* context) {
  std::optional<core::LearnerConfig> override_config;
  if (request.classify_scene()) {
    auto resolved = OverrideFor(request.options());
    if (!resolved.ok()) return resolved.status();
    override_config = *resolved;
    if (size() == 0) return core::FailedPrecondition("the knowledge base is empty: teach first");
  }
  double capture_ms = 0;
  CapturedCloud meta;
  auto cloud = AcquireCloud(v1::CLOUD_SOURCE_KINECT, v1::Cloud(), request.kinect(), context,
                            &capture_ms, &meta);
  if (!cloud.ok()) return cloud.status();
  v1::CaptureResponse response;
  response.set_cloud_pcd(core::WritePcd(*cloud, core::PcdEncoding::kBinary));
  response.set_width(cloud->width);
  response.set_height(cloud->height);
  response.set_valid_points(meta.valid_points);
  response.set_frames(meta.frames);
  response.set_timestamp_us(meta.timestamp_us);
  response.set_device_timestamp(meta.device_timestamp);
  response.set_capture_ms(capture_ms);
  if (request.classify_scene()) {
    const auto start = Clock::now();
    const core::CancelFn cancelled = CancelFor(context);
    auto classify = [&](const core::Representation& query) {
      return ClassifyShared(query, override_config, cancelled);
    };
    v1::ClassifySceneResponse* scene = response.mutable_scene();
    AFF_RETURN_IF_ERROR(
        ClassifySceneCloud(*cloud, config_.scene, config_.pipeline, classify, cancelled, scene));
    scene->mutable_timing()->set_capture_ms(capture_ms);
    scene->mutable_timing()->set_total_ms(capture_ms + MsSince(start));
  }
  return response;
}

grpc::Status AffordanceService::Capture(grpc::ServerContext* context,
                                        const v1::CaptureRequest* request,
                                        v1::CaptureResponse* response) {
  return RunAdmitted("Capture", Access::kCapture, context, response, [&](std::size_t* points) {
    auto result = DoCapture(*request, context);
    if (result.ok()) *points = static_cast<std::size_t>(result->valid_points());
    return result;
  });
}

}  // namespace affordance::server
