#pragma once
// The interface every RANSAC model implements (plane, sphere, cylinder, cone): a minimal-sample
// hypothesis, a point-to-model distance and a least-squares refinement on the inliers.
// Coefficients use PCL's layouts (see primitive.h).
#include <Eigen/Geometry>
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
  // Least-squares refit on the inliers; false (coefficients untouched) when it fails.
  virtual bool Refine(const OrientedPoints& cloud, const std::vector<int>& inliers,
                      Coefficients* coefficients) const = 0;
};

// normal_distance_weight 0 gives the Euclidean distances of pcl::SampleConsensusModelPlane and
// pcl::SampleConsensusModelSphere (> 0: their Normal* variants).
std::unique_ptr<ShapeModel> MakePlaneModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeSphereModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeCylinderModel(float normal_distance_weight);
std::unique_ptr<ShapeModel> MakeConeModel(float normal_distance_weight);

// Angle in [0, pi/2] between two lines with unit directions a and b (orientation ignored), as PCL
// uses for normal deviations.
float LineAngle(const Point& a, const Point& b);

}  // namespace affordance::core::primgeom
