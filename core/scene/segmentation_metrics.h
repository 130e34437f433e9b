#pragma once
// Scoring predicted object segments against per-point ground-truth labels (mOSD convention:
// 0 = invalid / unlabelled, 1..9 = supporting surface, label >= 10 -> object label / 10).
// Definitions (all counts over ground-truth objects G and predicted segments P, as point sets):
//   IoU(P, G)          = |P n G| / |P u G|; per G its best IoU over all P.
//   recovered          : best IoU >= iou_threshold (recall = recovered / GT objects).
//   over-segmented G   : >= 2 segments each holding >= share_fraction of G's points.
//   under-segmented P  : holds >= share_fraction of the points of each of >= 2 GT objects.
//   false positive P   : IoU < iou_threshold with every GT object.
// Callers set the labels of invalid (non-finite) points to 0 so that unreachable points do not
// count against a method.
#include <cstdint>
#include <vector>

#include "core/scene/scene.h"

namespace affordance::core {

struct SegmentationMetricsOptions {
  double iou_threshold = 0.5;
  double share_fraction = 0.10;
  std::uint32_t object_label_divisor = 10;  // object id = label / divisor for label >= divisor
};

struct SegmentationMetrics {
  int gt_objects = 0;
  int predicted = 0;
  int recovered = 0;
  int over_segmented = 0;
  int under_segmented = 0;
  int false_positives = 0;
  std::vector<double> best_iou;  // one per GT object, in ascending object id
  double recall() const { return gt_objects > 0 ? static_cast<double>(recovered) / gt_objects : 0; }
  // Sums counts and concatenates best_iou (to aggregate frames).
  void Add(const SegmentationMetrics& other);
};

// segments: indices into the labelled cloud; InvalidArgument-free: out-of-range indices are
// ignored (they cannot match any label).
SegmentationMetrics EvaluateSegmentation(const std::vector<std::uint32_t>& labels,
                                         const std::vector<std::vector<std::uint32_t>>& segments,
                                         const SegmentationMetricsOptions& options = {});
SegmentationMetrics EvaluateSegmentation(const std::vector<std::uint32_t>& labels,
                                         const std::vector<SceneObject>& objects,
                                         const SegmentationMetricsOptions& options = {});

}  // namespace affordance::core
