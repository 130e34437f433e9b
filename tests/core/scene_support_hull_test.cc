// The support hull (core/scene/support_hull.h) against the analytic answer: the hull of a convex
// polygon's corners and of points inside it (of both signs, zeros of both signs, duplicates) is
// that polygon, so a query is contained exactly when it is inside the polygon grown by the margin.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/scene/support_hull.h"

namespace affordance::core::scene_internal {
namespace {

// A regular polygon in the z = 0 plane, centred on the origin: corners, edges' outward normals.
struct Polygon {
  std::vector<Eigen::Vector2f> corners;
  // Signed distance of q outside the polygon (negative inside): the largest over the edges, a
  // lower bound of the Euclidean distance outside (equal to it away from the corners).
  float Outside(const Eigen::Vector2f& q) const {
    float worst = -INFINITY;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Eigen::Vector2f a = corners[i], b = corners[(i + 1) % corners.size()];
      const Eigen::Vector2f outward = Eigen::Vector2f(b.y() - a.y(), a.x() - b.x()).normalized();
      worst = std::max(worst, outward.dot(q - a));
    }
    return worst;
  }
};

Polygon Regular(int sides, float radius) {
  Polygon p;
  for (int k = 0; k < sides; ++k) {
    const double angle = 2 * M_PI * k / sides;
    p.corners.emplace_back(static_cast<float>(radius * std::cos(angle)),
                           static_cast<float>(radius * std::sin(angle)));
  }
  return p;
}

// Points of the polygon's plane (z = 0): its corners, then `inside` random points within it,
// every tenth of them repeated, and the origin as +0 and -0.
Points PlanePoints(const Polygon& polygon, int inside, std::uint32_t seed) {
  Points points;
  for (const Eigen::Vector2f& c : polygon.corners) points.emplace_back(c.x(), c.y(), 0.0f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coordinate(-1.0f, 1.0f);
  while (static_cast<int>(points.size()) < inside) {
    const Eigen::Vector2f q(coordinate(rng), coordinate(rng));
    if (polygon.Outside(q) >= -1e-3f) continue;
    points.emplace_back(q.x(), q.y(), 0.0f);
    if (points.size() % 10 == 0) points.push_back(points.back());
  }
  points.emplace_back(0.0f, 0.0f, 0.0f);
  points.emplace_back(-0.0f, -0.0f, -0.0f);
  return points;
}

std::vector<std::uint32_t> AllOf(const Points& points) {
  std::vector<std::uint32_t> all(points.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

TEST(SceneSupportHull, ContainsExactlyThePolygonOfItsPoints) {
  const Polygon polygon = Regular(9, 0.8f);
  const Points points = PlanePoints(polygon, 20000, 7);
  const SupportHull hull(points, AllOf(points), Eigen::Vector3f::UnitZ());
  ASSERT_FALSE(hull.empty());
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> coordinate(-1.2f, 1.2f);
  int inside = 0, outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2f q(coordinate(rng), coordinate(rng));
    const float d = polygon.Outside(q);
    if (std::abs(d) < 1e-4f) continue;  // on the boundary, within float rounding
    const bool contained = hull.Contains(Point(q.x(), q.y(), 0.3f), 0.0f);
    EXPECT_EQ(contained, d < 0) << q.transpose() << " at " << d;
    (contained ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
}

TEST(SceneSupportHull, TheMarginGrowsTheHullByThatDistance) {
  const Polygon polygon = Regular(6, 0.5f);
  const Points points = PlanePoints(polygon, 5000, 3);
  const SupportHull hull(points, AllOf(points), Eigen::Vector3f::UnitZ());
  // Along the outward normal of each edge's midpoint (away from the corners).
  for (std::size_t i = 0; i < polygon.corners.size(); ++i) {
    const Eigen::Vector2f a = polygon.corners[i];
    const Eigen::Vector2f b = polygon.corners[(i + 1) % polygon.corners.size()];
    const Eigen::Vector2f outward = Eigen::Vector2f(b.y() - a.y(), a.x() - b.x()).normalized();
    const Eigen::Vector2f mid = 0.5f * (a + b);
    for (const float d : {0.01f, 0.05f, 0.1f}) {
      const Eigen::Vector2f q = mid + d * outward;
      EXPECT_FALSE(hull.Contains(Point(q.x(), q.y(), 0), d - 0.002f)) << "edge " << i << " " << d;
      EXPECT_TRUE(hull.Contains(Point(q.x(), q.y(), 0), d + 0.002f)) << "edge " << i << " " << d;
    }
  }
}

TEST(SceneSupportHull, FewerThanThreeDistinctCornersIsEmpty) {
  const Points two = {Point(0.1f, 0.2f, 0), Point(-0.3f, 0.4f, 0)};
  EXPECT_TRUE(SupportHull(two, AllOf(two), Eigen::Vector3f::UnitZ()).empty());
  EXPECT_FALSE(SupportHull(two, AllOf(two), Eigen::Vector3f::UnitZ()).Contains(two[0], 1.0f));
  Points line;
  for (int k = -5; k <= 5; ++k) line.emplace_back(0.1f * static_cast<float>(k), 0.0f, 0.0f);
  EXPECT_TRUE(SupportHull(line, AllOf(line), Eigen::Vector3f::UnitZ()).empty());
}

}  // namespace
}  // namespace affordance::core::scene_internal
