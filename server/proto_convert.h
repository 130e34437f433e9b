#pragma once
// core values -> affordance.v1 messages.
#include "affordance/v1/affordance.pb.h"
#include "config/daemon_config.h"
#include "core/fusion/view_fusion.h"
#include "core/learning/instance.h"
#include "core/learning/learner.h"
#include "core/primgeom/primitive.h"
#include "core/scene/scene.h"
#include "storage/knowledge_store.h"

namespace affordance::server {

void ToProto(const core::Primitive& primitive, v1::Primitive* out);
void ToProto(const core::Classification& classification, v1::ClassifyResponse* out);
void ToProto(const core::Instance& instance, const storage::InstanceMetadata& metadata,
             const core::ClassificationRecord& record, v1::InstanceSummary* out);
void ToProto(const Limits& limits, v1::Limits* out);
void ToProto(const core::SupportPlane& plane, bool found, v1::SupportPlane* out);
void ToProto(const core::OrientedBox& box, v1::OrientedBox* out);
void ToProto(const core::ViewAlignment& alignment, v1::ViewAlignment* out);

}  // namespace affordance::server
