// The exact 2-D convex hull (monotone chain) and 3-D hull on inputs with a known answer:
// duplicates, collinear/coplanar points on edges and faces and interior points never change the
// hull; points on a circle are all vertices; the measures are the polytope's own.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/primgeom/convex_hull.h"
#include "core/primgeom/hull_2d.h"
#include "core/primgeom/hull_3d.h"

namespace affordance::core::primgeom {
namespace {

using V2 = Eigen::Vector2d;

double Cross(const V2& o, const V2& a, const V2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

TEST(PrimGeomHull2D, SquareWithDuplicatesEdgeAndInteriorPoints) {
  std::vector<V2> points;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) points.emplace_back(0.1 * i, 0.1 * j);  // edges and interior
  }
  points.emplace_back(0, 0);  // duplicate corners
  points.emplace_back(1, 1);
  std::shuffle(points.begin(), points.end(), std::mt19937(3));
  const auto hull = ConvexHull2D(points);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(PolygonArea(hull), 1.0, 1e-12);
  for (std::size_t i = 0; i < hull.size(); ++i) {  // counter-clockwise
    EXPECT_GT(Cross(hull[i], hull[(i + 1) % 4], hull[(i + 2) % 4]), 0);
  }
}

TEST(PrimGeomHull2D, DegenerateInputsHaveNoArea) {
  EXPECT_TRUE(ConvexHull2D({}).empty());
  EXPECT_EQ(ConvexHull2D({V2(1, 2), V2(1, 2), V2(1, 2)}).size(), 1u);
  std::vector<V2> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(0.5 * (i % 7), 0.25 * (i % 7));
  EXPECT_LT(ConvexHull2D(line).size(), 3u);
  EXPECT_EQ(PolygonArea(ConvexHull2D(line)), 0.0);
}

TEST(PrimGeomHull2D, PointsOnACircleAreAllVertices) {
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), unit(0, 1);
  std::vector<double> angles(200);
  for (double& a : angles) a = angle(engine);
  std::sort(angles.begin(), angles.end());
  std::vector<V2> circle, points;
  for (double a : angles) circle.emplace_back(0.3 + 0.2 * std::cos(a), -0.1 + 0.2 * std::sin(a));
  points = circle;
  for (int i = 0; i < 500; ++i) {  // interior
    const double r = 0.19 * std::sqrt(unit(engine)), a = angle(engine);
    points.emplace_back(0.3 + r * std::cos(a), -0.1 + r * std::sin(a));
  }
  std::shuffle(points.begin(), points.end(), engine);
  const auto hull = ConvexHull2D(points);
  EXPECT_EQ(hull.size(), circle.size());
  EXPECT_NEAR(PolygonArea(hull), PolygonArea(circle), 1e-12);  // angle order is the reference
}

TEST(PrimGeomHull2D, RandomCloudLiesInsideItsStrictlyConvexHull) {
  std::mt19937 engine(9);
  std::normal_distribution<double> g(0, 1);
  std::vector<V2> points(2000);
  for (V2& p : points) p = V2(g(engine), 0.3 * g(engine));
  const auto hull = ConvexHull2D(points);
  ASSERT_GE(hull.size(), 3u);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const V2& a = hull[i];
    const V2& b = hull[(i + 1) % hull.size()];
    EXPECT_GT(Cross(a, b, hull[(i + 2) % hull.size()]), 0);
    for (const V2& p : points) ASSERT_GE(Cross(a, b, p), -1e-12);
  }
  EXPECT_NE(std::find(points.begin(), points.end(), hull[0]), points.end());
}

TEST(PrimGeomHull2D, PlanarHullAreaOfATiltedRectangle) {
  // 0.3 x 0.2 m in the plane spanned by u and v, seen along either normal.
  const Point u(1, 0, 0), v(0, 0.8f, 0.6f), origin(-0.1f, 0.2f, 1.1f);
  Points points;
  for (int i = 0; i <= 30; ++i) {
    for (int j = 0; j <= 20; ++j) points.push_back(origin + 0.01f * i * u + 0.01f * j * v);
  }
  const Point normal = u.cross(v).normalized();
  EXPECT_NEAR(PlanarHullArea(points, normal), 0.06f, 1e-5f);
  EXPECT_NEAR(PlanarHullArea(points, -normal), 0.06f, 1e-5f);
  points.push_back(Point(NAN, 0, 0));
  EXPECT_EQ(PlanarHullArea(points, normal), 0.f);  // no hull of a non-finite point
}

TEST(PrimGeomHull3D, CubeWithFaceEdgeAndInteriorPoints) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      for (int k = 0; k <= 4; ++k) points.emplace_back(0.25 * i, 0.25 * j, 0.25 * k);
    }
  }
  points.push_back(points.front());  // a duplicate corner
  std::shuffle(points.begin(), points.end(), std::mt19937(4));
  const Hull3DMeasures hull = ConvexHull3DMeasures(points);
  ASSERT_TRUE(hull.ok);
  EXPECT_NEAR(hull.volume, 1.0, 1e-9);
  EXPECT_NEAR(hull.area, 6.0, 1e-9);
}

TEST(PrimGeomHull3D, OctahedronInsideACloud) {
  std::mt19937 engine(6);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d x(u(engine), u(engine), u(engine));
    if (x.cwiseAbs().sum() < 1) points.push_back(x);  // inside |x|+|y|+|z| = 1
  }
  for (int axis = 0; axis < 3; ++axis) {
    points.push_back(Eigen::Vector3d::Unit(axis));
    points.push_back(-Eigen::Vector3d::Unit(axis));
  }
  std::shuffle(points.begin(), points.end(), engine);
  const Hull3DMeasures hull = ConvexHull3DMeasures(points);
  ASSERT_TRUE(hull.ok);
  EXPECT_NEAR(hull.volume, 4.0 / 3.0, 1e-9);
  EXPECT_NEAR(hull.area, 4 * std::sqrt(3.0), 1e-9);
}

TEST(PrimGeomHull3D, SphereSamplesApproachTheSphere) {
  std::mt19937 engine(8);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 4000; ++i)
    points.push_back(Eigen::Vector3d(g(engine), g(engine), g(engine)).normalized());
  const Hull3DMeasures hull = ConvexHull3DMeasures(points);
  ASSERT_TRUE(hull.ok);
  // Inscribed polytope: slightly below the sphere, within 1% for 4000 points.
  EXPECT_LT(hull.volume, 4 * M_PI / 3);
  EXPECT_GT(hull.volume, 0.99 * 4 * M_PI / 3);
  EXPECT_LT(hull.area, 4 * M_PI);
  EXPECT_GT(hull.area, 0.99 * 4 * M_PI);
}

// Reference by brute force for points in general position: every facet is a triangle whose
// plane has all points on one side; area and volume (a cone from the centroid) summed over them.
Hull3DMeasures BruteForceHullMeasures(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& x : points) centroid += x;
  centroid /= static_cast<double>(points.size());
  Hull3DMeasures m;
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        const Eigen::Vector3d normal =
            (points[j] - points[i]).cross(points[k] - points[i]).normalized();
        bool above = false, below = false;
        for (std::size_t l = 0; l < n && !(above && below); ++l) {
          const double height = normal.dot(points[l] - points[i]);
          above |= height > 1e-12, below |= height < -1e-12;
        }
        if (above && below) continue;
        const double area = 0.5 * (points[j] - points[i]).cross(points[k] - points[i]).norm();
        m.area += area;
        m.volume += area * std::abs(normal.dot(centroid - points[i])) / 3;
      }
    }
  }
  m.ok = true;
  return m;
}

TEST(PrimGeomHull3D, SphereAndInteriorPointsMatchBruteForce) {
  std::mt19937 engine(12);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d centre(g(engine), g(engine), g(engine));
    const Eigen::Vector3d scale(0.1 + unit(engine), 0.1 + unit(engine), 0.1 + unit(engine));
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 60; ++i) {  // 30 on an ellipsoid, 30 inside it
      const double radius = i % 2 ? 1.0 : 0.95 * std::cbrt(unit(engine));
      const Eigen::Vector3d direction =
          Eigen::Vector3d(g(engine), g(engine), g(engine)).normalized();
      points.push_back(centre + radius * scale.cwiseProduct(direction));
    }
    const Hull3DMeasures reference = BruteForceHullMeasures(points);
    const Hull3DMeasures hull = ConvexHull3DMeasures(points);
    ASSERT_TRUE(hull.ok);
    EXPECT_NEAR(hull.area, reference.area, 1e-12 * reference.area) << "trial " << trial;
    EXPECT_NEAR(hull.volume, reference.volume, 1e-12 * reference.volume) << "trial " << trial;
  }
}

TEST(PrimGeomHull3D, RotatedCubeSurfaceSamplesGiveTheCube) {
  // Many coplanar points on each face, corners included, edges sampled too, duplicates and
  // interior points; rotated and moved off the origin.
  std::mt19937 engine(13);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Eigen::Vector3d> cube;
    for (int corner = 0; corner < 8; ++corner) {
      cube.emplace_back(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
    }
    for (int i = 0; i < 1200; ++i) {
      Eigen::Vector3d x(u(engine), u(engine), u(engine));
      x[i % 3] = (i / 3) % 2;              // on a face
      if (i % 7 == 0) x[(i + 1) % 3] = 1;  // on an edge
      cube.push_back(x);
    }
    for (int i = 0; i < 300; ++i) cube.emplace_back(u(engine), u(engine), u(engine));
    cube.push_back(cube[3]);
    std::shuffle(cube.begin(), cube.end(), engine);
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond(u(engine) - 0.5, u(engine) - 0.5, u(engine) - 0.5, u(engine) - 0.5)
            .normalized()
            .toRotationMatrix();
    const Eigen::Vector3d offset(3 * u(engine), -2 * u(engine), 1 + u(engine));
    const double side = 0.2 + u(engine);
    std::vector<Eigen::Vector3d> points;
    for (const auto& x : cube) points.push_back(offset + side * (rotation * x));
    const Hull3DMeasures hull = ConvexHull3DMeasures(points);
    ASSERT_TRUE(hull.ok);
    EXPECT_NEAR(hull.area, 6 * side * side, 1e-9) << "trial " << trial;
    EXPECT_NEAR(hull.volume, side * side * side, 1e-9) << "trial " << trial;
  }
}

TEST(PrimGeomHull3D, FlatOrTooFewPointsAreNotAHull) {
  EXPECT_FALSE(ConvexHull3DMeasures(
                   {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)})
                   .ok);
  std::vector<Eigen::Vector3d> flat;
  for (int i = 0; i < 50; ++i) flat.emplace_back(i % 7, i / 7, 2.0);
  EXPECT_FALSE(ConvexHull3DMeasures(flat).ok);
}

}  // namespace
}  // namespace affordance::core::primgeom
