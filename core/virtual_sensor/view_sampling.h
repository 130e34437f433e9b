#pragma once
// Where a robot's sensor meets an object: around it, from a table-top height and distance range
// for small things, from a standing robot's head for furniture. The world frame is the mesh's
// (+z up, the object standing on z = 0, see triangle_mesh.h).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/status.h"
#include "core/virtual_sensor/triangle_mesh.h"

namespace affordance::core {

struct ViewRange {
  float height_min_m, height_max_m;      // sensor above the surface the object stands on
  float distance_min_m, distance_max_m;  // horizontal, sensor to the object's vertical axis
};

struct ViewSamplingConfig {
  int views_per_mesh = 12;
  // Small objects on a table: the mOSD learn frames see theirs from 0.6-1.0 m (median 0.70 m to
  // a box's centroid, measured by tools/mesh_vs_real), looking down at them.
  ViewRange tabletop{0.3f, 0.6f, 0.45f, 0.8f};
  // Furniture, from a standing robot's head.
  ViewRange furniture{1.1f, 1.6f, 1.4f, 3.0f};
  float furniture_min_height_m = 0.5f;  // taller meshes are furniture
  float aim_jitter_m = 0.02f;           // the sensor aims at the centre plus this much noise
  float roll_jitter_deg = 3.f;

  Status Validate() const;
};

// `views_per_mesh` camera_from_world poses (camera frame x right, y down, z forward) spread
// evenly in azimuth around the mesh with a random offset; height and distance drawn uniformly in
// the range its size selects. Deterministic for a seed.
StatusOr<std::vector<Eigen::Isometry3f>> SampleViews(const MeshBounds& bounds,
                                                     const ViewSamplingConfig& config,
                                                     std::uint64_t seed);

// A camera at `eye` looking at `target` with `up` (world) pointing up in the image.
Eigen::Isometry3f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                         const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ());

}  // namespace affordance::core
