#include "server/proto_convert.h"

#include "core/learning/calibration.h"

namespace affordance::server {

void ToProto(const core::Primitive& primitive, v1::Primitive* out) {
  out->set_type(core::PrimitiveTypeName(primitive.type));
  out->set_inliers(primitive.inliers);
  out->set_area_m2(primitive.area_m2);
  out->set_volume_m3(primitive.volume_m3);
  out->set_radius_m(primitive.radius());
  for (float c : primitive.coefficients) out->add_coefficients(c);
  for (int i = 0; i < 3; ++i) out->add_centroid(primitive.centroid[i]);
  for (int i = 0; i < 3; ++i) out->add_extent_m(primitive.extent_m[i]);
  out->set_points(static_cast<int>(primitive.points.size()));
}

void ToProto(const core::Classification& classification, v1::ClassifyResponse* out) {
  for (const core::LabelScore& score : classification.labels) {
    v1::LabelScore* s = out->add_labels();
    s->set_label(score.label);
    s->set_score(score.score);
  }
  for (const core::Neighbour& neighbour : classification.nearest) {
    v1::Neighbour* n = out->add_nearest();
    n->set_id(neighbour.id);
    for (const std::string& label : neighbour.labels) n->add_labels(label);
    n->set_similarity(neighbour.similarity);
  }
  const core::OpenSetAnswer answer = classification.open_set
                                         ? *classification.open_set
                                         : core::Calibration::Uncalibrated(classification);
  out->set_label(answer.label);
  out->set_confidence(answer.confidence);
  out->set_nearest_label(answer.nearest_label);
  out->set_calibrated(answer.calibrated);
}

void ToProto(const core::Instance& instance, const storage::InstanceMetadata& metadata,
             const core::ClassificationRecord& record, v1::InstanceSummary* out) {
  out->set_id(instance.id);
  for (const std::string& label : instance.labels) out->add_labels(label);
  out->set_name(metadata.name);
  out->set_source(metadata.source);
  out->set_note(metadata.note);
  out->set_content_sha256(metadata.content_sha256);
  out->set_created_unix_ms(metadata.created_unix_ms);
  out->set_primitives(static_cast<int>(instance.representation.primitives.size()));
  out->set_points(instance.representation.cloud.size());
  out->set_attempts(record.attempts);
  out->set_successes(record.successes);
}

void ToProto(const Limits& limits, v1::Limits* out) {
  out->set_max_cloud_bytes(limits.max_cloud_bytes);
  out->set_max_points(limits.max_points);
  out->set_max_concurrent_requests(limits.max_concurrent_requests);
  out->set_max_labels(limits.max_labels);
  out->set_max_label_length(limits.max_label_length);
}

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

void ToProto(const core::ViewAlignment& alignment, v1::ViewAlignment* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out->add_transform(alignment.T_reference_view(r, c));
  out->set_overlap(alignment.overlap);
  out->set_rms_m(alignment.rms_m);
}

}  // namespace affordance::server
