// RANSAC of each model recovers the known parameters of noisy samples with outliers.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "core/primgeom/ransac.h"
#include "core/search/kdtree.h"
#include "core/search/normals.h"
#include "primgeom_synthetic.h"

namespace affordance::core::primgeom {
namespace {

using testing::Sampled;
using testing::Sampler;

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

// Normals estimated from the noisy points (as in the pipeline), oriented to the origin.
Points Normals(const Points& points) { return EstimateNormals(KdTree(points), 10); }

std::vector<int> All(std::size_t n) {
  std::vector<int> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<int>(i);
  return v;
}

float AxisAngle(const Point& a, const Point& b) {
  return std::acos(std::min(1.f, std::abs(a.normalized().dot(b.normalized()))));
}

// Fits, and checks that the fit explains at least 90% of the points the true model explains
// (with the same estimated normals and threshold).
RansacFit Fit(const ShapeModel& model, const Sampled& s, const Coefficients& truth) {
  const Points normals = Normals(s.points);
  const OrientedPoints cloud{s.points, normals};
  RansacOptions options;
  auto fit = FitRansac(model, cloud, All(s.points.size()), options);
  EXPECT_TRUE(fit.has_value());
  if (!fit) return RansacFit{};
  const auto true_inliers =
      SelectInliers(model, cloud, All(s.points.size()), truth, options.distance_threshold_m);
  EXPECT_GE(fit->inliers.size(), 0.9 * true_inliers.size());
  EXPECT_GE(true_inliers.size(), s.points.size() / 3) << "test data too noisy";
  return *fit;
}

TEST(PrimGeomRansac, PlaneRecoversNormalAndOffset) {
  Sampler sampler(1, 0.001f);
  Sampled s;
  const Point origin(0.1f, -0.2f, 1.2f);
  const Point u = Point(1, 0.2f, 0.1f).normalized();
  const Point v = u.cross(Point(0.1f, 0.3f, -1)).normalized();
  sampler.Plane(origin, u, v, 0.4f, 0.3f, 1500, &s);
  sampler.Outliers(Point(-0.3f, -0.5f, 0.8f), Point(0.6f, 0.3f, 1.6f), 300, &s);
  const auto model = MakePlaneModel(0);
  const Point normal = u.cross(v).normalized();
  const RansacFit fit = Fit(*model, s, {normal.x(), normal.y(), normal.z(), -normal.dot(origin)});
  ASSERT_EQ(fit.coefficients.size(), 4u);
  const Point n(fit.coefficients[0], fit.coefficients[1], fit.coefficients[2]);
  const Point truth = normal;
  EXPECT_NEAR(n.norm(), 1.f, 1e-4f);
  EXPECT_LT(AxisAngle(n, truth), 1.f * kDeg);
  // The true plane's corners lie on the fitted plane.
  for (const Point& corner : {Point(origin), Point(origin + 0.4f * u), Point(origin + 0.3f * v)}) {
    EXPECT_LT(std::abs(n.dot(corner) + fit.coefficients[3]), 0.002f);
  }
  EXPECT_LE(fit.inliers.size(), 1500u + 60u);  // only a few outliers lie within 1 cm
}

TEST(PrimGeomRansac, SphereRecoversCentreAndRadius) {
  for (float weight : {0.f, 0.1f}) {
    Sampler sampler(2, 0.001f);
    Sampled s;
    const Point centre(-0.1f, 0.05f, 1.0f);
    sampler.Sphere(centre, 0.12f, 3000, &s);
    sampler.Outliers(Point(-0.4f, -0.3f, 0.7f), Point(0.2f, 0.4f, 1.3f), 300, &s);
    const auto model = MakeSphereModel(weight);
    const RansacFit fit = Fit(*model, s, {centre.x(), centre.y(), centre.z(), 0.12f});
    ASSERT_EQ(fit.coefficients.size(), 4u);
    EXPECT_LT(
        (Point(fit.coefficients[0], fit.coefficients[1], fit.coefficients[2]) - centre).norm(),
        0.005f)
        << "weight " << weight;
    EXPECT_NEAR(fit.coefficients[3], 0.12f, 0.004f);
  }
}

TEST(PrimGeomRansac, CylinderRecoversAxisAndRadius) {
  Sampler sampler(3, 0.001f);
  Sampled s;
  const Point base(0.05f, -0.1f, 1.1f);
  const Point dir = Point(0.2f, 1, 0.3f).normalized();
  sampler.Cylinder(base, dir, 0.05f, 0.25f, 0, static_cast<float>(2 * M_PI), 3000, &s);
  sampler.Outliers(Point(-0.2f, -0.2f, 0.9f), Point(0.3f, 0.3f, 1.4f), 300, &s);
  const auto model = MakeCylinderModel(0.1f);
  const RansacFit fit =
      Fit(*model, s, {base.x(), base.y(), base.z(), dir.x(), dir.y(), dir.z(), 0.05f});
  ASSERT_EQ(fit.coefficients.size(), 7u);
  const Point p(fit.coefficients[0], fit.coefficients[1], fit.coefficients[2]);
  const Point d(fit.coefficients[3], fit.coefficients[4], fit.coefficients[5]);
  EXPECT_NEAR(d.norm(), 1.f, 1e-4f);
  EXPECT_LT(AxisAngle(d, dir), 3.f * kDeg);
  // The fitted axis point lies on the true axis.
  const Point off = p - base;
  EXPECT_LT((off - dir * dir.dot(off)).norm(), 0.005f);
  EXPECT_NEAR(fit.coefficients[6], 0.05f, 0.004f);
}

TEST(PrimGeomRansac, ConeRecoversApexAxisAndAngle) {
  Sampler sampler(4, 0.001f);
  Sampled s;
  const Point apex(0.0f, 0.2f, 0.9f);
  const Point axis = Point(0.1f, -1, 0.4f).normalized();
  const float half_angle = 25 * kDeg;
  sampler.Cone(apex, axis, half_angle, 0.08f, 0.3f, 4000, &s);
  sampler.Outliers(Point(-0.3f, -0.2f, 0.7f), Point(0.3f, 0.3f, 1.3f), 300, &s);
  const auto model = MakeConeModel(0.1f);
  const RansacFit fit =
      Fit(*model, s, {apex.x(), apex.y(), apex.z(), axis.x(), axis.y(), axis.z(), half_angle});
  ASSERT_EQ(fit.coefficients.size(), 7u);
  EXPECT_LT((Point(fit.coefficients[0], fit.coefficients[1], fit.coefficients[2]) - apex).norm(),
            0.015f);
  const Point d(fit.coefficients[3], fit.coefficients[4], fit.coefficients[5]);
  EXPECT_GT(d.dot(axis), 0.f) << "axis points from the apex into the cone";
  EXPECT_LT(AxisAngle(d, axis), 3.f * kDeg);
  EXPECT_NEAR(fit.coefficients[6], half_angle, 2.f * kDeg);
}

TEST(PrimGeomRansac, SameSeedSameResultAndTooFewPointsFail) {
  Sampler sampler(5);
  Sampled s;
  sampler.Sphere(Point(0, 0, 1), 0.1f, 500, &s);
  sampler.Outliers(Point(-0.2f, -0.2f, 0.8f), Point(0.2f, 0.2f, 1.2f), 200, &s);
  const auto model = MakeSphereModel(0);
  const Coefficients truth{0, 0, 1, 0.1f};
  const RansacFit a = Fit(*model, s, truth);
  const RansacFit b = Fit(*model, s, truth);
  EXPECT_EQ(a.coefficients, b.coefficients);
  EXPECT_EQ(a.inliers, b.inliers);
  const Points normals = Normals(s.points);
  EXPECT_FALSE(FitRansac(*model, OrientedPoints{s.points, normals}, {0, 1, 2}, RansacOptions{}));
}

// The vectorised count and selection over packed points decide every point as the scalar test
// does: for all four models, with and without normal weight, on hypotheses drawn from a cloud
// of surface and clutter (a size that is not a multiple of the block), and the count stops
// early only when it cannot reach at_least.
TEST(PrimGeomRansac, PackedCountAndSelectionEqualScalar) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  std::normal_distribution<float> noise(0.f, 0.003f);
  Points points;
  for (int i = 0; i < 150; ++i) {
    const float a = 3.f * unit(rng), z = 0.2f * unit(rng);
    points.emplace_back(0.1f * std::cos(a) + noise(rng), 0.1f * std::sin(a) + noise(rng), z);
  }
  for (int i = 0; i < 100; ++i)
    points.emplace_back(0.3f * unit(rng), 0.3f * unit(rng), 0.3f * unit(rng));
  const Points normals = Normals(points);
  const OrientedPoints cloud{points, normals};
  const std::vector<int> all = All(points.size());
  const PackedPoints packed(cloud, all);
  ASSERT_EQ(packed.size, 250);
  const float threshold = 0.01f;
  int hypotheses = 0, nonzero = 0;
  for (float weight : {0.f, 0.1f}) {
    const std::unique_ptr<ShapeModel> models[] = {MakePlaneModel(weight), MakeSphereModel(weight),
                                                  MakeCylinderModel(weight), MakeConeModel(weight)};
    for (const auto& model : models) {
      std::uniform_int_distribution<int> pick(0, static_cast<int>(points.size()) - 1);
      for (int trial = 0; trial < 300; ++trial) {
        int sample[4] = {pick(rng), pick(rng), pick(rng), pick(rng)};
        Coefficients c;
        if (!model->FromSample(cloud, sample, &c)) continue;
        ++hypotheses;
        const int scalar = model->CountInliers(c, cloud, all, threshold, 0);
        const std::vector<int> inliers = model->Inliers(c, cloud, all, threshold);
        ASSERT_EQ(scalar, static_cast<int>(inliers.size()));
        ASSERT_EQ(model->InliersPacked(c, packed, threshold), inliers)
            << "type " << static_cast<int>(model->type()) << " weight " << weight;
        ASSERT_EQ(model->CountInliersPacked(c, packed, threshold, 0), scalar)
            << "type " << static_cast<int>(model->type()) << " weight " << weight;
        if (scalar > 0) ++nonzero;
        // Early exit: exact when at_least is reachable, below at_least when it is not.
        EXPECT_EQ(model->CountInliersPacked(c, packed, threshold, scalar), scalar);
        EXPECT_LT(model->CountInliersPacked(c, packed, threshold, scalar + 1), scalar + 1);
      }
    }
  }
  EXPECT_GT(hypotheses, 1500);
  EXPECT_GT(nonzero, hypotheses / 2) << "the hypotheses should explain some points";
}

}  // namespace
}  // namespace affordance::core::primgeom
