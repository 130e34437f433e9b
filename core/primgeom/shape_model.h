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
                        float threshold) const {
    return Distance(coefficients, point, normal) < threshold;
  }
  // Number of `indices` that are inliers; once that number cannot reach `at_least` any more the
  // count stops and returns what it has (then < at_least). The hot loop of RANSAC: models
  // override it with CountInliersOf so that IsInlier is not a virtual call per point.
  virtual int CountInliers(const Coefficients& coefficients, const OrientedPoints& cloud,
                           const std::vector<int>& indices, float threshold, int at_least) const;
  // Least-squares refit on the inliers; false (coefficients untouched) when it fails.
  virtual bool Refine(const OrientedPoints& cloud, const std::vector<int>& inliers,
                      Coefficients* coefficients) const = 0;
};

// ShapeModel::CountInliers for a final model class: its IsInlier inlined.
template <class Model>
int CountInliersOf(const Model& model, const Coefficients& c, const OrientedPoints& cloud,
                   const std::vector<int>& indices, float threshold, int at_least) {
  int count = 0;
  const int n = static_cast<int>(indices.size());
  for (int k = 0; k < n; ++k) {
    const int i = indices[k];
    count += model.Model::IsInlier(c, cloud.points[i], cloud.normals[i], threshold);
    // (k + 1) points seen: at most count + n - k - 1 inliers in all.
    if (((k + 1) & 15) == 0 && count + n - k - 1 < at_least) break;
  }
  return count;
}

// normal_distance_weight 0 gives the Euclidean distances of pcl::SampleConsensusModelPlane and
// pcl::SampleConsensusModelSphere (> 0: their Normal* variants).
std::unique_ptr<ShapeModel> MakePlaneModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeSphereModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeCylinderModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeConeModel(float normal_distance_weight);

// Angle in [0, pi/2] between two lines with unit directions a and b (orientation ignored), as PCL
// uses for normal deviations. Inline: the inlier test's hot spot.
inline float LineAngle(const Point& a, const Point& b) {
  // acos(x) for x in [0, 1] by Abramowitz & Stegun 4.4.45 (|error| <= 7e-5 rad, i.e. below
  // 1e-5 m after the normal weight), ~4x cheaper than std::acos.
  const float x = std::min(1.f, std::abs(a.dot(b)));
  return std::sqrt(1.f - x) * (1.5707288f + x * (-0.2121144f + x * (0.0742610f - 0.0187293f * x)));
}

}  // namespace affordance::core::primgeom
