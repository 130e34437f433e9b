#pragma once
// PrimGeom (Section 4.2.2): a cloud as Euclidean clusters, each represented by the primitive
// (plane, sphere, cylinder, cone) whose RANSAC fit has the most inliers, subject to the study's
// sanity limits.
#include <vector>

#include "core/cloud.h"

namespace affordance::core {

enum class PrimitiveType { kPlane = 0, kSphere = 1, kCylinder = 2, kCone = 3 };
const char* PrimitiveTypeName(PrimitiveType type);

struct Primitive {
  PrimitiveType type = PrimitiveType::kPlane;
  // PCL's coefficient layouts: plane (nx ny nz d), sphere (cx cy cz r),
  // cylinder (px py pz dx dy dz r), cone (apex xyz, axis xyz, opening half-angle rad).
  std::vector<float> coefficients;
  int inliers = 0;      // points within the model's distance threshold
  float area_m2 = 0;    // convex hull area; for planes the 2-D hull in the plane
  float volume_m3 = 0;  // convex hull volume; 0 for flat clusters
  Point centroid = Point::Zero();
  Eigen::Vector3f extent_m = Eigen::Vector3f::Zero();  // principal extents, descending
  Points points;  // the cluster's points (downsampled), for score_diff (eq. 4.5)

  float radius() const;  // sphere/cylinder radius, 0 otherwise
};

}  // namespace affordance::core
