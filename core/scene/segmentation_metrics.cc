#include "core/scene/segmentation_metrics.h"

#include <algorithm>
#include <map>

namespace affordance::core {

void SegmentationMetrics::Add(const SegmentationMetrics& o) {
  gt_objects += o.gt_objects;
  predicted += o.predicted;
  recovered += o.recovered;
  over_segmented += o.over_segmented;
  under_segmented += o.under_segmented;
  false_positives += o.false_positives;
  best_iou.insert(best_iou.end(), o.best_iou.begin(), o.best_iou.end());
}

SegmentationMetrics EvaluateSegmentation(const std::vector<std::uint32_t>& labels,
                                         const std::vector<std::vector<std::uint32_t>>& segments,
                                         const SegmentationMetricsOptions& options) {
  const std::uint32_t divisor = std::max<std::uint32_t>(options.object_label_divisor, 1);
  std::map<std::uint32_t, std::size_t> gt_size;  // object id -> points
  for (std::uint32_t label : labels) {
    if (label >= divisor) ++gt_size[label / divisor];
  }
  std::vector<std::uint32_t> ids;
  for (const auto& [id, size] : gt_size) ids.push_back(id);
  auto slot = [&](std::uint32_t id) {
    return static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
  };

  // overlap[s][g] = |P_s n G_g|
  std::vector<std::vector<std::size_t>> overlap(segments.size(),
                                                std::vector<std::size_t>(ids.size(), 0));
  std::vector<std::size_t> segment_size(segments.size(), 0);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (std::uint32_t i : segments[s]) {
      if (i >= labels.size()) continue;
      ++segment_size[s];
      if (labels[i] >= divisor) ++overlap[s][slot(labels[i] / divisor)];
    }
  }

  SegmentationMetrics m;
  m.gt_objects = static_cast<int>(ids.size());
  m.predicted = static_cast<int>(segments.size());
  std::vector<double> best_for_segment(segments.size(), 0.0);
  for (std::size_t g = 0; g < ids.size(); ++g) {
    const double g_size = static_cast<double>(gt_size[ids[g]]);
    double best = 0;
    int holders = 0;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      const double inter = static_cast<double>(overlap[s][g]);
      const double uni = g_size + static_cast<double>(segment_size[s]) - inter;
      const double iou = uni > 0 ? inter / uni : 0;
      best = std::max(best, iou);
      best_for_segment[s] = std::max(best_for_segment[s], iou);
      if (inter >= options.share_fraction * g_size && inter > 0) ++holders;
    }
    m.best_iou.push_back(best);
    if (best >= options.iou_threshold) ++m.recovered;
    if (holders >= 2) ++m.over_segmented;
  }
  for (std::size_t s = 0; s < segments.size(); ++s) {
    int objects_held = 0;
    for (std::size_t g = 0; g < ids.size(); ++g) {
      const double g_size = static_cast<double>(gt_size[ids[g]]);
      if (overlap[s][g] > 0 &&
          static_cast<double>(overlap[s][g]) >= options.share_fraction * g_size) {
        ++objects_held;
      }
    }
    if (objects_held >= 2) ++m.under_segmented;
    if (best_for_segment[s] < options.iou_threshold) ++m.false_positives;
  }
  return m;
}

SegmentationMetrics EvaluateSegmentation(const std::vector<std::uint32_t>& labels,
                                         const std::vector<SceneObject>& objects,
                                         const SegmentationMetricsOptions& options) {
  std::vector<std::vector<std::uint32_t>> segments;
  segments.reserve(objects.size());
  for (const SceneObject& o : objects) segments.push_back(o.indices);
  return EvaluateSegmentation(labels, segments, options);
}

}  // namespace affordance::core
