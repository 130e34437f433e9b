#pragma once
// ClassifyScene without gRPC plumbing: segment a frame (core::SegmentScene), then describe and
// classify every object, filling a v1::ClassifySceneResponse.
//
// This is core::ClassifyScene / ClassifySegments with two service concerns added: the caller's
// cancellation is polled between objects and inside every similarity loop, and the knowledge
// base is reached only through `classify` (which takes the learner's shared lock for one object
// at a time), so describing objects never holds the lock and a Teach waits at most one object.
#include <functional>

#include "affordance/v1/affordance.pb.h"
#include "core/cloud.h"
#include "core/learning/learner.h"
#include "core/pipeline/pipeline.h"
#include "core/scene/scene.h"
#include "core/status.h"

namespace affordance::server {

// One object's representation against the knowledge base.
using ClassifyFn = std::function<core::StatusOr<core::Classification>(const core::Representation&)>;

// Errors: those of SegmentScene (InvalidArgument for a cloud without a valid point,
// ResourceExhausted for an extent too large for the voxel size) and Cancelled. An object that
// cannot be described or classified (too few points after preprocessing, ...) carries `error`;
// a FailedPrecondition from `classify` (empty knowledge base) fails the whole call.
// Fills objects, support, input size and the segment/describe/classify timings.
core::Status ClassifySceneCloud(const core::Cloud& cloud, const core::SceneConfig& scene,
                                const core::PipelineConfig& pipeline, const ClassifyFn& classify,
                                const core::CancelFn& cancelled, v1::ClassifySceneResponse* out);

void ToProto(const core::SupportPlane& plane, bool found, v1::SupportPlane* out);
void ToProto(const core::OrientedBox& box, v1::OrientedBox* out);

}  // namespace affordance::server
