// PlaceLabels and NiceScaleLength: the geometry of the pictures, checked by brute force.
#include "drawing/label_layout.h"

#include <gtest/gtest.h>

namespace affordance::drawing {
namespace {

TEST(PlaceLabels, CrowdedLabelsNeverOverlapAndStayInBounds) {
  const Box bounds{0, 30, 560, 400};
  std::vector<LabelRequest> requests;
  // Twelve objects whose tops are within a few pixels of one another (a cluttered table).
  for (int k = 0; k < 12; ++k) requests.push_back({250.0 + 3 * k, 200.0 + (k % 3), 110, 22});
  const std::vector<Box> boxes = PlaceLabels(requests, bounds);
  ASSERT_EQ(boxes.size(), requests.size());
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    EXPECT_GE(boxes[a].x, bounds.x);
    EXPECT_GE(boxes[a].y, bounds.y);
    EXPECT_LE(boxes[a].x + boxes[a].width, bounds.x + bounds.width);
    EXPECT_LE(boxes[a].y + boxes[a].height, bounds.y + bounds.height);
    EXPECT_EQ(boxes[a].width, 110);
    for (std::size_t b = a + 1; b < boxes.size(); ++b) {
      EXPECT_FALSE(boxes[a].Overlaps(boxes[b])) << a << " and " << b;
    }
  }
}

TEST(PlaceLabels, AFreeLabelSitsCentredAboveItsAnchor) {
  const std::vector<Box> boxes = PlaceLabels({{300, 200, 80, 20}}, {0, 0, 600, 400}, 2);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(boxes[0].x, 260);
  EXPECT_DOUBLE_EQ(boxes[0].y + boxes[0].height, 200 - 4);
  // Near the top edge it goes below instead of leaving the bounds.
  const std::vector<Box> high = PlaceLabels({{300, 10, 80, 20}}, {0, 0, 600, 400}, 2);
  EXPECT_GE(high[0].y, 0);
}

TEST(NiceScaleLength, IsTheLongestRoundLengthThatFits) {
  EXPECT_DOUBLE_EQ(NiceScaleLength(0.37), 0.2);
  EXPECT_DOUBLE_EQ(NiceScaleLength(0.5), 0.5);
  EXPECT_DOUBLE_EQ(NiceScaleLength(0.99), 0.5);
  EXPECT_DOUBLE_EQ(NiceScaleLength(1.2), 1.0);
  EXPECT_DOUBLE_EQ(NiceScaleLength(0.012), 0.01);
  EXPECT_DOUBLE_EQ(NiceScaleLength(0), 0);
  EXPECT_DOUBLE_EQ(NiceScaleLength(-1), 0);
}

}  // namespace
}  // namespace affordance::drawing
