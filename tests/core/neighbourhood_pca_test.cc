// The closed-form neighbourhood PCA against Eigen's iterative solver (a reference on random
// covariances of every shape) and against known surfaces, plus every degenerate input.
#include "core/geometry/neighbourhood_pca.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <numeric>
#include <random>

namespace affordance::core {
namespace {

std::vector<int> AllOf(const Points& points) {
  std::vector<int> indices(points.size());
  std::iota(indices.begin(), indices.end(), 0);
  return indices;
}

double AngleBetweenLines(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

// Random rotations of diag(l0, l1, l2) with the spreads the normals meet: planes (l0 ~ 0),
// disks (l1 ~ l2), ridges (l0 ~ l1) and blobs.
TEST(NeighbourhoodPca, MatchesTheIterativeSolverOnRandomCovariances) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double spreads[][3] = {{0, 1, 1},       {1e-8, 0.3, 1}, {1e-4, 1, 1},
                               {0.01, 0.02, 1}, {0.2, 0.5, 1},  {0.9, 0.95, 1}};
  int compared = 0;
  for (const auto& spread : spreads) {
    for (int trial = 0; trial < 200; ++trial) {
      const double scale = std::pow(10.0, -6 + 6 * u(rng));  // (1 mm)^2 .. 1 m^2
      const Eigen::Quaterniond rotation =
          Eigen::Quaterniond(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
      const Eigen::Matrix3d r = rotation.toRotationMatrix();
      const Eigen::Vector3d lambda(spread[0] * scale, spread[1] * scale, spread[2] * scale);
      const Eigen::Matrix3d covariance = r * lambda.asDiagonal() * r.transpose();
      const NeighbourhoodPca ours = AnalyseCovariance(covariance);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> reference(covariance);
      ASSERT_EQ(reference.info(), Eigen::Success);
      // A closed form recovers a double root only to ~sqrt(machine epsilon) of the spread
      // (pcl::eigen33 alike); the normal, the smallest root's vector, is unaffected below.
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(ours.eigenvalues(i), std::max(reference.eigenvalues()(i), 0.0), 1e-7 * scale)
            << "spread " << spread[0] << " trial " << trial;
      }
      ASSERT_TRUE(ours.has_normal());
      EXPECT_NEAR(ours.normal.cast<double>().norm(), 1.0, 1e-6);
      // Where the least-variance axis is well defined it is the reference's, to float precision.
      if (spread[1] - spread[0] >= 0.01) {
        EXPECT_LT(AngleBetweenLines(ours.normal.cast<double>(), reference.eigenvectors().col(0)),
                  1e-6)
            << "spread " << spread[0] << " trial " << trial;
        EXPECT_LT(AngleBetweenLines(ours.normal.cast<double>(), r.col(0)), 1e-6);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 1200);
}

// A tilted, noisy-free plane patch 3 km from the origin: centring the sums on a point of the
// neighbourhood keeps the normal exact there (raw sums of squares would lose it in float).
TEST(NeighbourhoodPca, PlaneFarFromTheOriginGivesItsNormal) {
  const Eigen::Vector3f normal = Eigen::Vector3f(0.3f, -0.2f, 0.93f).normalized();
  const Eigen::Vector3f u = normal.unitOrthogonal(), v = normal.cross(u);
  const Point centre(3000.f, -1200.f, 500.f);
  Points patch;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) patch.push_back(centre + 0.01f * (i * u + j * (v + 0.3f * u)));
  const NeighbourhoodPca pca = AnalyseNeighbourhood(patch, AllOf(patch), patch[12]);
  ASSERT_TRUE(pca.has_normal());
  EXPECT_GT(std::abs(pca.normal.dot(normal)), 0.9999f);
  EXPECT_LT(pca.surface_variation(), 1e-3);
}

TEST(NeighbourhoodPca, IsotropicBlobHasSurfaceVariationOfOneThird) {
  // The 8 corners of a cube: covariance a multiple of the identity, so no least-variance axis.
  Points corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const NeighbourhoodPca pca = AnalyseNeighbourhood(corners, AllOf(corners), corners[0]);
  EXPECT_NEAR(pca.surface_variation(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(pca.eigenvalues(0), 0.25, 1e-12);
  EXPECT_FALSE(pca.has_normal());
}

TEST(NeighbourhoodPca, DegenerateNeighbourhoodsHaveNoNormal) {
  const Points two{{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(AnalyseNeighbourhood(two, AllOf(two), two[0]).has_normal());
  const Points line{{0, 0, 0}, {0.1f, 0.2f, 0.3f}, {0.2f, 0.4f, 0.6f}, {0.5f, 1.f, 1.5f}};
  const NeighbourhoodPca on_line = AnalyseNeighbourhood(line, AllOf(line), line[1]);
  EXPECT_FALSE(on_line.has_normal());
  EXPECT_GT(on_line.eigenvalues(2), 0.1);
  const Points same(5, Point(0.4f, 0.5f, 2.f));
  const NeighbourhoodPca coincident = AnalyseNeighbourhood(same, AllOf(same), same[0]);
  EXPECT_FALSE(coincident.has_normal());
  EXPECT_EQ(coincident.eigenvalues, Eigen::Vector3d::Zero());
  Points with_nan{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nanf("")}};
  EXPECT_FALSE(AnalyseNeighbourhood(with_nan, AllOf(with_nan), with_nan[0]).has_normal());
  EXPECT_FALSE(AnalyseCovariance(Eigen::Matrix3d::Identity()).has_normal());
  EXPECT_FALSE(AnalyseCovariance(Eigen::Matrix3d::Zero()).has_normal());
}

// A subset of the cloud, given by index, is what is analysed (not the whole cloud).
TEST(NeighbourhoodPca, UsesOnlyTheGivenIndices) {
  Points cloud{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {5, 5, 5}, {-3, 2, 9}};
  const NeighbourhoodPca pca = AnalyseNeighbourhood(cloud, {0, 1, 2, 3}, cloud[0]);
  ASSERT_TRUE(pca.has_normal());
  EXPECT_NEAR(std::abs(pca.normal.z()), 1.f, 1e-6f);
  EXPECT_NEAR(pca.eigenvalues(0), 0.0, 1e-12);
  EXPECT_NEAR(pca.eigenvalues(1), 0.25, 1e-7);
}

}  // namespace
}  // namespace affordance::core
