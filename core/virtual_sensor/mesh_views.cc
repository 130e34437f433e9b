#include "core/virtual_sensor/mesh_views.h"

#include <cmath>

namespace affordance::core {

Status MeshViewsConfig::Validate() const {
  AFF_RETURN_IF_ERROR(views.Validate());
  return sensor.Validate();
}

StatusOr<std::vector<MeshView>> RenderMeshViews(const TriangleMesh& mesh,
                                                const MeshViewsConfig& config, std::uint64_t seed) {
  AFF_RETURN_IF_ERROR(config.Validate());
  AFF_RETURN_IF_ERROR(ValidateMesh(mesh, config.limits));
  AFF_ASSIGN_OR_RETURN(const auto poses, SampleViews(Bounds(mesh), config.views, seed));
  const std::vector<PlacedMesh> scene{{&mesh, Eigen::Isometry3f::Identity(), 1}};
  // One sensor and one frame for every view: their buffers are reused.
  VirtualKinect kinect(config.sensor);
  SimulatedFrame frame;
  std::vector<MeshView> views;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    AFF_RETURN_IF_ERROR(kinect.Simulate(scene, poses[i], seed * 1000003u + i + 1, &frame));
    MeshView view;
    view.camera_from_mesh = poses[i];
    AFF_RETURN_IF_ERROR(SimulatedMeshPoints(frame, config.sensor, 1, &view.cloud.points));
    view.cloud.width = static_cast<std::uint32_t>(view.cloud.points.size());
    if (!view.cloud.points.empty()) views.push_back(std::move(view));
  }
  return views;
}

}  // namespace affordance::core
