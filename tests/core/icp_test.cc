// AlignIcp / AlignIcpRobust against known rigid transforms applied to real clouds (the PCL bunny
// fixture and mOSD objects copied to tests/data/registration, see its SOURCES).
#include "core/registration/icp.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <string>

namespace affordance::core {
namespace {

Points LoadPoints(const std::string& name) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const std::string path = std::string(TEST_DATA_DIR) + "/registration/" + name;
  if (pcl::io::loadPCDFile(path, cloud) != 0) ADD_FAILURE() << "cannot load " << path;
  Points points;
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      points.emplace_back(p.x, p.y, p.z);
  return points;
}

Eigen::Matrix4f RigidMotion(float angle_deg, const Eigen::Vector3f& axis,
                            const Eigen::Vector3f& translation, const Point& pivot) {
  Eigen::Affine3f motion = Eigen::Translation3f(pivot + translation) *
                           Eigen::AngleAxisf(angle_deg * float(M_PI) / 180.f, axis.normalized()) *
                           Eigen::Translation3f(-pivot);
  return motion.matrix();
}

Points Transformed(const Points& points, const Eigen::Matrix4f& T) {
  Points out;
  for (const Point& p : points)
    out.push_back(T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>());
  return out;
}

Point Centroid(const Points& points) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (const Point& p : points) sum += p;
  return sum / float(points.size());
}

// Rotation angle (deg) and translation (m) between two rigid motions.
void ExpectNear(const Eigen::Matrix4f& got, const Eigen::Matrix4f& want, float max_angle_deg,
                float max_translation_m) {
  const Eigen::Matrix3f dr = got.topLeftCorner<3, 3>() * want.topLeftCorner<3, 3>().transpose();
  const float angle =
      std::acos(std::clamp(0.5f * (dr.trace() - 1.f), -1.f, 1.f)) * 180.f / float(M_PI);
  EXPECT_LT(angle, max_angle_deg);
  EXPECT_LT((got.topRightCorner<3, 1>() - want.topRightCorner<3, 1>()).norm(), max_translation_m);
}

IcpConfig TightConfig() {
  IcpConfig config;
  config.max_correspondence_distance_m = 0.1f;
  config.transformation_epsilon = 1e-12f;
  config.max_iterations = 200;
  return config;
}

struct Case {
  const char* file;
  float angle_deg;
  bool robust;  // a partial box view traps plain ICP 1.4 mm RMS off: its start needs the axes
};

class IcpKnownTransform : public ::testing::TestWithParam<Case> {};

TEST_P(IcpKnownTransform, RecoversRotationAndTranslation) {
  const Points target_points = LoadPoints(GetParam().file);
  ASSERT_GT(target_points.size(), 300u);
  const KdTree target(target_points);
  const Eigen::Matrix4f motion =
      RigidMotion(GetParam().angle_deg, Eigen::Vector3f(1, 2, 3),
                  Eigen::Vector3f(0.02f, -0.015f, 0.01f), Centroid(target_points));
  const Points source = Transformed(target_points, motion);
  const IcpResult result = GetParam().robust ? AlignIcpRobust(target, source, TightConfig())
                                             : AlignIcp(target, source, TightConfig());
  // The source was moved by `motion`, so the alignment must undo it.
  ExpectNear(result.T_target_source, motion.inverse(), 0.2f, 0.001f);
  EXPECT_LT(result.mean_squared_error_m2, 1e-7f);
  EXPECT_GT(result.inlier_fraction, 0.99f);
  EXPECT_TRUE(result.converged);
  EXPECT_GE(result.iterations, 1);
}

INSTANTIATE_TEST_SUITE_P(RealClouds, IcpKnownTransform,
                         ::testing::Values(Case{"bunny.pcd", 25.f, false},
                                           Case{"learn39_obj3.pcd", 30.f, false},
                                           Case{"learn7_obj2.pcd", 20.f, true}));

TEST(IcpRobust, RecoversLargeRotationWherePlainIcpFails) {
  const Points target_points = LoadPoints("bunny.pcd");
  const KdTree target(target_points);
  const Eigen::Matrix4f motion =
      RigidMotion(120.f, Eigen::Vector3f(0.2f, 1, 0.3f), Eigen::Vector3f(0.05f, 0.02f, -0.03f),
                  Centroid(target_points));
  const Points source = Transformed(target_points, motion);
  IcpConfig config;
  config.max_correspondence_distance_m = 0.1f;
  const IcpResult plain = AlignIcp(target, source, config);
  const IcpResult robust = AlignIcpRobust(target, source, config);
  EXPECT_GT(plain.mean_squared_error_m2, 1e-4f);  // stuck in a local minimum
  EXPECT_LT(robust.mean_squared_error_m2, 1e-6f);
  EXPECT_GT(robust.inlier_fraction, 0.99f);
  ExpectNear(robust.T_target_source, motion.inverse(), 1.f, 0.003f);
}

TEST(IcpRobust, WithoutPrincipalAxesStartIsCentroidAlignedIcp) {
  const Points target_points = LoadPoints("learn33_obj5.pcd");
  const KdTree target(target_points);
  const Eigen::Matrix4f shift =
      RigidMotion(0.f, Eigen::Vector3f::UnitZ(), Eigen::Vector3f(0.3f, 0.2f, -0.1f), Point::Zero());
  const Points source = Transformed(target_points, shift);
  IcpConfig config;
  config.principal_axes_start = false;
  // Plain ICP from identity finds no pair within 5 cm of a 39 cm shift; the centroid start does.
  const IcpResult plain = AlignIcp(target, source, config);
  EXPECT_EQ(plain.iterations, 0);
  EXPECT_FALSE(plain.converged);
  const IcpResult robust = AlignIcpRobust(target, source, config);
  EXPECT_LT(robust.mean_squared_error_m2, 1e-6f);
  ExpectNear(robust.T_target_source, shift.inverse(), 0.5f, 0.002f);
}

TEST(Icp, SubsampledSourceStillRecoversAndScoresAllPoints) {
  const Points target_points = LoadPoints("learn33_obj5.pcd");
  const KdTree target(target_points);
  const Eigen::Matrix4f motion = RigidMotion(15.f, Eigen::Vector3f(0, 0, 1),
                                             Eigen::Vector3f(0.01f, 0, 0), Centroid(target_points));
  const Points source = Transformed(target_points, motion);
  IcpConfig config = TightConfig();
  config.max_source_points = 200;
  const IcpResult result = AlignIcp(target, source, config);
  ExpectNear(result.T_target_source, motion.inverse(), 0.5f, 0.002f);
  // mse is over all source points: recompute it by brute force.
  double sum = 0;
  for (const Point& p : source) {
    const Point moved = result.T_target_source.topLeftCorner<3, 3>() * p +
                        result.T_target_source.topRightCorner<3, 1>();
    float best = std::numeric_limits<float>::infinity();
    for (const Point& q : target_points) best = std::min(best, (q - moved).squaredNorm());
    sum += best;
  }
  EXPECT_NEAR(result.mean_squared_error_m2, sum / source.size(), 1e-9);
  // Deterministic: the same call gives the same answer.
  const IcpResult again = AlignIcp(target, source, config);
  EXPECT_EQ(again.T_target_source, result.T_target_source);
  EXPECT_EQ(again.iterations, result.iterations);
}

TEST(Icp, EmptyInputsReturnTheInitialPoseUnconverged) {
  const KdTree empty;
  const Points some{Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0)};
  const KdTree tree(some);
  Eigen::Matrix4f initial = Eigen::Matrix4f::Identity();
  initial(0, 3) = 0.5f;
  for (const IcpResult& r : {AlignIcp(empty, some, IcpConfig{}, initial),
                             AlignIcp(tree, Points{}, IcpConfig{}, initial)}) {
    EXPECT_EQ(r.T_target_source, initial);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(r.inlier_fraction, 0.f);
  }
  const IcpResult robust = AlignIcpRobust(empty, some, IcpConfig{});
  EXPECT_FALSE(robust.converged);
}

TEST(Icp, TooFewPairsKeepsThePoseAndReportsTheError) {
  const Points target_points = LoadPoints("bunny.pcd");
  const KdTree target(target_points);
  const Points far = Transformed(
      target_points,
      RigidMotion(0.f, Eigen::Vector3f::UnitZ(), Eigen::Vector3f(1, 0, 0), Point::Zero()));
  const IcpResult result = AlignIcp(target, far, IcpConfig{});
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.T_target_source, Eigen::Matrix4f::Identity());
  EXPECT_GT(result.mean_squared_error_m2, 0.5f);  // ~1 m apart, unlimited-range error
  EXPECT_EQ(result.inlier_fraction, 0.f);
}

}  // namespace
}  // namespace affordance::core
