#include "core/virtual_sensor/depth_sensor.h"

#include "core/capture/depth_to_cloud.h"

namespace affordance::core {

const char* DepthSensorKindName(DepthSensorKind kind) {
  return kind == DepthSensorKind::kKinectV1 ? "kinect_v1" : "tof";
}

std::optional<DepthSensorKind> ParseDepthSensorKind(const std::string& name) {
  if (name == "kinect_v1") return DepthSensorKind::kKinectV1;
  if (name == "tof") return DepthSensorKind::kTimeOfFlight;
  return std::nullopt;
}

Status DepthSensorConfig::Validate() const {
  return kind == DepthSensorKind::kKinectV1 ? kinect.Validate() : tof.Validate();
}

StatusOr<Cloud> SimulateSensorCloud(const std::vector<PlacedMesh>& scene,
                                    const Eigen::Isometry3f& camera_from_world,
                                    const DepthSensorConfig& config, std::uint64_t seed) {
  if (config.kind == DepthSensorKind::kKinectV1) {
    AFF_ASSIGN_OR_RETURN(const SimulatedFrame frame,
                         SimulateKinect(scene, camera_from_world, config.kinect, seed));
    return SimulatedCloud(frame, config.kinect);
  }
  AFF_ASSIGN_OR_RETURN(const SimulatedFrame frame,
                       SimulateTof(scene, camera_from_world, config.tof, seed));
  AFF_ASSIGN_OR_RETURN(Cloud cloud, DepthToCloud(frame.frame, config.tof.intrinsics));
  cloud.label = frame.id;
  return cloud;
}

}  // namespace affordance::core
