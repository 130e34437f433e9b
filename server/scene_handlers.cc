#include "server/scene_handlers.h"

#include <chrono>

#include "server/describe_timed.h"
#include "server/proto_convert.h"

namespace affordance::server {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

core::Cloud ObjectCloud(const core::Cloud& cloud, const core::SceneObject& object) {
  core::Cloud part;
  part.points.reserve(object.indices.size());
  for (std::uint32_t i : object.indices) part.points.push_back(cloud.points[i]);
  part.width = static_cast<std::uint32_t>(part.points.size());
  return part;
}

}  // namespace

void ToProto(const core::SupportPlane& plane, bool found, v1::SupportPlane* out) {
  out->set_found(found);
  if (!found) return;
  for (int i = 0; i < 3; ++i) out->add_normal(plane.normal[i]);
  out->set_offset(plane.offset);
  out->set_inlier_points(plane.inlier_points);
}

void ToProto(const core::OrientedBox& box, v1::OrientedBox* out) {
  for (int i = 0; i < 3; ++i) out->add_centre(box.centre[i]);
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < 3; ++i) out->add_axes(box.axes(i, axis));
  }
  for (int i = 0; i < 3; ++i) out->add_extents_m(box.extents[i]);
}

core::Status ClassifySceneCloud(const core::Cloud& cloud, const core::SceneConfig& scene,
                                const core::PipelineConfig& pipeline, const ClassifyFn& classify,
                                const core::CancelFn& cancelled, v1::ClassifySceneResponse* out) {
  out->set_input_points(cloud.size());
  out->set_width(cloud.width);
  out->set_height(cloud.height);
  v1::SceneTiming* timing = out->mutable_timing();

  const auto segment_start = Clock::now();
  auto segmentation = core::SegmentScene(cloud, scene);
  if (!segmentation.ok()) return segmentation.status();
  timing->set_segment_ms(MsSince(segment_start));
  ToProto(segmentation->support, segmentation->has_support, out->mutable_support());

  double describe_ms = 0, classify_ms = 0;
  for (const core::SceneObject& object : segmentation->objects) {
    if (cancelled && cancelled()) return core::Cancelled("cancelled while classifying the scene");
    v1::SceneObject* o = out->add_objects();
    for (int i = 0; i < 3; ++i) o->add_centroid(object.centroid[i]);
    ToProto(object.box, o->mutable_box());
    o->set_points(object.point_count());
    o->mutable_indices()->Add(object.indices.begin(), object.indices.end());

    const auto describe_start = Clock::now();
    DescribeTiming unused;
    auto representation = DescribeTimed(ObjectCloud(cloud, object), pipeline, &unused);
    describe_ms += MsSince(describe_start);
    if (!representation.ok()) {
      o->set_error(representation.status().ToString());
      continue;
    }
    o->set_preprocessed_points(representation->cloud.size());
    for (const core::Primitive& p : representation->primitives) ToProto(p, o->add_primitives());

    const auto classify_start = Clock::now();
    auto classification = classify(*representation);
    classify_ms += MsSince(classify_start);
    if (!classification.ok()) {
      const core::StatusCode code = classification.status().code();
      if (code == core::StatusCode::kCancelled || code == core::StatusCode::kFailedPrecondition) {
        return classification.status();
      }
      o->set_error(classification.status().ToString());
      continue;
    }
    v1::ClassifyResponse ranked;  // reuse the Classify conversion for labels and neighbours
    ToProto(*classification, &ranked);
    *o->mutable_labels() = std::move(*ranked.mutable_labels());
    *o->mutable_nearest() = std::move(*ranked.mutable_nearest());
    o->set_label(ranked.label());
    o->set_confidence(ranked.confidence());
    o->set_nearest_label(ranked.nearest_label());
    o->set_calibrated(ranked.calibrated());
    for (const std::string& label : core::PredictedLabels(*classification)) o->add_predicted(label);
  }
  timing->set_describe_ms(describe_ms);
  timing->set_classify_ms(classify_ms);
  return core::Status::Ok();
}

}  // namespace affordance::server
