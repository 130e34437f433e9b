#pragma once
// The interface every RANSAC model implements (plane, sphere, cylinder, cone): a minimal-sample
// hypothesis, a point-to-model distance and a least-squares refinement on the inliers.
// Coefficients use PCL's layouts (see primitive.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/cloud.h"
#include "core/primgeom/primitive.h"

namespace affordance::core::primgeom {

using Coefficients = std::vector<float>;

// The cloud a model is fitted to: points with one unit normal each.
struct OrientedPoints {
  const Points& points;
  const Points& normals;
};

// Points and normals of a subset copied into contiguous arrays (structure of arrays, padded
// with copies of the last point to a multiple of kBlock), the layout the vectorised inlier count
// reads. `size` is the subset's size.
struct PackedPoints {
  static constexpr int kBlock = 16;
  using Block = Eigen::Array<float, kBlock, 1>;
  std::vector<float> x, y, z, nx, ny, nz;
  std::vector<int> index;  // the subset's cloud indices, unpadded
  int size = 0;
  PackedPoints(const OrientedPoints& cloud, const std::vector<int>& indices);
  Point point(int i) const { return Point(x[i], y[i], z[i]); }
  Point normal(int i) const { return Point(nx[i], ny[i], nz[i]); }
};

class ShapeModel {
 public:
  virtual ~ShapeModel() = default;
  virtual PrimitiveType type() const = 0;
  // Number of points a hypothesis is computed from.
  virtual int sample_size() const = 0;
  // Hypothesis from the points `sample[0..sample_size)`; false when the sample is degenerate.
  virtual bool FromSample(const OrientedPoints& cloud, const int* sample,
                          Coefficients* coefficients) const = 0;
  // The distance RANSAC thresholds: Euclidean, or for models that use normals
  // |w * angle + (1 - w) * euclidean| as pcl::SACSegmentationFromNormals.
  virtual float Distance(const Coefficients& coefficients, const Point& point,
                         const Point& normal) const = 0;
  // Distance(...) < threshold; models with normals skip the angle when the Euclidean part alone
  // already exceeds the threshold.
  virtual bool IsInlier(const Coefficients& coefficients, const Point& point, const Point& normal,
                        float threshold) const = 0;
  // Number of `indices` that are inliers; once that number cannot reach `at_least` any more the
  // count stops and returns what it has (then < at_least). The hot loop of RANSAC.
  virtual int CountInliers(const Coefficients& coefficients, const OrientedPoints& cloud,
                           const std::vector<int>& indices, float threshold,
                           int at_least) const = 0;
  // CountInliers over packed points: the Euclidean part evaluated kBlock points at a time, the
  // normal part only where that passes. Counts exactly what CountInliers counts.
  virtual int CountInliersPacked(const Coefficients& coefficients, const PackedPoints& points,
                                 float threshold, int at_least) const = 0;
  // The `indices` that are inliers, in the order given.
  virtual std::vector<int> Inliers(const Coefficients& coefficients, const OrientedPoints& cloud,
                                   const std::vector<int>& indices, float threshold) const = 0;
  // Inliers over packed points (their cloud indices, in packing order): exactly what Inliers
  // selects.
  virtual std::vector<int> InliersPacked(const Coefficients& coefficients,
                                         const PackedPoints& points, float threshold) const = 0;
  // Least-squares refit on the inliers; false (coefficients untouched) when it fails.
  virtual bool Refine(const OrientedPoints& cloud, const std::vector<int>& inliers,
                      Coefficients* coefficients) const = 0;
};

// The loops of CountInliers and Inliers over a model's prepared inlier test: a functor
// bool(point, normal) holding the hypothesis' constants (unit axis, sine and cosine of an angle,
// ...) computed once, not per point.
template <class Test>
int CountInliersWith(const Test& test, const OrientedPoints& cloud, const std::vector<int>& indices,
                     int at_least) {
  int count = 0;
  const int n = static_cast<int>(indices.size());
  for (int k = 0; k < n; ++k) {
    const int i = indices[k];
    count += test(cloud.points[i], cloud.normals[i]);
    // (k + 1) points seen: at most count + n - k - 1 inliers in all.
    if (((k + 1) & 15) == 0 && count + n - k - 1 < at_least) break;
  }
  return count;
}

// Scalar and block versions of the operations the inlier tests use.
inline float Sqrt(float x) { return std::sqrt(x); }
inline float Abs(float x) { return std::abs(x); }
inline float Select(bool condition, float a, float b) { return condition ? a : b; }
inline float Min(float x, float y) { return std::min(x, y); }
inline PackedPoints::Block Sqrt(const PackedPoints::Block& x) { return x.sqrt(); }
inline PackedPoints::Block Abs(const PackedPoints::Block& x) { return x.abs(); }
inline PackedPoints::Block Min(const PackedPoints::Block& x, float y) { return x.min(y); }
template <class Condition>
inline PackedPoints::Block Select(const Condition& condition, const PackedPoints::Block& a,
                                  const PackedPoints::Block& b) {
  return condition.select(a, b);
}

// The shared frame of every model's prepared test (CRTP): `Test` defines, templated so that one
// formula serves a point (float) and a block of points (PackedPoints::Block),
//   Euclidean<T>(x, y, z): the Euclidean distance e, and
//   Combined<T>(x, y, z, nx, ny, nz, e): the distance RANSAC thresholds (ShapeModel::Distance),
//     |w * angle + (1 - w) * e| or e alone where the normal part does not apply.
// Since angle >= 0, (1 - w) * e >= threshold rejects a point before its normal is looked at
// (the gate); in floating point too, so the gate never changes a count.
// Both are forced inline (EIGEN_ALWAYS_INLINE): left to the compiler, the block versions of
// their helpers became calls, one per 16 points (9% of PrimGeom's time in a profile).
template <class Test>
class GatedInlierTest {
 public:
  GatedInlierTest(float weight, float threshold) : weight_(weight), threshold_(threshold) {}
  bool operator()(const Point& p, const Point& n) const {
    const Test& test = static_cast<const Test&>(*this);
    const float euclidean = test.Euclidean(p.x(), p.y(), p.z());
    if (!(gate_factor() * euclidean < threshold_)) return false;
    return test.Combined(p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), euclidean) < threshold_;
  }
  float Distance(const Point& p, const Point& n) const {
    const Test& test = static_cast<const Test&>(*this);
    return test.Combined(p.x(), p.y(), p.z(), n.x(), n.y(), n.z(),
                         test.Euclidean(p.x(), p.y(), p.z()));
  }
  float gate_factor() const { return 1 - weight_; }
  float threshold() const { return threshold_; }

 protected:
  // |w * angle + (1 - w) * e|, the normal-weighted distance of
  // pcl::SampleConsensusModelFromNormals.
  template <class T>
  EIGEN_ALWAYS_INLINE T Weighted(const T& angle, const T& euclidean) const {
    return Abs(T(weight_ * angle + gate_factor() * euclidean));
  }
  float weight_, threshold_;
};

// Calls visit(begin, end, passes) for each block of packed points [begin, begin + end), with
// passes the block's mask of inliers (lanes >= end are padding). visit returns false to stop.
template <class Test, class Visit>
void ForEachPackedBlock(const Test& test, const PackedPoints& points, Visit visit) {
  using Block = PackedPoints::Block;
  constexpr int kBlock = PackedPoints::kBlock;
  for (int begin = 0; begin < points.size; begin += kBlock) {
    const Block x = Block::Map(&points.x[begin]), y = Block::Map(&points.y[begin]),
                z = Block::Map(&points.z[begin]);
    const Block euclidean = test.Euclidean(x, y, z);
    const int end = std::min(kBlock, points.size - begin);
    Eigen::Array<bool, kBlock, 1> passes = Eigen::Array<bool, kBlock, 1>::Constant(false);
    if ((test.gate_factor() * euclidean.head(end) < test.threshold()).any()) {
      const Block nx = Block::Map(&points.nx[begin]), ny = Block::Map(&points.ny[begin]),
                  nz = Block::Map(&points.nz[begin]);
      passes = test.Combined(x, y, z, nx, ny, nz, euclidean) < test.threshold();
    }
    if (!visit(begin, end, passes)) break;
  }
}

template <class Test>
int CountInliersPackedWith(const Test& test, const PackedPoints& points, int at_least) {
  int count = 0;
  ForEachPackedBlock(test, points, [&](int begin, int end, const auto& passes) {
    count += static_cast<int>(passes.head(end).count());
    // begin + end points seen: at most count + size - begin - end inliers in all.
    return count + points.size - begin - end >= at_least;
  });
  return count;
}

template <class Test>
std::vector<int> InliersPackedWith(const Test& test, const PackedPoints& points) {
  std::vector<int> inliers;
  ForEachPackedBlock(test, points, [&](int begin, int end, const auto& passes) {
    for (int lane = 0; lane < end; ++lane)
      if (passes[lane]) inliers.push_back(points.index[begin + lane]);
    return true;
  });
  return inliers;
}

template <class Test>
std::vector<int> InliersWith(const Test& test, const OrientedPoints& cloud,
                             const std::vector<int>& indices) {
  std::vector<int> inliers;
  for (int i : indices)
    if (test(cloud.points[i], cloud.normals[i])) inliers.push_back(i);
  return inliers;
}

// ShapeModel's inlier members for a model class `Model` (CRTP) that defines a prepared test
// Model::InlierTest(coefficients, normal_distance_weight, threshold).
template <class Model>
class ModelWithInlierTest : public ShapeModel {
 public:
  explicit ModelWithInlierTest(float normal_distance_weight) : weight_(normal_distance_weight) {}
  float Distance(const Coefficients& c, const Point& p, const Point& n) const final {
    return typename Model::InlierTest(c, weight_, 0).Distance(p, n);
  }
  bool IsInlier(const Coefficients& c, const Point& p, const Point& n,
                float threshold) const final {
    return typename Model::InlierTest(c, weight_, threshold)(p, n);
  }
  int CountInliers(const Coefficients& c, const OrientedPoints& cloud,
                   const std::vector<int>& indices, float threshold, int at_least) const final {
    return CountInliersWith(typename Model::InlierTest(c, weight_, threshold), cloud, indices,
                            at_least);
  }
  int CountInliersPacked(const Coefficients& c, const PackedPoints& points, float threshold,
                         int at_least) const final {
    return CountInliersPackedWith(typename Model::InlierTest(c, weight_, threshold), points,
                                  at_least);
  }
  std::vector<int> Inliers(const Coefficients& c, const OrientedPoints& cloud,
                           const std::vector<int>& indices, float threshold) const final {
    return InliersWith(typename Model::InlierTest(c, weight_, threshold), cloud, indices);
  }
  std::vector<int> InliersPacked(const Coefficients& c, const PackedPoints& points,
                                 float threshold) const final {
    return InliersPackedWith(typename Model::InlierTest(c, weight_, threshold), points);
  }

 protected:
  float weight_;  // normal distance weight w
};

// normal_distance_weight 0 gives the Euclidean distances of pcl::SampleConsensusModelPlane and
// pcl::SampleConsensusModelSphere (> 0: their Normal* variants).
std::unique_ptr<ShapeModel> MakePlaneModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeSphereModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeCylinderModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeConeModel(float normal_distance_weight);

// Angle in [0, pi/2] between two lines whose unit directions have dot product `cosine`
// (orientation ignored), as PCL uses for normal deviations: acos(|cosine|) by Abramowitz &
// Stegun 4.4.45 (|error| <= 7e-5 rad, i.e. below 1e-5 m after the normal weight), ~4x cheaper
// than std::acos and vectorisable.
template <class T>
EIGEN_ALWAYS_INLINE T LineAngleOfCosine(const T& cosine) {
  const T x = Min(Abs(cosine), 1.f);
  return Sqrt(T(1.f - x)) * (1.5707288f + x * (-0.2121144f + x * (0.0742610f - 0.0187293f * x)));
}

}  // namespace affordance::core::primgeom
