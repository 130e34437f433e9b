#include "server/affordance_service.h"

#include <thread>

#include "core/io/pcd_writer.h"
#include "engine/ms_since.h"
#include "server/cloud_decode.h"
#include "server/content_hash.h"
#include "server/engine_messages.h"
#include "server/proto_convert.h"
#include "server/request_log.h"
#include "server/run_call.h"
#include "server/view_upload.h"

#ifndef AFFORDANCE_VERSION
#define AFFORDANCE_VERSION "unknown"
#endif

namespace affordance::server {
namespace {

using engine::Clock;
using engine::MsSince;

// Privilege follows what a call touches: frames from the Kinect need the capture right.
Access AccessFor(v1::CloudSource source) {
  return source == v1::CLOUD_SOURCE_UPLOAD ? Access::kRead : Access::kCapture;
}

}  // namespace

AffordanceService::AffordanceService(const DaemonConfig& config, engine::KnowledgeEngine* engine,
                                     FrameSourceFactory frame_source)
    : config_(config),
      engine_(engine),
      admission_(config.limits.max_concurrent_requests),
      clouds_(config, std::move(frame_source)) {}

bool AffordanceService::WaitIdle(Clock::time_point deadline) const {
  while (admission_.in_flight() > 0) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

core::StatusOr<core::Cloud> AffordanceService::AcquireCloud(
    v1::CloudSource source, const v1::Cloud& upload, const v1::KinectOptions& kinect,
    grpc::ServerContext* context, double* capture_ms, CapturedCloud* captured) {
  const core::CancelFn cancelled = [this, context] {
    return context->IsCancelled() || engine_->stopping();
  };
  return clouds_.Acquire(source, upload, kinect, context->deadline(), cancelled, capture_ms,
                         captured);
}

grpc::Status AffordanceService::Classify(grpc::ServerContext* context,
                                         const v1::ClassifyRequest* request,
                                         v1::ClassifyResponse* response) {
  return RunCall(
      "Classify", AccessFor(request->source()), context, [&](std::size_t* points) -> core::Status {
        engine::ClassifyInput input;
        input.overrides = FromProto(request->options());
        if (request->source() != v1::CLOUD_SOURCE_UPLOAD) {
          if (request->views_size() > 0) {
            return core::InvalidArgument("views need an uploaded first cloud (source UPLOAD)");
          }
          AFF_RETURN_IF_ERROR(engine_->CheckClassifiable(input.overrides));  // before capturing
        }
        const auto start = Clock::now();
        double capture_ms = 0;
        AFF_ASSIGN_OR_RETURN(input.cloud, AcquireCloud(request->source(), request->cloud(),
                                                       request->kinect(), context, &capture_ms));
        *points = input.cloud.size();
        AFF_RETURN_IF_ERROR(engine_->CheckViewCount(1 + request->views_size()));
        AFF_ASSIGN_OR_RETURN(input.views,
                             DecodeViews(request->views(), input.cloud.size(), config_.limits));
        const double decode_ms = MsSince(start);  // with a Kinect frame's capture
        AFF_ASSIGN_OR_RETURN(
            const engine::ClassifyResult result,
            engine_->Classify(std::move(input), [context] { return context->IsCancelled(); }));
        *points = result.input_points;
        ToProto(result, response);
        response->mutable_timing()->set_decode_ms(decode_ms);
        response->mutable_timing()->set_total_ms(MsSince(start));
        return core::Status::Ok();
      });
}

grpc::Status AffordanceService::Teach(grpc::ServerContext* context, const v1::TeachRequest* request,
                                      v1::TeachResponse* response) {
  return RunCall("Teach", Access::kWrite, context, [&](std::size_t* points) -> core::Status {
    engine::TeachInput input = FromProto(*request);
    input.metadata.content_sha256 = ContentSha256(request->cloud());
    if (input.skip_duplicate) {  // before decoding anything
      if (const core::InstanceId existing = engine_->FindByContent(input.metadata.content_sha256)) {
        response->set_duplicate_of(existing);
        return core::Status::Ok();
      }
    }
    const auto start = Clock::now();
    AFF_ASSIGN_OR_RETURN(input.cloud, DecodeCloud(request->cloud(), config_.limits));
    *points = input.cloud.size();
    AFF_RETURN_IF_ERROR(engine_->CheckViewCount(1 + request->views_size()));
    AFF_ASSIGN_OR_RETURN(input.views,
                         DecodeViews(request->views(), input.cloud.size(), config_.limits));
    const double decode_ms = MsSince(start);
    AFF_ASSIGN_OR_RETURN(
        const engine::TeachResult result,
        engine_->Teach(std::move(input), [context] { return context->IsCancelled(); }));
    ToProto(result, response);
    response->mutable_timing()->set_decode_ms(decode_ms);
    response->mutable_timing()->set_total_ms(MsSince(start));
    return core::Status::Ok();
  });
}

grpc::Status AffordanceService::Forget(grpc::ServerContext* context,
                                       const v1::ForgetRequest* request,
                                       v1::ForgetResponse* response) {
  return RunCall("Forget", Access::kWrite, context, [&](std::size_t*) -> core::Status {
    AFF_ASSIGN_OR_RETURN(const auto removed, engine_->Forget(FromProto(*request)));
    for (core::InstanceId id : removed) response->add_removed(id);
    return core::Status::Ok();
  });
}

grpc::Status AffordanceService::ListInstances(grpc::ServerContext* context,
                                              const v1::ListInstancesRequest* request,
                                              v1::ListInstancesResponse* response) {
  return RunCall("ListInstances", Access::kRead, context, [&](std::size_t*) -> core::Status {
    AFF_ASSIGN_OR_RETURN(const engine::InstancePage page, engine_->List(FromProto(*request)));
    ToProto(page, response);
    return core::Status::Ok();
  });
}

grpc::Status AffordanceService::GetInstance(grpc::ServerContext* context,
                                            const v1::GetInstanceRequest* request,
                                            v1::GetInstanceResponse* response) {
  return RunCall("GetInstance", Access::kRead, context, [&](std::size_t* points) -> core::Status {
    AFF_ASSIGN_OR_RETURN(const engine::InstanceEntry entry, engine_->Get(request->id()));
    ToProto(entry, request->include_cloud(), response);
    if (request->include_taught_cloud()) {
      AFF_ASSIGN_OR_RETURN(*response->mutable_taught_cloud_pcd(),
                           engine_->TaughtCloud(request->id()));
    }
    *points = response->instance().points();
    return core::Status::Ok();
  });
}

grpc::Status AffordanceService::GetStatus(grpc::ServerContext* context,
                                          const v1::GetStatusRequest* /*request*/,
                                          v1::GetStatusResponse* response) {
  // Not admission-controlled: monitoring must work under load. Answers while loading too.
  RequestLog log("GetStatus", context);
  const CallPermit permit = EnterCall(guard_, context, "GetStatus", Access::kRead);
  if (!permit.ok()) return log.Done(permit.status());
  ToProto(engine_->GetStatus(), response);
  response->set_version(AFFORDANCE_VERSION);
  response->set_in_flight(admission_.in_flight());
  ToProto(config_.limits, response->mutable_limits());
  return log.Done(grpc::Status::OK);
}

grpc::Status AffordanceService::Backup(grpc::ServerContext* context,
                                       const v1::BackupRequest* request,
                                       v1::BackupResponse* response) {
  return RunCall("Backup", Access::kWrite, context, [&](std::size_t*) -> core::Status {
    if (!request->destination_path().empty()) {
      return core::InvalidArgument(
          "the daemon names backups itself, in its backup directory (backup_directory); leave "
          "destination_path empty");
    }
    AFF_ASSIGN_OR_RETURN(const engine::BackupResult written, engine_->Backup());
    response->set_path(written.path);
    response->set_size_bytes(written.size_bytes);
    response->set_duration_ms(written.duration_ms);
    return core::Status::Ok();
  });
}

core::Status AffordanceService::ClassifySceneInto(const core::Cloud& cloud,
                                                  const v1::ClassifyOptions& options,
                                                  grpc::ServerContext* context,
                                                  v1::ClassifySceneResponse* out) {
  AFF_ASSIGN_OR_RETURN(const engine::SceneResult scene,
                       engine_->ClassifyScene(cloud, FromProto(options),
                                              [context] { return context->IsCancelled(); }));
  ToProto(scene, out);
  return core::Status::Ok();
}

grpc::Status AffordanceService::ClassifyScene(grpc::ServerContext* context,
                                              const v1::ClassifySceneRequest* request,
                                              v1::ClassifySceneResponse* response) {
  return RunCall(
      "ClassifyScene", AccessFor(request->source()), context,
      [&](std::size_t* points) -> core::Status {
        AFF_RETURN_IF_ERROR(engine_->CheckClassifiable(FromProto(request->options())));
        const auto start = Clock::now();
        double capture_ms = 0;
        AFF_ASSIGN_OR_RETURN(const core::Cloud cloud,
                             AcquireCloud(request->source(), request->cloud(), request->kinect(),
                                          context, &capture_ms));
        *points = cloud.size();
        response->mutable_timing()->set_capture_ms(capture_ms);
        response->mutable_timing()->set_decode_ms(MsSince(start) - capture_ms);
        AFF_RETURN_IF_ERROR(ClassifySceneInto(cloud, request->options(), context, response));
        const auto encode_start = Clock::now();
        if (request->include_cloud()) {
          response->set_cloud_pcd(core::WritePcd(cloud, core::PcdEncoding::kBinary));
        }
        v1::SceneProfile* profile = response->mutable_profile();
        profile->set_encode_cloud_ms(MsSince(encode_start));
        profile->set_capture_ms(capture_ms);
        profile->set_decode_ms(response->timing().decode_ms());
        response->mutable_timing()->set_total_ms(MsSince(start));
        profile->set_total_ms(response->timing().total_ms());
        return core::Status::Ok();
      });
}

grpc::Status AffordanceService::Capture(grpc::ServerContext* context,
                                        const v1::CaptureRequest* request,
                                        v1::CaptureResponse* response) {
  return RunCall("Capture", Access::kCapture, context, [&](std::size_t* points) -> core::Status {
    if (request->classify_scene()) {
      AFF_RETURN_IF_ERROR(engine_->CheckClassifiable(FromProto(request->options())));
    }
    double capture_ms = 0;
    CapturedCloud meta;
    AFF_ASSIGN_OR_RETURN(const core::Cloud cloud,
                         AcquireCloud(v1::CLOUD_SOURCE_KINECT, v1::Cloud(), request->kinect(),
                                      context, &capture_ms, &meta));
    *points = static_cast<std::size_t>(meta.valid_points);
    ToProto(cloud, meta, response);
    if (!request->classify_scene()) return core::Status::Ok();
    const auto start = Clock::now();
    v1::ClassifySceneResponse* scene = response->mutable_scene();
    AFF_RETURN_IF_ERROR(ClassifySceneInto(cloud, request->options(), context, scene));
    scene->mutable_timing()->set_capture_ms(capture_ms);
    scene->mutable_timing()->set_total_ms(capture_ms + MsSince(start));
    scene->mutable_profile()->set_capture_ms(capture_ms);
    scene->mutable_profile()->set_total_ms(scene->timing().total_ms());
    return core::Status::Ok();
  });
}

}  // namespace affordance::server
