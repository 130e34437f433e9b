// ContainmentGroups (core/scene/containment_merge.h) on point sets built around a known support
// plane (z = 0, up +z): what lies within a segment's footprint and not above its top joins it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/scene/containment_merge.h"
#include "tests/core/segmented_points.h"

namespace affordance::core::scene_internal {
namespace {

using Scene = SegmentedPoints;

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

// A flat box of points at heights [z0, z1] over the rectangle [x0, x1] x [y0, y1] (1 cm grid):
// its top face and its four sides.
void AddSlab(Scene* s, float x0, float x1, float y0, float y1, float z0, float z1,
             std::size_t segment) {
  for (float x = x0; x <= x1 + 1e-4f; x += 0.01f) {
    for (float y = y0; y <= y1 + 1e-4f; y += 0.01f) s->Add({x, y, z1}, segment);
  }
  for (float z = z0; z < z1 - 1e-4f; z += 0.005f) {
    for (float x = x0; x <= x1 + 1e-4f; x += 0.01f) {
      s->Add({x, y0, z}, segment);
      s->Add({x, y1, z}, segment);
    }
    for (float y = y0; y <= y1 + 1e-4f; y += 0.01f) {
      s->Add({x0, y, z}, segment);
      s->Add({x1, y, z}, segment);
    }
  }
}

// The table: z = 0, normal +z (SupportPlane's defaults).
SupportPlane Table() { return SupportPlane{}; }

// A book (3 cm thick) lying on a larger book: within its footprint and not above its top by more
// than the margin, so the plain rule joins them; the support contact keeps them apart.
TEST(ContainmentGroups, ABookLyingOnABookStaysApartAcrossTheSupportContact) {
  Scene s;
  AddSlab(&s, -0.15f, 0.15f, -0.10f, 0.10f, 0.0f, 0.03f, 0);    // the lower book
  AddSlab(&s, -0.08f, 0.08f, -0.06f, 0.06f, 0.03f, 0.045f, 1);  // the upper, 1.5 cm thick
  ContainmentMergeOptions plain;
  plain.fraction = 0.7f;
  plain.margin_m = 0.02f;
  EXPECT_EQ(ContainmentGroups(s.points, s.segments, Table(), plain)[1], 0u);
  ContainmentMergeOptions with_support = plain;
  with_support.support_tolerance_m = 0.005f;
  const std::vector<std::uint32_t> group =
      ContainmentGroups(s.points, s.segments, Table(), with_support);
  EXPECT_EQ(group[0], 0u);
  EXPECT_EQ(group[1], 1u);
}

// A can lying across a small box: the box is inside the can's footprint and below its top, and
// the can rests on it; they stay apart. A cup's inside still joins its wall.
TEST(ContainmentGroups, WhatAnObjectRestsOnStaysApartAContainersInsideJoins) {
  Scene s;
  for (int k = 0; k < 72; ++k) {  // 0: a can of radius 4 cm lying along x on the box's top
    const float a = static_cast<float>(k) * 5.0f * static_cast<float>(M_PI) / 180.0f;
    for (int x = -12; x <= 12; ++x)
      s.Add({0.01f * x, 0.04f * std::cos(a), 0.12f + 0.04f + 0.04f * std::sin(a)}, 0);
  }
  AddSlab(&s, -0.05f, 0.05f, -0.03f, 0.03f, 0.0f, 0.12f, 1);  // 1: the box under it
  ContainmentMergeOptions options;
  options.fraction = 0.7f;
  options.margin_m = 0.02f;
  EXPECT_EQ(ContainmentGroups(s.points, s.segments, Table(), options)[1], 0u);
  options.support_tolerance_m = 0.005f;
  EXPECT_EQ(ContainmentGroups(s.points, s.segments, Table(), options)[1], 1u);

  Scene cup;  // the cup of the test above: wall 0..10 cm, inside bottom at 2 cm
  for (int k = 0; k < 72; ++k) {
    const float a = static_cast<float>(k) * 5.0f * static_cast<float>(M_PI) / 180.0f;
    for (int h = 0; h <= 10; ++h) cup.Add({0.05f * std::cos(a), 0.05f * std::sin(a), 0.01f * h}, 0);
  }
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) cup.Add({0.01f * i, 0.01f * j, 0.02f}, 1);
  }
  EXPECT_EQ(ContainmentGroups(cup.points, cup.segments, Table(), options)[1], 0u);
}

}  // namespace
}  // namespace affordance::core::scene_internal
