#pragma once
// What the knowledge engine (engine/knowledge_engine.h) takes and gives: plain C++ values, no
// transport. The gRPC adapter (server/) converts affordance.v1 messages to and from these.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/cloud.h"
#include "core/fusion/view_fusion.h"
#include "core/learning/instance.h"
#include "core/learning/learner.h"
#include "core/primgeom/primitive.h"
#include "core/scene/scene.h"
#include "storage/knowledge_store.h"

namespace affordance::engine {

// A call's own similarity and k ("" and 0: the configured ones). Calls that override either are
// answered uncalibrated: the open-set calibration holds for the configured learner only.
struct ClassifyOverrides {
  std::string similarity;
  int k = 0;
};

// Milliseconds spent in each stage of a call (0 for a stage it did not run).
struct StageTiming {
  double fuse_ms = 0;
  double preprocess_ms = 0;
  double describe_ms = 0;
  double classify_ms = 0;  // Teach: planning under the lock and the durable commit
};

struct TeachInput {
  core::Cloud cloud;
  std::vector<core::Cloud> views;  // further views of the same object, fused with `cloud`
  std::vector<std::string> labels;
  storage::InstanceMetadata metadata;  // content_sha256 as the caller hashed the upload
  bool force_store = false;
  bool skip_duplicate = false;  // content already taught: answer duplicate_of, teach nothing
};

struct TeachResult {
  core::InstanceId duplicate_of = 0;  // non-zero: skip_duplicate found it, nothing was taught
  core::InstanceId id = 0;            // 0 when not stored
  bool stored = false;
  bool correct = false;  // the knowledge base already classified it right
  std::vector<core::InstanceId> dropped;
  std::vector<core::ViewAlignment> alignments;  // one per further view
  std::size_t preprocessed_points = 0;
  StageTiming timing;
};

struct ClassifyInput {
  core::Cloud cloud;
  std::vector<core::Cloud> views;
  ClassifyOverrides overrides;
};

struct ClassifyResult {
  core::Classification classification;
  std::vector<core::Primitive> primitives;  // the query's PrimGeom description
  std::size_t input_points = 0;             // summed over the views
  std::size_t preprocessed_points = 0;
  std::size_t object_points = 0;  // after object isolation
  std::vector<core::ViewAlignment> alignments;
  StageTiming timing;
};

// One segmented object of a scene: classified, or `error` saying why it could not be.
struct SceneObjectResult {
  core::SceneObject object;
  core::Status error;
  std::size_t preprocessed_points = 0;
  std::vector<core::Primitive> primitives;
  std::optional<core::Classification> classification;
};

struct SceneResult {
  std::size_t input_points = 0;
  std::uint32_t width = 0, height = 0;
  bool has_support = false;
  core::SupportPlane support;
  std::vector<SceneObjectResult> objects;  // largest first
  // describe_ms and classify_ms: wall time of each phase over every object (run in parallel).
  double segment_ms = 0, describe_ms = 0, classify_ms = 0;
  core::SegmentationProfile segment_profile;  // segment_ms by stage
  // Of describe_ms: summed over the objects, scaled down to describe_ms where threads overlapped.
  double preprocess_ms = 0, features_ms = 0;
  double review_ms = 0;  // offering uncertain answers to the review queue (its durable writes)
};

// Forget one instance by id, or every instance carrying a label; dry_run only names them.
struct ForgetRequest {
  std::variant<std::monostate, core::InstanceId, std::string> target;
  bool dry_run = false;
};

// An instance as listed: shared and immutable, so it can be read after the engine's lock is gone.
struct InstanceEntry {
  std::shared_ptr<const core::Instance> instance;
  storage::InstanceMetadata metadata;
  core::ClassificationRecord record;
  std::size_t cloud_points = 0;  // of the stored cloud, also while it is not loaded (Load)
};

struct ListRequest {
  std::string label;       // only instances carrying it; empty = all
  int page_size = 0;       // 0 = 100; at most 1000
  std::string page_token;  // a page's next_page_token; empty = from the start
};

struct InstancePage {
  std::vector<InstanceEntry> entries;  // ascending id
  std::int64_t total = 0;              // matching instances over all pages
  std::string next_page_token;         // empty on the last page
};

struct BackupResult {
  std::string path;
  std::int64_t size_bytes = 0;
  double duration_ms = 0;
};

struct EngineStatus {
  bool serving = false;
  double uptime_s = 0;
  core::LearnerConfig learner;
  std::size_t instances = 0;
  std::map<std::string, int> labels;
  std::string store_path;  // empty once closed
  std::int64_t store_size_bytes = 0;
  int schema_version = 0;
  std::string store_error;  // why the store cannot be reached; empty while it can (not degraded)
};

}  // namespace affordance::engine
