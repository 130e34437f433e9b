// ContainmentGroups (core/scene/containment_merge.h) on point sets built around a known support
// plane (z = 0, up +z): what lies within a segment's footprint and not above its top joins it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/scene/containment_merge.h"

namespace affordance::core::scene_internal {
namespace {

struct Scene {
  Points points;
  std::vector<std::vector<std::uint32_t>> segments;
  void Add(const Point& p, std::size_t segment) {
    if (segments.size() <= segment) segments.resize(segment + 1);
    points.push_back(p);
    segments[segment].push_back(static_cast<std::uint32_t>(points.size() - 1));
  }
};

TEST(ContainmentGroups, InsideBelowTheRimJoinsAboveOrBesideStaysApart) {
  Scene s;
  for (int k = 0; k < 72; ++k) {  // 0: the wall of a cup, radius 5 cm, 10 cm tall
    const float a = static_cast<float>(k) * 5.0f * static_cast<float>(M_PI) / 180.0f;
    for (int h = 0; h <= 10; ++h) s.Add({0.05f * std::cos(a), 0.05f * std::sin(a), 0.01f * h}, 0);
  }
  for (int i = -3; i <= 3; ++i) {    // 1: its inside bottom; 2: a lid resting above the rim;
    for (int j = -3; j <= 3; ++j) {  // 3: a box beside it
      s.Add({0.01f * i, 0.01f * j, 0.02f}, 1);
      s.Add({0.01f * i, 0.01f * j, 0.15f}, 2);
      s.Add({0.20f + 0.01f * i, 0.01f * j, 0.05f}, 3);
    }
  }
  SupportPlane table;
  table.normal = Eigen::Vector3f::UnitZ();
  table.offset = 0;
  const std::vector<std::uint32_t> group = ContainmentGroups(s.points, s.segments, table, {});
  ASSERT_EQ(group.size(), 4u);
  EXPECT_EQ(group[0], 0u);
  EXPECT_EQ(group[1], 0u);  // joined to the cup
  EXPECT_EQ(group[2], 2u);  // above the cup's top
  EXPECT_EQ(group[3], 3u);  // outside its footprint

  ContainmentMergeOptions strict;
  strict.fraction = 1.0f;
  strict.margin_m = 0.0f;
  EXPECT_EQ(ContainmentGroups(s.points, s.segments, table, strict)[1], 0u);
  EXPECT_TRUE(ContainmentGroups(s.points, {}, table, {}).empty());
}

}  // namespace
}  // namespace affordance::core::scene_internal
