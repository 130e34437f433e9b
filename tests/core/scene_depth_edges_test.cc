// Depth edges of an organized frame between voxels (core/scene/depth_edges.h), on frames whose
// depths are set by hand: a jump far above the Kinect's noise at 1 m separates two voxels, a step
// within it does not, and next to an edge only links the image confirms survive.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/scene/depth_edges.h"

namespace affordance::core::scene_internal {
namespace {

// Two rows of six pixels; columns 2k and 2k + 1 form voxel k, at depth z[k].
Cloud Strip(const std::vector<float>& z) {
  Cloud cloud;
  cloud.width = 6;
  cloud.height = 2;
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 6; ++x) cloud.points.push_back(Point(0.002f * x, 0.002f * y, z[x / 2]));
  }
  return cloud;
}

const std::vector<std::uint32_t> kPixelVoxel = {0, 0, 1, 1, 2, 2, 0, 0, 1, 1, 2, 2};

TEST(DepthEdges, AJumpAboveTheNoiseSeparatesAStepWithinItDoesNot) {
  DepthEdgeOptions options;  // 6 sigmas of 1.5 mm at 1 m: 9 mm
  const DepthEdges edges(Strip({1.0f, 1.02f, 1.02f}), kPixelVoxel, 3, options);
  const PixelPairCount across = edges.Between(0, 1);
  EXPECT_EQ(across.jumps, 2u);  // one pair per row
  EXPECT_EQ(across.smooth, 0u);
  EXPECT_TRUE(edges.Separated(0, 1));
  EXPECT_TRUE(edges.Separated(1, 0));
  EXPECT_EQ(edges.Between(1, 2).smooth, 2u);
  EXPECT_FALSE(edges.Separated(1, 2));
  EXPECT_TRUE(edges.OnEdge(0));
  EXPECT_TRUE(edges.OnEdge(1));
  EXPECT_FALSE(edges.OnEdge(2));
  // 0 and 2 share no pixel pair; 0 lies on an edge, so their 3-D link is not trusted.
  EXPECT_EQ(edges.Between(0, 2).jumps + edges.Between(0, 2).smooth, 0u);
  EXPECT_TRUE(edges.Separated(0, 2));

  // A 5 mm step is within 9 mm: nothing is separated, not even 0 and 2.
  const DepthEdges smooth(Strip({1.0f, 1.005f, 1.005f}), kPixelVoxel, 3, options);
  EXPECT_EQ(smooth.Between(0, 1).smooth, 2u);
  EXPECT_FALSE(smooth.Separated(0, 1));
  EXPECT_FALSE(smooth.Separated(0, 2));
  // The threshold grows with the square of the depth: the same 20 mm jump at 2 m is noise-sized.
  const DepthEdges far(Strip({2.0f, 2.02f, 2.02f}), kPixelVoxel, 3, options);
  EXPECT_FALSE(far.Separated(0, 1));
}

TEST(DepthEdges, UnorganizedCloudsAndMismatchedMapsSeparateNothing) {
  Cloud flat = Strip({1.0f, 1.02f, 1.02f});
  flat.width = 12;
  flat.height = 1;
  const DepthEdges unorganized(flat, kPixelVoxel, 3, DepthEdgeOptions{});
  EXPECT_FALSE(unorganized.Separated(0, 1));
  const DepthEdges mismatched(Strip({1.0f, 1.02f, 1.02f}), {0, 1}, 3, DepthEdgeOptions{});
  EXPECT_FALSE(mismatched.Separated(0, 1));
}

}  // namespace
}  // namespace affordance::core::scene_internal
