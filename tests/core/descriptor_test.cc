// The global shape descriptor: invariant to pose and density, discriminative between shapes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/descriptor/shape_descriptor.h"

namespace affordance::core {
namespace {

Points Cylinder(float radius, float height, int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Points points;
  for (int i = 0; i < n; ++i) {
    const float a = u(rng) * float(M_PI);  // the half facing the sensor
    points.emplace_back(radius * std::cos(a), height * u(rng), 1.0f - radius * std::sin(a));
  }
  return points;
}

Points BoxFaces(float w, float h, int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Points points;
  for (int i = 0; i < n; ++i) {
    if (i % 2)
      points.emplace_back(w * u(rng), h * u(rng), 1.0f);
    else
      points.emplace_back(0.f, h * u(rng), 1.0f + w * u(rng));
  }
  return points;
}

Points Transformed(const Points& points, const Eigen::Affine3f& T) {
  Points out;
  for (const Point& p : points) out.push_back(T * p);
  return out;
}

TEST(ShapeDescriptor, PoseAndDensityBarelyChangeIt) {
  std::mt19937 rng(2);
  const Points cylinder = Cylinder(0.05f, 0.2f, 2000, rng);
  const Points box = BoxFaces(0.1f, 0.2f, 2000, rng);
  const Eigen::Affine3f T = Eigen::Translation3f(0.3f, -0.2f, 0.5f) *
                            Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized());
  const DescriptorConfig config;
  const auto c = ComputeShapeDescriptor(cylinder, config);
  const auto c_moved = ComputeShapeDescriptor(Transformed(cylinder, T), config);
  const auto c_sparse = ComputeShapeDescriptor(Cylinder(0.05f, 0.2f, 700, rng), config);
  const auto b = ComputeShapeDescriptor(box, config);
  ASSERT_FALSE(c.empty());
  const float same_pose = DescriptorDistance(c, c_moved);
  const float same_sparse = DescriptorDistance(c, c_sparse);
  const float other = DescriptorDistance(c, b);
  EXPECT_LT(same_pose, other / 3) << same_pose << " vs " << other;
  EXPECT_LT(same_sparse, other / 2) << same_sparse << " vs " << other;
  EXPECT_FLOAT_EQ(DescriptorDistance(c, c), 0.f);
}

TEST(ShapeDescriptor, ScaleMatters) {
  std::mt19937 rng(3);
  const auto small = ComputeShapeDescriptor(BoxFaces(0.1f, 0.2f, 1500, rng), {});
  const auto large = ComputeShapeDescriptor(BoxFaces(0.5f, 1.0f, 1500, rng), {});
  const auto small2 = ComputeShapeDescriptor(BoxFaces(0.1f, 0.2f, 1500, rng), {});
  EXPECT_GT(DescriptorDistance(small, large), 3 * DescriptorDistance(small, small2));
}

TEST(ShapeDescriptor, DegenerateInput) {
  EXPECT_TRUE(ComputeShapeDescriptor({}, {}).empty());
  EXPECT_TRUE(ComputeShapeDescriptor(Points(2, Point::Zero()), {}).empty());
  const auto same = ComputeShapeDescriptor(Points(100, Point(1, 1, 1)), {});
  for (float v : same) EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(std::isinf(DescriptorDistance({1.f}, {1.f, 2.f})));
}

}  // namespace
}  // namespace affordance::core
