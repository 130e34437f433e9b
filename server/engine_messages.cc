#include "server/engine_messages.h"

#include "core/io/pcd_writer.h"
#include "server/proto_convert.h"

namespace affordance::server {
namespace {

// The helpers below overload ToProto too; without this they would hide the shared conversions.
using server::ToProto;

void ToProto(const engine::StageTiming& timing, v1::Timing* out) {
  out->set_fuse_ms(timing.fuse_ms);
  out->set_preprocess_ms(timing.preprocess_ms);
  out->set_describe_ms(timing.describe_ms);
  out->set_classify_ms(timing.classify_ms);
}

void ToProto(const engine::InstanceEntry& entry, v1::InstanceSummary* out) {
  ToProto(*entry.instance, entry.metadata, entry.record, out);
  out->set_points(entry.cloud_points);
}

void ToProto(const engine::SceneObjectResult& result, v1::SceneObject* out) {
  const core::SceneObject& object = result.object;
  for (int i = 0; i < 3; ++i) out->add_centroid(object.centroid[i]);
  ToProto(object.box, out->mutable_box());
  out->set_points(object.point_count());
  out->mutable_indices()->Add(object.indices.begin(), object.indices.end());
  if (result.preprocessed_points > 0) out->set_preprocessed_points(result.preprocessed_points);
  for (const core::Primitive& p : result.primitives) ToProto(p, out->add_primitives());
  if (!result.error.ok()) out->set_error(result.error.ToString());
  if (!result.classification) return;
  v1::ClassifyResponse ranked;  // the Classify conversion for labels, neighbours and the answer
  ToProto(*result.classification, &ranked);
  *out->mutable_labels() = std::move(*ranked.mutable_labels());
  *out->mutable_nearest() = std::move(*ranked.mutable_nearest());
  out->set_label(ranked.label());
  out->set_confidence(ranked.confidence());
  out->set_nearest_label(ranked.nearest_label());
  out->set_calibrated(ranked.calibrated());
  for (const std::string& label : core::PredictedLabels(*result.classification)) {
    out->add_predicted(label);
  }
}

}  // namespace

engine::ClassifyOverrides FromProto(const v1::ClassifyOptions& options) {
  return {options.similarity(), options.k()};
}

engine::ForgetRequest FromProto(const v1::ForgetRequest& request) {
  engine::ForgetRequest forget;
  forget.dry_run = request.dry_run();
  if (request.target_case() == v1::ForgetRequest::kId) forget.target = request.id();
  if (request.target_case() == v1::ForgetRequest::kLabel) forget.target = request.label();
  return forget;
}

engine::ListRequest FromProto(const v1::ListInstancesRequest& request) {
  return {request.label(), request.page_size(), request.page_token()};
}

engine::TeachInput FromProto(const v1::TeachRequest& request) {
  engine::TeachInput input;
  input.labels.assign(request.labels().begin(), request.labels().end());
  input.metadata.name = request.name();
  input.metadata.source = request.source();
  input.metadata.note = request.note();
  input.force_store = request.force_store();
  input.skip_duplicate = request.skip_duplicate();
  return input;
}

void ToProto(const engine::TeachResult& result, v1::TeachResponse* out) {
  if (result.duplicate_of != 0) {
    out->set_duplicate_of(result.duplicate_of);
    return;
  }
  out->set_id(result.id);
  out->set_stored(result.stored);
  out->set_correct(result.correct);
  for (core::InstanceId id : result.dropped) out->add_dropped(id);
  for (const core::ViewAlignment& a : result.alignments) ToProto(a, out->add_views());
  ToProto(result.timing, out->mutable_timing());
}

void ToProto(const engine::ClassifyResult& result, v1::ClassifyResponse* out) {
  ToProto(result.classification, out);
  for (const core::Primitive& p : result.primitives) ToProto(p, out->add_primitives());
  out->set_input_points(result.input_points);
  out->set_preprocessed_points(result.preprocessed_points);
  out->set_object_points(result.object_points);
  for (const core::ViewAlignment& a : result.alignments) ToProto(a, out->add_views());
  ToProto(result.timing, out->mutable_timing());
}

void ToProto(const engine::SceneResult& result, v1::ClassifySceneResponse* out) {
  out->set_input_points(result.input_points);
  out->set_width(result.width);
  out->set_height(result.height);
  ToProto(result.support, result.has_support, out->mutable_support());
  for (const engine::SceneObjectResult& object : result.objects) {
    ToProto(object, out->add_objects());
  }
  v1::SceneTiming* timing = out->mutable_timing();
  timing->set_segment_ms(result.segment_ms);
  timing->set_describe_ms(result.describe_ms);
  timing->set_classify_ms(result.classify_ms);
  v1::SceneProfile* profile = out->mutable_profile();
  profile->set_segment_voxel_grid_ms(result.segment_profile.voxel_grid_ms);
  profile->set_segment_support_ms(result.segment_profile.support_ms);
  profile->set_segment_clusters_ms(result.segment_profile.clusters_ms);
  profile->set_segment_merge_ms(result.segment_profile.merge_ms);
  profile->set_segment_objects_ms(result.segment_profile.objects_ms);
  profile->set_describe_preprocess_ms(result.preprocess_ms);
  profile->set_describe_features_ms(result.features_ms);
  profile->set_classify_ms(result.classify_ms);
  profile->set_review_ms(result.review_ms);
}

void ToProto(const engine::InstancePage& page, v1::ListInstancesResponse* out) {
  out->set_total(page.total);
  for (const engine::InstanceEntry& entry : page.entries) ToProto(entry, out->add_instances());
  out->set_next_page_token(page.next_page_token);
}

void ToProto(const engine::InstanceEntry& entry, bool include_cloud, v1::GetInstanceResponse* out) {
  ToProto(entry, out->mutable_instance());
  const core::Representation& rep = entry.instance->representation;
  for (const core::Primitive& p : rep.primitives) ToProto(p, out->add_primitives());
  for (float d : rep.descriptor) out->add_shape_descriptor(d);
  if (include_cloud) {
    core::Cloud cloud;
    cloud.points = rep.cloud;
    cloud.width = static_cast<std::uint32_t>(rep.cloud.size());
    out->set_cloud_pcd(core::WritePcd(cloud, core::PcdEncoding::kBinary));
  }
}

void ToProto(const engine::EngineStatus& status, v1::GetStatusResponse* out) {
  out->set_uptime_s(status.uptime_s);
  out->set_serving(status.serving);
  out->set_schema_version(status.schema_version);
  out->set_similarity(core::SimilarityKindName(status.learner.similarity));
  out->set_learner(core::LearnerKindName(status.learner.learner));
  out->set_k(status.learner.k);
  out->set_instances(static_cast<std::int64_t>(status.instances));
  out->set_store_error(status.store_error);
  for (const auto& [label, count] : status.labels) (*out->mutable_labels())[label] = count;
  if (!status.store_path.empty()) {
    out->set_store_path(status.store_path);
    out->set_store_size_bytes(status.store_size_bytes);
  }
}

void ToProto(const core::Cloud& cloud, const CapturedCloud& meta, v1::CaptureResponse* out) {
  out->set_cloud_pcd(core::WritePcd(cloud, core::PcdEncoding::kBinary));
  out->set_width(cloud.width);
  out->set_height(cloud.height);
  out->set_valid_points(meta.valid_points);
  out->set_frames(meta.frames);
  out->set_timestamp_us(meta.timestamp_us);
  out->set_device_timestamp(meta.device_timestamp);
  out->set_capture_ms(meta.capture_ms);
}

void ToProto(const engine::ReviewSummary& summary, v1::ReviewItem* out) {
  out->set_id(summary.id);
  out->set_created_unix_ms(summary.created_unix_ms);
  out->set_answer(summary.answer);
  out->set_nearest_label(summary.nearest_label);
  out->set_confidence(summary.confidence);
  for (const core::LabelScore& guess : summary.guesses) {
    v1::LabelScore* g = out->add_guesses();
    g->set_label(guess.label);
    g->set_score(guess.score);
  }
  out->set_origin(summary.origin);
  out->set_points(static_cast<std::uint32_t>(summary.points));
}

}  // namespace affordance::server
