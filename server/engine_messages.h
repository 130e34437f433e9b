#pragma once
// affordance.v1 requests -> engine inputs, engine results -> affordance.v1 responses. Clouds are
// decoded elsewhere (server/cloud_decode.h); timings the adapter measures itself (decode, total)
// are set by the handlers.
#include "affordance/v1/affordance.pb.h"
#include "engine/engine_types.h"
#include "engine/review_queue.h"
#include "server/kinect_camera.h"

namespace affordance::server {

engine::ClassifyOverrides FromProto(const v1::ClassifyOptions& options);
engine::ForgetRequest FromProto(const v1::ForgetRequest& request);
engine::ListRequest FromProto(const v1::ListInstancesRequest& request);
// Labels, name, source, note, force_store and skip_duplicate (not the clouds).
engine::TeachInput FromProto(const v1::TeachRequest& request);

void ToProto(const engine::TeachResult& result, v1::TeachResponse* out);
void ToProto(const engine::ClassifyResult& result, v1::ClassifyResponse* out);
void ToProto(const engine::SceneResult& result, v1::ClassifySceneResponse* out);
void ToProto(const engine::InstancePage& page, v1::ListInstancesResponse* out);
// The instance's cloud as binary PCD too when include_cloud.
void ToProto(const engine::InstanceEntry& entry, bool include_cloud, v1::GetInstanceResponse* out);
void ToProto(const engine::EngineStatus& status, v1::GetStatusResponse* out);
void ToProto(const engine::ReviewSummary& summary, v1::ReviewItem* out);  // not the cloud
// A Kinect capture: `cloud` as binary PCD with the capture's details (`meta` without its cloud).
void ToProto(const core::Cloud& cloud, const CapturedCloud& meta, v1::CaptureResponse* out);

}  // namespace affordance::server
