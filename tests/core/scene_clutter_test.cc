// SegmentScene on cluttered synthetic Kinect frames whose ground truth is known by construction:
// 640x480 organized frames ray-cast from boxes on a table (pinhole f = 525 px, 0.8 m above the
// table, looking 35 degrees down), with per-pixel labels in the mOSD convention (1 = table,
// 10 * k = box k). Each case checks the stage that handles it by switching it off as well.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/segmentation_metrics.h"

namespace affordance::core {
namespace {

struct Box {
  Eigen::Vector3f lo, hi;  // table frame: x right, y away from the sensor, z up (m)
  std::uint32_t rgb;
  int object = 0;  // ground-truth object id; 0 = the box's own (its index + 1)
};

// Ray-casts the table (|x| <= 0.5, 0.2 <= y <= 1.3, z = 0) and the boxes.
Cloud RenderFrame(const std::vector<Box>& boxes) {
  const Eigen::AngleAxisf pitch(-35.0f * static_cast<float>(M_PI) / 180.0f,
                                Eigen::Vector3f::UnitX());
  Eigen::Matrix3f level;  // sensor axes (x right, y down, z forward) in the table frame
  level << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const Eigen::Matrix3f sensor_to_table = pitch.toRotationMatrix() * level;
  const Eigen::Vector3f eye(0, 0, 0.8f);
  Cloud cloud;
  cloud.width = 640;
  cloud.height = 480;
  cloud.points.assign(640 * 480, Point::Constant(NAN));
  cloud.rgb.assign(cloud.points.size(), 0);
  cloud.label.assign(cloud.points.size(), 0);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3f ray = Eigen::Vector3f((u - 319.5f) / 525, (v - 239.5f) / 525, 1);
      const Eigen::Vector3f d = sensor_to_table * ray;
      float best = INFINITY;
      std::uint32_t label = 0, rgb = 0;
      if (d.z() < 0) {
        const float t = -eye.z() / d.z();
        const Eigen::Vector3f p = eye + t * d;
        if (std::abs(p.x()) <= 0.5f && p.y() >= 0.2f && p.y() <= 1.3f) {
          best = t;
          label = 1;
          rgb = 0x808080;
        }
      }
      for (std::size_t b = 0; b < boxes.size(); ++b) {  // slab test
        float t0 = 0, t1 = INFINITY;
        for (int a = 0; a < 3; ++a) {
          const float ta = (boxes[b].lo[a] - eye[a]) / d[a], tb = (boxes[b].hi[a] - eye[a]) / d[a];
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
        }
        if (t0 <= t1 && t0 < best) {
          best = t0;
          label = static_cast<std::uint32_t>(10 * (boxes[b].object > 0 ? boxes[b].object : b + 1));
          rgb = boxes[b].rgb;
        }
      }
      if (label == 0) continue;
      const std::size_t i = static_cast<std::size_t>(v) * 640 + u;
      cloud.points[i] = best * ray;  // the sensor-frame point (ray has z = 1)
      cloud.rgb[i] = rgb;
      cloud.label[i] = label;
    }
  }
  return cloud;
}

Box Make(float x, float y, float z, float sx, float sy, float sz, std::uint32_t rgb) {
  return {{x - sx / 2, y - sy / 2, z}, {x + sx / 2, y + sy / 2, z + sz}, rgb, 0};
}

SegmentationMetrics Score(const Cloud& frame, const SceneConfig& config) {
  StatusOr<std::vector<SceneObject>> objects = ExtractObjects(frame, config);
  EXPECT_TRUE(objects.ok()) << objects.status().ToString();
  return objects.ok() ? EvaluateSegmentation(frame.label, *objects) : SegmentationMetrics{};
}

TEST(SceneClutter, StackedPairIsSplitAtTheConcaveJunction) {
  // A small box standing on a large one, the same colour: only the shape tells them apart.
  const Cloud frame = RenderFrame({Make(0, 0.75f, 0, 0.30f, 0.20f, 0.10f, 0xc04040),
                                   Make(0, 0.75f, 0.10f, 0.16f, 0.12f, 0.08f, 0xc04040)});
  const SegmentationMetrics m = Score(frame, SceneConfig{});
  EXPECT_EQ(m.gt_objects, 2);
  EXPECT_EQ(m.recovered, 2);
  EXPECT_EQ(m.under_segmented, 0);
  for (double iou : m.best_iou) EXPECT_GT(iou, 0.9);

  SceneConfig euclidean;
  euclidean.split_concave = false;
  const SegmentationMetrics merged = Score(frame, euclidean);
  EXPECT_EQ(merged.under_segmented, 1);
  EXPECT_LT(merged.recovered, 2);
}

TEST(SceneClutter, StackedBooksOfDifferentColoursAreSplitAtTheColourEdge) {
  // Two thin boxes (books) stacked with parallel tops: a shallow step, different covers. The
  // colour cut alone: the depth edges also cut this step, and with them on a sliver of the lower
  // book's top (12% of it) ends up in the upper book's segment through the containment merge.
  const Cloud frame = RenderFrame({Make(0, 0.75f, 0, 0.26f, 0.20f, 0.03f, 0xd03020),
                                   Make(0.01f, 0.77f, 0.03f, 0.22f, 0.16f, 0.03f, 0x2040d0)});
  SceneConfig config;
  config.depth_edge_sigmas = 0;
  ASSERT_GT(config.junction_colour_distance, 0);
  const SegmentationMetrics m = Score(frame, config);
  EXPECT_EQ(m.recovered, 2);
  EXPECT_EQ(m.under_segmented, 0);
  SceneConfig shape_only = config;
  shape_only.junction_colour_distance = 0;
  EXPECT_EQ(Score(frame, shape_only).under_segmented, 1);

  // Same covers: the colour test has nothing to cut, and the colour cut does not split a box.
  const Cloud plain = RenderFrame({Make(0, 0.75f, 0, 0.26f, 0.20f, 0.03f, 0xd03020)});
  const SegmentationMetrics one = Score(plain, config);
  EXPECT_EQ(one.recovered, 1);
  EXPECT_EQ(one.over_segmented, 0);
  EXPECT_EQ(one.false_positives, 0);
}

TEST(SceneClutter, StackedBooksStayApartAcrossTheSupportContact) {
  // The books above with the depth edges on: the edges leave a sliver of the lower book's top
  // that the containment merge hands to the upper book unless the support contact (the upper
  // book rests on the lower one) keeps them apart.
  const Cloud frame = RenderFrame({Make(0, 0.75f, 0, 0.26f, 0.20f, 0.03f, 0xd03020),
                                   Make(0.01f, 0.77f, 0.03f, 0.22f, 0.16f, 0.03f, 0x2040d0)});
  SceneConfig config;
  ASSERT_GT(config.depth_edge_sigmas, 0);
  config.containment_support_tolerance_m = 0.005f;
  const SegmentationMetrics m = Score(frame, config);
  EXPECT_EQ(m.gt_objects, 2);
  EXPECT_EQ(m.recovered, 2);
  EXPECT_EQ(m.under_segmented, 0);
  SceneConfig no_contact = config;
  no_contact.containment_support_tolerance_m = 0;
  EXPECT_EQ(Score(frame, no_contact).under_segmented, 1);
}

TEST(SceneClutter, ObjectSplitByAnOccluderIsJoined) {
  // A wide low box behind a tall thin post that cuts it in two in the image.
  const Cloud frame = RenderFrame({Make(0, 0.95f, 0, 0.40f, 0.10f, 0.15f, 0x40a040),
                                   Make(0, 0.65f, 0, 0.05f, 0.05f, 0.45f, 0x4040c0)});
  const SegmentationMetrics m = Score(frame, SceneConfig{});
  EXPECT_EQ(m.gt_objects, 2);
  EXPECT_EQ(m.recovered, 2);
  EXPECT_EQ(m.over_segmented, 0);
  EXPECT_EQ(m.under_segmented, 0);
  ASSERT_EQ(m.best_iou.size(), 2u);
  EXPECT_GT(m.best_iou[0], 0.9);  // the occluded box, whole

  SceneConfig no_merge;
  no_merge.merge_occluded = false;
  const SegmentationMetrics split = Score(frame, no_merge);
  EXPECT_EQ(split.over_segmented, 1);
  EXPECT_LT(split.best_iou[0], 0.9);
}

TEST(SceneClutter, ContainmentMergeKeepsAContainerWholeAndAStackedBoxApart) {
  // A thick-walled open-top box (bottom and four walls, object 1: its rim is seen from above, so
  // its outside spans its footprint, and its inside, cut off at the concave rim, lies within it
  // and below the rim), beside a small box standing on a larger one (objects 2 and 3).
  const float w = 0.03f;  // wall thickness
  std::vector<Box> boxes = {Make(-0.12f, 0.80f, 0, 0.18f, 0.16f, w, 0x30a030),
                            Make(-0.12f, 0.72f + w / 2, 0, 0.18f, w, 0.12f, 0x30a030),
                            Make(-0.12f, 0.88f - w / 2, 0, 0.18f, w, 0.12f, 0x30a030),
                            Make(-0.21f + w / 2, 0.80f, 0, w, 0.16f, 0.12f, 0x30a030),
                            Make(-0.03f - w / 2, 0.80f, 0, w, 0.16f, 0.12f, 0x30a030)};
  for (Box& b : boxes) b.object = 1;
  boxes.push_back(Make(0.16f, 0.80f, 0, 0.16f, 0.14f, 0.06f, 0x3030c0));
  boxes.back().object = 2;
  boxes.push_back(Make(0.16f, 0.80f, 0.06f, 0.08f, 0.07f, 0.06f, 0xc03030));
  boxes.back().object = 3;
  const Cloud frame = RenderFrame(boxes);
  // The merge is on (the default): the small box lies within the large one's footprint but
  // above its top, so it stays apart.
  ASSERT_TRUE(SceneConfig{}.merge_contained);
  const SegmentationMetrics m = Score(frame, SceneConfig{});
  EXPECT_EQ(m.gt_objects, 3);
  EXPECT_EQ(m.recovered, 3);
  EXPECT_EQ(m.over_segmented, 0);
  EXPECT_EQ(m.under_segmented, 0);
}

TEST(SceneClutter, TouchingPairIsSplitAtTheDepthEdge) {
  // Two boxes of one colour side by side, touching, the right one lower and set back by 8 mm:
  // their front faces are parallel and 3-D neighbours, so neither convexity nor colour parts
  // them; in the image the right box starts 6.5 mm deeper than the left one ends.
  const Cloud frame = RenderFrame({Make(-0.06f, 0.75f, 0, 0.12f, 0.12f, 0.10f, 0x40a0a0),
                                   Make(0.06f, 0.758f, 0, 0.12f, 0.12f, 0.06f, 0x40a0a0)});
  SceneConfig config;
  config.depth_edge_sigmas = 4;  // 4.9 mm at the boxes' 0.9 m
  const SegmentationMetrics m = Score(frame, config);
  EXPECT_EQ(m.gt_objects, 2);
  EXPECT_EQ(m.recovered, 2);
  EXPECT_EQ(m.under_segmented, 0);
  for (double iou : m.best_iou) EXPECT_GT(iou, 0.9);

  SceneConfig no_edges = config;
  no_edges.depth_edge_sigmas = 0;
  EXPECT_EQ(Score(frame, no_edges).under_segmented, 1);
  // Flush (no set-back): no depth edge, the cue has nothing to cut.
  const Cloud flush = RenderFrame({Make(-0.06f, 0.75f, 0, 0.12f, 0.12f, 0.10f, 0x40a0a0),
                                   Make(0.06f, 0.75f, 0, 0.12f, 0.12f, 0.06f, 0x40a0a0)});
  EXPECT_EQ(Score(flush, config).under_segmented, Score(flush, no_edges).under_segmented);
}

TEST(SceneClutter, APrintedBoxStaysWholeAcrossItsConvexColourCrease) {
  // One box whose sides are printed red and whose top is plain blue (a 2 mm lid of its footprint,
  // the same ground-truth object): the colour edge runs along a convex 90-degree crease.
  Box body = Make(0, 0.75f, 0, 0.20f, 0.14f, 0.10f, 0xd03020);
  Box lid = Make(0, 0.75f, 0.10f, 0.20f, 0.14f, 0.002f, 0x2040d0);
  body.object = lid.object = 1;
  const Cloud printed = RenderFrame({body, lid});
  SceneConfig config;
  ASSERT_GT(config.junction_colour_convex_deg, 0);
  config.merge_contained = false;  // it would also join the top to the sides below it
  const SegmentationMetrics whole = Score(printed, config);
  EXPECT_EQ(whole.gt_objects, 1);
  EXPECT_EQ(whole.recovered, 1);
  EXPECT_EQ(whole.over_segmented, 0);
  EXPECT_EQ(whole.false_positives, 0);
  ASSERT_EQ(whole.best_iou.size(), 1u);
  EXPECT_GT(whole.best_iou[0], 0.9);
  SceneConfig cut_everywhere = config;
  cut_everywhere.junction_colour_convex_deg = 0;
  EXPECT_EQ(Score(printed, cut_everywhere).over_segmented, 1);

  // Where two bodies meet the colour edge is not only a convex crease, and it is still cut: a
  // lower box against a taller one set 2 cm back, and the stacked books of different covers.
  const Cloud side_by_side = RenderFrame({Make(-0.06f, 0.75f, 0, 0.12f, 0.14f, 0.08f, 0xd03020),
                                          Make(0.06f, 0.77f, 0, 0.12f, 0.14f, 0.10f, 0x2040d0)});
  SceneConfig shape_and_colour = config;
  shape_and_colour.depth_edge_sigmas = 0;
  const SegmentationMetrics apart = Score(side_by_side, shape_and_colour);
  EXPECT_EQ(apart.recovered, 2);
  EXPECT_EQ(apart.under_segmented, 0);
  const Cloud books = RenderFrame({Make(0, 0.75f, 0, 0.26f, 0.20f, 0.03f, 0xd03020),
                                   Make(0.01f, 0.77f, 0.03f, 0.22f, 0.16f, 0.03f, 0x2040d0)});
  const SegmentationMetrics stacked = Score(books, shape_and_colour);
  EXPECT_EQ(stacked.recovered, 2);
  EXPECT_EQ(stacked.under_segmented, 0);
}

}  // namespace
}  // namespace affordance::core
