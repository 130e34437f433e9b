// Segmentation metrics on hand-built labellings whose IoU and split/merge counts are known.
#include <gtest/gtest.h>

#include "core/scene/segmentation_metrics.h"

namespace affordance::core {
namespace {

std::vector<std::uint32_t> Range(std::uint32_t begin, std::uint32_t end) {
  std::vector<std::uint32_t> r;
  for (std::uint32_t i = begin; i < end; ++i) r.push_back(i);
  return r;
}

// 0..9 table (label 1), 10..29 object 1 (label 10..19 all mean object 1), 30..39 object 2,
// 40..49 unlabelled.
std::vector<std::uint32_t> Labels() {
  std::vector<std::uint32_t> labels(50, 0);
  for (int i = 0; i < 10; ++i) labels[i] = 1;
  for (int i = 10; i < 30; ++i) labels[i] = 10 + (i % 3);
  for (int i = 30; i < 40; ++i) labels[i] = 20;
  return labels;
}

TEST(SegmentationMetrics, PerfectSegmentationRecoversAll) {
  const auto m = EvaluateSegmentation(Labels(), {Range(10, 30), Range(30, 40)});
  EXPECT_EQ(m.gt_objects, 2);
  EXPECT_EQ(m.predicted, 2);
  EXPECT_EQ(m.recovered, 2);
  EXPECT_DOUBLE_EQ(m.recall(), 1.0);
  EXPECT_EQ(m.best_iou, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(m.over_segmented, 0);
  EXPECT_EQ(m.under_segmented, 0);
  EXPECT_EQ(m.false_positives, 0);
}

TEST(SegmentationMetrics, IoUCountsTablePointsInTheSegment) {
  // Object 2 plus 10 table points: IoU 10/20 = 0.5 (recovered at >= 0.5); object 1 half: 0.5.
  const auto m = EvaluateSegmentation(Labels(), {Range(0, 10), Range(20, 30)});
  ASSERT_EQ(m.best_iou.size(), 2u);
  EXPECT_DOUBLE_EQ(m.best_iou[0], 0.5);  // {20..29} vs {10..29}
  EXPECT_DOUBLE_EQ(m.best_iou[1], 0.0);
  EXPECT_EQ(m.recovered, 1);
  EXPECT_EQ(m.false_positives, 1);  // the table segment
  auto strict = SegmentationMetricsOptions{};
  strict.iou_threshold = 0.6;
  EXPECT_EQ(EvaluateSegmentation(Labels(), {Range(20, 30)}, strict).recovered, 0);
}

TEST(SegmentationMetrics, SplitAndMergeAreCounted) {
  // Object 1 split 15/5 (both >= 10%), and the 5-piece merged with all of object 2.
  const auto m = EvaluateSegmentation(Labels(), {Range(10, 25), Range(25, 40)});
  EXPECT_EQ(m.over_segmented, 1);
  EXPECT_EQ(m.under_segmented, 1);
  EXPECT_DOUBLE_EQ(m.best_iou[0], 15.0 / 20.0);
  EXPECT_DOUBLE_EQ(m.best_iou[1], 10.0 / 15.0);
  // A sliver below share_fraction is neither a split nor a merge.
  const auto sliver = EvaluateSegmentation(Labels(), {Range(10, 29), Range(29, 40)});
  EXPECT_EQ(sliver.over_segmented, 0);
  EXPECT_EQ(sliver.under_segmented, 0);
}

TEST(SegmentationMetrics, AddAggregatesFramesAndIgnoresBadIndices) {
  SegmentationMetrics total;
  total.Add(EvaluateSegmentation(Labels(), {Range(10, 30)}));
  total.Add(EvaluateSegmentation(Labels(), {{30, 31, 1000000}}));
  EXPECT_EQ(total.gt_objects, 4);
  EXPECT_EQ(total.recovered, 1);
  EXPECT_EQ(total.best_iou.size(), 4u);
  EXPECT_DOUBLE_EQ(total.recall(), 0.25);
  EXPECT_EQ(EvaluateSegmentation({}, std::vector<std::vector<std::uint32_t>>{}).recall(), 0.0);
}

}  // namespace
}  // namespace affordance::core
