#pragma once
// The affordance.v1.Affordance service: a thin gRPC adapter over engine::KnowledgeEngine. Every
// handler takes the same path (RunCall): log, authorise, admit (RESOURCE_EXHAUSTED with a retry
// hint beyond limits.max_concurrent_requests), convert the request, call the engine, convert the
// answer, and map the Status to a gRPC code once (server/status_mapping.h). Clouds are decoded
// here (server/cloud_decode.h); Kinect frames come from a KinectCamera (opened lazily, one
// capture at a time; server/kinect_camera.h).
#include <chrono>

#include "affordance/v1/affordance.grpc.pb.h"
#include "config/daemon_config.h"
#include "engine/knowledge_engine.h"
#include "server/admission.h"
#include "server/auth.h"
#include "server/request_clouds.h"

namespace affordance::server {

class AffordanceService final : public v1::Affordance::Service {
 public:
  // `engine` outlives the service. Kinect frames come from `frame_source` (default:
  // capture::FreenectSource per config.capture).
  AffordanceService(const DaemonConfig& config, engine::KnowledgeEngine* engine,
                    FrameSourceFactory frame_source = {});

  // Waits until no admitted call is in flight, or the deadline; true when idle.
  bool WaitIdle(std::chrono::steady_clock::time_point deadline) const;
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
  // server/review_handlers.cc
  grpc::Status ListReviews(grpc::ServerContext* context, const v1::ListReviewsRequest* request,
                           v1::ListReviewsResponse* response) override;
  grpc::Status ResolveReview(grpc::ServerContext* context, const v1::ResolveReviewRequest* request,
                             v1::ResolveReviewResponse* response) override;

 private:
  // The common path; `work(&points)` fills the response and returns its Status.
  template <typename Work>
  grpc::Status RunCall(const char* method, Access access, grpc::ServerContext* context,
                       Work&& work);
  // The request's cloud (RequestClouds), cancelled with the call or the daemon's shutdown.
  core::StatusOr<core::Cloud> AcquireCloud(v1::CloudSource source, const v1::Cloud& upload,
                                           const v1::KinectOptions& kinect,
                                           grpc::ServerContext* context, double* capture_ms,
                                           CapturedCloud* captured = nullptr);
  // A frame segmented and classified into `out` (its timing's capture and total left to the
  // caller).
  core::Status ClassifySceneInto(const core::Cloud& cloud, const v1::ClassifyOptions& options,
                                 grpc::ServerContext* context, v1::ClassifySceneResponse* out);

  const DaemonConfig config_;
  engine::KnowledgeEngine* const engine_;
  Admission admission_;
  CallGuard* guard_ = nullptr;
  RequestClouds clouds_;
};

}  // namespace affordance::server
