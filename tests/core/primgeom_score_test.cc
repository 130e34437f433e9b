// The PrimGeom scores (eq. 4.1-4.7) against values computed by hand.
#include "core/similarity/primgeom_score.h"

#include <gtest/gtest.h>

#include <random>

namespace affordance::core {
namespace {

Primitive Make(PrimitiveType type, float area, float radius, float volume) {
  Primitive p;
  p.type = type;
  p.area_m2 = area;
  p.volume_m3 = volume;
  switch (type) {
    case PrimitiveType::kPlane:
      p.coefficients = {0, 0, 1, 0};
      break;
    case PrimitiveType::kSphere:
      p.coefficients = {0, 0, 0, radius};
      break;
    case PrimitiveType::kCylinder:
      p.coefficients = {0, 0, 0, 0, 0, 1, radius};
      break;
    case PrimitiveType::kCone:
      p.coefficients = {0, 0, 0, 0, 0, 1, 0.3f};
      break;
  }
  return p;
}

const IcpConfig kIcp;

TEST(PrimGeomScore, SameTypeRatiosAreSmallerOverLarger) {
  using T = PrimitiveType;
  EXPECT_DOUBLE_EQ(ClusterPairScore(Make(T::kPlane, 1, 0, 0), Make(T::kPlane, 2, 0, 0), kIcp, .02f),
                   0.5);  // eq. 4.1
  EXPECT_NEAR(
      ClusterPairScore(Make(T::kSphere, 0, .2f, 0), Make(T::kSphere, 0, .1f, 0), kIcp, .02f), 0.5,
      1e-6);  // eq. 4.2
  EXPECT_NEAR(
      ClusterPairScore(Make(T::kCylinder, 0, .05f, 0), Make(T::kCylinder, 0, .1f, 0), kIcp, .02f),
      0.5, 1e-6);  // eq. 4.3
  EXPECT_NEAR(ClusterPairScore(Make(T::kCone, 0, 0, 1), Make(T::kCone, 0, 0, 4), kIcp, .02f), 0.25,
              1e-6);  // eq. 4.4
}

TEST(PrimGeomScore, TypeFactorTableOfTheStudy) {
  using T = PrimitiveType;
  EXPECT_EQ(TypeFactor(T::kPlane, T::kSphere), 0.5);
  EXPECT_EQ(TypeFactor(T::kCylinder, T::kCone), 0.5);
  EXPECT_EQ(TypeFactor(T::kPlane, T::kCylinder), 0.25);
  EXPECT_EQ(TypeFactor(T::kSphere, T::kCone), 0.25);
  EXPECT_EQ(TypeFactor(T::kCone, T::kCone), 1.0);
}

TEST(PrimGeomScore, ScoreDiffOfIdenticalClustersIsOneTimesTheFactor) {
  // eq. 4.5: the same points typed differently: nothing differs spatially, score = factor.
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  Primitive a = Make(PrimitiveType::kPlane, 0.04f, 0, 0);
  for (int i = 0; i < 300; ++i) a.points.emplace_back(u(rng), u(rng), 0.01f * u(rng) + 1.f);
  a.centroid = Point::Zero();
  for (const Point& p : a.points) a.centroid += p / 300.f;
  Primitive b = a;
  b.type = PrimitiveType::kSphere;
  EXPECT_NEAR(ClusterPairScore(a, b, kIcp, 0.02f), 0.5, 1e-9);
  // A cluster far smaller than the other: most of the larger one is unmatched.
  Primitive c = a;
  c.type = PrimitiveType::kCylinder;
  c.points.resize(30);
  const double small = ClusterPairScore(a, c, kIcp, 0.005f);
  EXPECT_LT(small, 0.25);
  EXPECT_GT(small, 0.0);
}

TEST(PrimGeomScore, GreedyPairingOfEq47AndOptimalOfEq46) {
  const std::vector<std::vector<double>> s = {{0.9, 0.8}, {0.85, 0.1}};
  EXPECT_DOUBLE_EQ(PairingScore(s, /*optimal=*/false), (0.9 + 0.1) / 2);
  EXPECT_DOUBLE_EQ(PairingScore(s, /*optimal=*/true), (0.8 + 0.85) / 2);
  // Rectangular: averaged over the larger count (unmatched clusters score 0).
  const std::vector<std::vector<double>> r = {{0.6, 0.2, 0.9}};
  EXPECT_DOUBLE_EQ(PairingScore(r, false), 0.9 / 3);
  EXPECT_DOUBLE_EQ(PairingScore(r, true), 0.9 / 3);
}

TEST(PrimGeomScore, HeuristicOfTwoObjectsByHand) {
  using T = PrimitiveType;
  // a: plane 1 m^2, cylinder r 0.1; b: plane 0.5 m^2, cylinder r 0.05, plane 2 m^2.
  // No points: unlike types score factor * 1e-3. Pairs: plane-plane 0.5 (both), cyl-cyl 0.5.
  const std::vector<Primitive> a = {Make(T::kPlane, 1, 0, 0), Make(T::kCylinder, 0, .1f, 0)};
  const std::vector<Primitive> b = {Make(T::kPlane, .5f, 0, 0), Make(T::kCylinder, 0, .05f, 0),
                                    Make(T::kPlane, 2, 0, 0)};
  EXPECT_NEAR(PrimGeomHeuristicScore(a, b, kIcp, false), (0.5 + 0.5) / 3, 1e-6);
  EXPECT_NEAR(PrimGeomHeuristicScore(a, b, kIcp, true), (0.5 + 0.5) / 3, 1e-6);
  EXPECT_DOUBLE_EQ(PrimGeomCountScore(a, b), 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(PrimGeomTypesScore(a, b), (2.0 + 1.0) / (3.0 + 1.0));
  EXPECT_DOUBLE_EQ(PrimGeomHeuristicScore({}, {}, kIcp, false), 1.0);
  EXPECT_GT(PrimGeomHeuristicScore(a, {}, kIcp, false), 0.0);
  EXPECT_LT(PrimGeomHeuristicScore(a, {}, kIcp, false), 0.1);
}

}  // namespace
}  // namespace affordance::core
