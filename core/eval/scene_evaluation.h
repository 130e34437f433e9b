#pragma once
// Raw-scene evaluation (`affordance eval --scenes MANIFEST.csv [--train OBJECTS.csv]`): segment
// every frame of a manifest, score the segments against the frame's per-point ground truth
// (core/scene/segmentation_metrics.h), and -- given a knowledge base -- classify every segment
// end to end and score the classification of each ground-truth object that a segment recovers
// (IoU >= metrics.iou_threshold) against that object's labels.
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/learning/learner.h"
#include "core/pipeline/pipeline.h"
#include "core/scene/scene.h"
#include "core/scene/segmentation_metrics.h"
#include "core/status.h"

namespace affordance::core {

// A CSV with a header holding a `file` column (other columns ignored), paths relative to the
// manifest; returns the resolved paths. NotFound / InvalidArgument as ReadManifest.
StatusOr<std::vector<std::string>> ReadSceneManifest(const std::string& csv_path);

// (frame file stem, object id k) -> sorted, unique labels.
using ObjectLabels = std::map<std::pair<std::string, int>, std::vector<std::string>>;
// From a CSV with `frame`, `object` and `label` columns (mOSD learn/index.csv); rows with an
// empty label are skipped; `label` may hold several labels separated by ';'.
StatusOr<ObjectLabels> ReadObjectLabels(const std::string& csv_path);

struct SceneEvalOptions {
  SceneConfig scene;
  PipelineConfig pipeline;
  ReadLimits read_limits;
  SegmentationMetricsOptions metrics;
};

struct SceneEvalReport {
  int frames = 0;
  int objects = 0;  // ground-truth objects
  int predicted = 0;
  int recovered = 0;
  double recall_iou50 = 0;  // recovered / objects (at metrics.iou_threshold)
  int over_segmented = 0, under_segmented = 0, false_positives = 0;
  double segment_ms_p50 = 0, segment_ms_p99 = 0;  // SegmentScene alone, per frame
  // With a knowledge base only:
  bool classified = false;
  int labelled_recovered = 0;      // recovered GT objects that carry labels
  int correct = 0;                 // of those, predicted label set == true label set
  double accuracy = 0;             // correct / labelled_recovered
  int labelled_objects = 0;        // GT objects that carry labels (recovered or not)
  double end_to_end_accuracy = 0;  // correct / labelled_objects (a missed object counts wrong)
  // ClassifyScene per frame: decode the file's bytes, segment, describe and classify every object.
  double classify_ms_p50 = 0, classify_ms_p99 = 0;
  std::map<std::string, std::map<std::string, int>> confusion;  // true set -> predicted set
  std::vector<std::string> skipped;  // frames that could not be read or segmented, with reason
};

struct ClassifiedObject {
  SceneObject object;
  Status status;                       // describing or classifying this object failed
  Classification classification;       // valid when status.ok()
  std::vector<std::string> predicted;  // PredictedLabels(classification); empty on failure
};

struct SceneClassification {
  SceneSegmentation segmentation;
  std::vector<ClassifiedObject> objects;  // in segmentation.objects' order
};

// Segments the frame and classifies every object (core::Describe of its points, then
// Learner::Classify). Errors: those of SegmentScene; per-object failures are in `status`.
StatusOr<SceneClassification> ClassifyScene(const Cloud& cloud, const SceneConfig& scene,
                                            const PipelineConfig& pipeline, const Learner& learner);
// Classifies the objects of an existing segmentation of `cloud`.
SceneClassification ClassifySegments(const Cloud& cloud, SceneSegmentation segmentation,
                                     const PipelineConfig& pipeline, const Learner& learner);
// The same from a frame's file bytes (PCD or PLY).
StatusOr<SceneClassification> ClassifyScene(std::string_view bytes, const SceneConfig& scene,
                                            const PipelineConfig& pipeline, const Learner& learner,
                                            const ReadLimits& limits = {});

// frames: paths of labelled frames (per-point `label`, see segmentation_metrics.h). Frames that
// fail are listed in `skipped` and left out. knowledge_base may be null (segmentation only);
// labels may be null (then no object is labelled and accuracy stays 0). InvalidArgument if no
// frame could be evaluated.
StatusOr<SceneEvalReport> EvaluateScenes(const std::vector<std::string>& frames,
                                         const SceneEvalOptions& options,
                                         const Learner* knowledge_base = nullptr,
                                         const ObjectLabels* labels = nullptr);

}  // namespace affordance::core
