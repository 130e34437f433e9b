#pragma once
// A mesh as the robot's sensor sees it: views sampled around it (view_sampling.h), each rendered
// by the virtual Kinect (kinect_model.h) and cut out as the real objects are (the points that
// belong to the object, unorganized), ready for the same pipeline as real frames.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/status.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/triangle_mesh.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::core {

struct MeshViewsConfig {
  ViewSamplingConfig views;
  KinectModelConfig sensor;
  MeshLimits limits;
  Status Validate() const;
};

struct MeshView {
  Cloud cloud;                         // the object's points, sensor frame, height 1
  Eigen::Isometry3f camera_from_mesh;  // the view pose
};

// Validates the mesh (ValidateMesh) and the configuration, then renders every sampled view.
// Views in which the object returns no point are left out.
StatusOr<std::vector<MeshView>> RenderMeshViews(const TriangleMesh& mesh,
                                                const MeshViewsConfig& config, std::uint64_t seed);

}  // namespace affordance::core
