#pragma once
// `affordance eval --crops INDEX.csv`: classification of detector-style box crops. For every
// labelled object of the mOSD learn frames, the crop is every valid point of the raw frame inside
// the object's ground-truth axis-aligned box grown by margin_m: the object, plus the table and
// the bits of neighbours a detector's box takes with it. The learner is taught the clean cut-outs
// of the other frames (folds split by frame, so no frame is both taught and asked) and asked the
// crops; the clean cut-outs of the same folds are the reference. Both run without and with object
// isolation (core/pipeline/object_isolation.h), taught and asked with the same pipeline.
//
// INDEX.csv is mOSD's learn/index.csv: `file` (objects/<frame>_obj<k>.pcd, the clean cut-out),
// `label`; rows without a label are skipped. Frames are read from frames/<frame>.pcd next to it,
// with per-point labels (object = label / label_divisor); the cut-out's object is the one of its
// frame with as many valid points.
#include <string>
#include <vector>

#include "core/eval/evaluation.h"

namespace affordance::core {

struct CropEvalOptions {
  EvalOptions eval;  // eval.pipeline.isolation holds the isolation settings of the "on" rows
  float margin_m = 0.03f;
  int folds = 5;
  std::uint32_t label_divisor = 10;
  std::string frames_dir;  // empty: frames/ next to INDEX.csv
};

struct CropEvalRow {
  std::string queried;  // clean | crop
  bool isolation = false;
  int correct = 0, n = 0;
  double accuracy = 0;
};

// Crops after preprocessing, and what isolation kept of them, judged by the ground-truth label
// of the nearest raw point: precision = share of kept points that are the object's, recall =
// share of the object's points that were kept; crop_precision = the object's share of the whole
// crop. Means over the crops.
struct IsolationSummary {
  int crops = 0;
  double crop_points = 0, kept_points = 0, object_points = 0;
  double crop_precision = 0, precision = 0, recall = 0, precision_min = 1, recall_min = 1;
  int fell_back = 0;
  double planes_removed = 0;
  double isolate_ms_p50 = 0;
};

// One crop asked with isolation: what isolation kept (judged as in IsolationSummary) and how
// the open set judged it (OpenSetOutcome).
struct CropOutcome {
  std::string path;  // the clean cut-out's file
  std::size_t kept = 0;
  int planes_removed = 0;
  double precision = 0, recall = 0;
  double support = 0;  // share of the kept points that are the support (labels below the divisor)
  double novelty_ratio = 0;  // < 1: too far from the base's instances
  bool rejected = false, right = false;
};

struct CropEvalReport {
  int frames = 0, objects = 0, folds = 0;
  std::vector<CropEvalRow> rows;
  IsolationSummary isolation;
  int clean_kept_all = 0;          // clean cut-outs isolation left whole
  double clean_kept_fraction = 0;  // mean share of a clean cut-out's points isolation keeps
  std::vector<std::string> wrong;  // crops misclassified with isolation, "truth -> predicted xN"
  std::vector<CropOutcome> crops;  // every crop asked with isolation, in index order
  std::vector<std::string> skipped;
};

StatusOr<CropEvalReport> EvaluateCrops(const std::string& index_csv,
                                       const CropEvalOptions& options);

// Isolation alone, on frames that carry per-point ground truth but no shape labels (mOSD's
// validation frames): every object of every frame cropped as above (eval.threads frames at a
// time). Frames that cannot be read are listed in *skipped.
StatusOr<IsolationSummary> EvaluateCropIsolation(const std::vector<std::string>& frame_paths,
                                                 const CropEvalOptions& options,
                                                 std::vector<std::string>* skipped);

// The points of `frame` inside the axis-aligned box of object `object_id` (points whose label /
// divisor equals it) grown by margin_m, with their labels. Empty when the object has no point.
// `image`: the same crop as the frame's image patch that holds it (the pixels inside the box,
// NaN elsewhere, with their labels), when the frame is organized; otherwise empty.
struct Crop {
  Points points;
  std::vector<std::uint32_t> label;
  Cloud image;
};
Crop CropAroundObject(const Cloud& frame, std::uint32_t object_id, float margin_m,
                      std::uint32_t divisor);
// What isolation (options.eval.pipeline) keeps of each crop, judged as above against the
// crop's labels: object ids[i] is the object of crops[i] (label / options.label_divisor).
IsolationSummary MeasureCropIsolation(const std::vector<Crop>& crops,
                                      const std::vector<std::uint32_t>& ids,
                                      const CropEvalOptions& options);
// The ground-truth object of `frame` (label / divisor) that `clean` was cut out of: the one with
// as many valid points (mOSD's file numbers are not the labels: labels 1-9 are the table). 0 if
// none.
std::uint32_t GroundTruthId(const Cloud& frame, const Cloud& clean, std::uint32_t divisor);

}  // namespace affordance::core
