#pragma once
// The affordance.v1.Affordance service. Owns the in-memory learner (loaded from the store at
// start-up; Classify never touches the disk) and the knowledge store.
//
// Locking: one std::shared_mutex. Classify, List, Get and Status take it shared. Teach describes
// the cloud and plans without the exclusive lock, then under it re-plans if the knowledge base
// changed meanwhile, commits to the store and applies to the learner, so that an acknowledged
// Teach is durable and visible. Forget is exclusive.
//
// ClassifyScene describes objects outside the lock and classifies one object at a time under the
// shared lock (server/scene_handlers.h). Kinect frames come from a KinectCamera (opened lazily,
// one capture at a time; see server/kinect_camera.h for its error codes).
//
// Lifecycle: kLoading (calls get UNAVAILABLE) -> Load() -> kServing -> BeginShutdown() ->
// kStopping (new calls UNAVAILABLE, running similarity loops see cancellation) -> Close().
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "affordance/v1/affordance.grpc.pb.h"
#include "config/daemon_config.h"
#include "core/learning/calibration.h"
#include "core/learning/learner.h"
#include "server/admission.h"
#include "server/auth.h"
#include "server/kinect_camera.h"
#include "storage/knowledge_store.h"

namespace affordance::server {

struct TeachOutcome {
  core::InstanceId id = 0;  // 0 when not stored
  bool stored = false;
  bool correct = false;
  std::vector<core::InstanceId> dropped;
  double preprocess_ms = 0, describe_ms = 0, commit_ms = 0;
  std::size_t preprocessed_points = 0;
};

class AffordanceService final : public v1::Affordance::Service {
 public:
  // Kinect frames come from `frame_source` (default: capture::FreenectSource per config.capture).
  AffordanceService(DaemonConfig config, std::unique_ptr<storage::KnowledgeStore> store,
                    FrameSourceFactory frame_source = {});
  ~AffordanceService() override;

  // Loads every stored instance and the learner state into memory.
  core::Status Load();
  // Teaches the manifest's objects (force_store) when the knowledge base is empty, or completes
  // a seed an earlier start left unfinished (all or nothing); stops early (Cancelled) when `stop`
  // turns true.
  core::Status SeedIfEmpty(const std::string& manifest_path, const std::atomic<bool>& stop);
  void SetServing() { state_ = State::kServing; }
  void BeginShutdown() { state_ = State::kStopping; }
  // Waits until no admitted call is in flight, or the deadline; true when idle.
  bool WaitIdle(std::chrono::steady_clock::time_point deadline) const;
  // Closes the store; call after the gRPC server has shut down.
  void Close();

  // The Teach path without gRPC (used by seeding): describe, plan, commit, apply.
  core::StatusOr<TeachOutcome> TeachCloud(const core::Cloud& cloud, std::vector<std::string> labels,
                                          const storage::InstanceMetadata& metadata,
                                          bool force_store, const core::CancelFn& cancelled);

  std::size_t size() const;
  // Authorization and per-peer limits asked first by every handler; set before serving (null:
  // none). Not owned.
  void set_call_guard(CallGuard* guard) { guard_ = guard; }

  grpc::Status Classify(grpc::ServerContext* context, const v1::ClassifyRequest* request,
                        v1::ClassifyResponse* response) override;
  grpc::Status Teach(grpc::ServerContext* context, const v1::TeachRequest* request,
                     v1::TeachResponse* response) override;
  grpc::Status Forget(grpc::ServerContext* context, const v1::ForgetRequest* request,
                      v1::ForgetResponse* response) override;
  grpc::Status ListInstances(grpc::ServerContext* context, const v1::ListInstancesRequest* request,
                             v1::ListInstancesResponse* response) override;
  grpc::Status GetInstance(grpc::ServerContext* context, const v1::GetInstanceRequest* request,
                           v1::GetInstanceResponse* response) override;
  grpc::Status GetStatus(grpc::ServerContext* context, const v1::GetStatusRequest* request,
                         v1::GetStatusResponse* response) override;
  grpc::Status Backup(grpc::ServerContext* context, const v1::BackupRequest* request,
                      v1::BackupResponse* response) override;
  grpc::Status ClassifyScene(grpc::ServerContext* context, const v1::ClassifySceneRequest* request,
                             v1::ClassifySceneResponse* response) override;
  grpc::Status Capture(grpc::ServerContext* context, const v1::CaptureRequest* request,
                       v1::CaptureResponse* response) override;

 private:
  enum class State { kLoading, kServing, kStopping };

  // UNAVAILABLE unless serving.
  core::Status CheckServing() const;
  // Removes every instance (the store holds only the partial seed) and the learner state.
  core::Status DiscardPartialSeed();
  // The common path of the admission-controlled calls: log, authorise, admit, check serving,
  // run `work(&points)` (a StatusOr<Response>) and map its status once.
  template <typename Response, typename Work>
  grpc::Status RunAdmitted(const char* method, Access access, grpc::ServerContext* context,
                           Response* response, Work&& work);
  // Labels: 1..max_labels of 1..max_label_length bytes of [A-Za-z0-9_.:-], sorted and unique.
  core::Status ValidateLabels(std::vector<std::string>* labels) const;
  // Name, source and note within their byte bounds, without control characters.
  core::Status ValidateMetadata(const storage::InstanceMetadata& metadata) const;
  static constexpr std::size_t kMaxNameBytes = 256;
  static constexpr std::size_t kMaxSourceBytes = 1024;
  static constexpr std::size_t kMaxNoteBytes = 4096;
  // The lowest id of an instance taught from content with this SHA-256, 0 when none.
  core::InstanceId FindByContent(const std::string& sha256) const;
  core::CancelFn CancelFor(grpc::ServerContext* context) const;
  core::StatusOr<v1::ClassifyResponse> DoClassify(const v1::ClassifyRequest& request,
                                                  grpc::ServerContext* context,
                                                  std::size_t* points);
  // The learner configuration a call's options ask for (nullopt: the configured one);
  // InvalidArgument for an unknown similarity or k out of range.
  core::StatusOr<std::optional<core::LearnerConfig>> OverrideFor(
      const v1::ClassifyOptions& options) const;
  // Learner::Classify under the shared lock.
  core::StatusOr<core::Classification> ClassifyShared(
      const core::Representation& query, const std::optional<core::LearnerConfig>& override_config,
      const core::CancelFn& cancelled) const;
  // The request's cloud: decoded from the upload, or captured by the Kinect (capture_ms set).
  core::StatusOr<core::Cloud> AcquireCloud(v1::CloudSource source, const v1::Cloud& upload,
                                           const v1::KinectOptions& kinect,
                                           grpc::ServerContext* context, double* capture_ms,
                                           CapturedCloud* captured = nullptr);
  core::StatusOr<v1::ClassifySceneResponse> DoClassifyScene(const v1::ClassifySceneRequest& request,
                                                            grpc::ServerContext* context,
                                                            std::size_t* points);
  core::StatusOr<v1::CaptureResponse> DoCapture(const v1::CaptureRequest& request,
                                                grpc::ServerContext* context);
  // Cancelled -> UNAVAILABLE while stopping, DEADLINE_EXCEEDED past the deadline.
  core::Status ExplainCancelled(core::Status status, const grpc::ServerContext* context) const;
  core::StatusOr<std::vector<core::InstanceId>> DoForget(const v1::ForgetRequest& request);
  // A backup under config_.backup_directory with a name the daemon picks; returns its path.
  core::StatusOr<std::string> BackupIntoDirectory();
  core::StatusOr<v1::GetInstanceResponse> DoGetInstance(const v1::GetInstanceRequest& request);
  core::StatusOr<v1::ListInstancesResponse> DoList(const v1::ListInstancesRequest& request);
  // Plans and commits under the exclusive lock (caller holds it).
  core::StatusOr<TeachOutcome> CommitLocked(const core::TeachPlan& plan,
                                            core::Representation representation,
                                            const std::vector<std::string>& labels,
                                            const storage::InstanceMetadata& metadata);

  const DaemonConfig config_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::atomic<State> state_{State::kLoading};
  Admission admission_;
  CallGuard* guard_ = nullptr;

  mutable std::shared_mutex mutex_;
  std::unique_ptr<storage::KnowledgeStore> store_;  // guarded for writes
  core::Learner learner_;                           // guarded
  core::Calibration calibration_;                   // guarded; the open-set calibration of learner_
  std::map<core::InstanceId, storage::InstanceMetadata> metadata_;  // guarded
  std::uint64_t generation_ = 0;  // guarded; bumped by every knowledge base change

  KinectCamera camera_;  // its own mutex; never taken while holding mutex_
};

}  // namespace affordance::server
