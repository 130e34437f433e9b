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
  std::vector<MeshView> views;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    AFF_ASSIGN_OR_RETURN(const SimulatedFrame frame,
                         SimulateKinect(scene, poses[i], config.sensor, seed * 1000003u + i + 1));
    AFF_ASSIGN_OR_RETURN(const Cloud organized, SimulatedCloud(frame, config.sensor));
    MeshView view;
    view.camera_from_mesh = poses[i];
    for (std::size_t p = 0; p < organized.points.size(); ++p)
      if (organized.label[p] == 1 && organized.points[p].allFinite())
        view.cloud.points.push_back(organized.points[p]);
    view.cloud.width = static_cast<std::uint32_t>(view.cloud.points.size());
    if (!view.cloud.points.empty()) views.push_back(std::move(view));
  }
  return views;
}

}  // namespace affordance::core
