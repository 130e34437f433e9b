// KdTree against brute force on random and duplicate-heavy clouds.
#include "core/search/kdtree.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

namespace affordance::core {
namespace {

Points RandomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Points points(n);
  for (auto& p : points) p = Point(u(rng), u(rng), u(rng));
  return points;
}

TEST(KdTree, NearestMatchesBruteForce) {
  const Points points = RandomPoints(5000, 1);
  const KdTree tree(points);
  const Points queries = RandomPoints(500, 2);
  for (const Point& q : queries) {
    float best = 1e30f;
    int best_i = -1;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      const float d = (points[i] - q).squaredNorm();
      if (d < best) best = d, best_i = i;
    }
    float d = 0;
    const int got = tree.Nearest(q, &d);
    EXPECT_FLOAT_EQ(d, best);
    EXPECT_FLOAT_EQ((points[got] - q).squaredNorm(), best);
    (void)best_i;
  }
}

TEST(KdTree, KNearestAndRadiusMatchBruteForce) {
  const Points points = RandomPoints(3000, 3);
  const KdTree tree(points);
  for (const Point& q : RandomPoints(100, 4)) {
    std::vector<float> all;
    for (const auto& p : points) all.push_back((p - q).squaredNorm());
    std::vector<float> sorted = all;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> idx;
    std::vector<float> d2;
    tree.KNearest(q, 7, &idx, &d2);
    ASSERT_EQ(idx.size(), 7u);
    for (int i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(d2[i], sorted[i]);
    std::vector<int> in;
    tree.Radius(q, 0.3f, &in);
    const auto expected = std::count_if(all.begin(), all.end(), [](float d) { return d <= 0.09f; });
    EXPECT_EQ(static_cast<long>(in.size()), expected);
  }
}

TEST(KdTree, EmptyTreeAndMaxDistance) {
  const KdTree empty;
  float d = 0;
  EXPECT_EQ(empty.Nearest(Point::Zero(), &d), -1);
  const KdTree tree(Points(100, Point(1, 1, 1)));  // all equal points
  EXPECT_EQ(tree.Nearest(Point::Zero(), &d, 0.5f), -1);
  EXPECT_GE(tree.Nearest(Point(1, 1, 1), &d), 0);
  EXPECT_FLOAT_EQ(d, 0.f);
}

// Normals against known surfaces: a tilted plane (the plane's normal, either sign) and a sphere
// (the radial direction); a copy shares the cache; fewer than 3 points, an out-of-range index and
// an empty tree give zero normals.
TEST(KdTreeNormals, MatchKnownSurfaces) {
  const Eigen::Vector3f plane_normal = Eigen::Vector3f(1, 2, 3).normalized();
  const Eigen::Vector3f u = plane_normal.unitOrthogonal(), v = plane_normal.cross(u);
  Points plane;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) plane.push_back(0.01f * i * u + 0.01f * j * v);
  const KdTree plane_tree(plane);
  for (int i = 0; i < static_cast<int>(plane.size()); ++i)
    EXPECT_GT(std::abs(plane_tree.Normal(i).dot(plane_normal)), 0.999f) << i;

  Points sphere;
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (int i = 0; i < 3000; ++i) sphere.push_back(Point(g(rng), g(rng), g(rng)).normalized());
  const KdTree sphere_tree(sphere);
  for (std::size_t i = 0; i < sphere.size(); ++i)
    EXPECT_GT(std::abs(sphere_tree.Normal(static_cast<int>(i)).dot(sphere[i])), 0.98f) << i;
  const KdTree copy = sphere_tree;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(copy.Normal(i), sphere_tree.Normal(i)) << i;

  const KdTree two(Points{Point(0, 0, 0), Point(1, 0, 0)});
  EXPECT_EQ(two.Normal(0), Eigen::Vector3f::Zero());
  EXPECT_EQ(two.Normal(1), Eigen::Vector3f::Zero());
  EXPECT_EQ(two.Normal(2), Eigen::Vector3f::Zero());
  EXPECT_EQ(two.Normal(-1), Eigen::Vector3f::Zero());
  EXPECT_EQ(KdTree().Normal(0), Eigen::Vector3f::Zero());
}

// The per-point cache filled by four threads at once (each starting at a different point, so
// they race on every entry) holds exactly what one thread computes on a fresh tree.
TEST(KdTreeNormals, ConcurrentFirstUseMatchesSequential) {
  Points sphere;
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  for (int i = 0; i < 4000; ++i) sphere.push_back(Point(g(rng), g(rng), g(rng)).normalized());
  const int n = static_cast<int>(sphere.size());
  const KdTree reference(sphere);
  std::vector<Eigen::Vector3f> expected(sphere.size());
  for (int i = 0; i < n; ++i) expected[i] = reference.Normal(i);

  const KdTree shared(sphere);
  std::vector<std::vector<Eigen::Vector3f>> seen(4, std::vector<Eigen::Vector3f>(sphere.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < n; ++k) {
        const int i = (k + t * n / 4) % n;
        seen[t][i] = shared.Normal(i);
      }
    });
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t)
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(seen[t][i], expected[i]) << "thread " << t << " point " << i;
  for (int i = 0; i < n; ++i) ASSERT_EQ(shared.Normal(i), expected[i]) << i;
}

}  // namespace
}  // namespace affordance::core
