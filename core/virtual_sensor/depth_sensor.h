#pragma once
// Which virtual depth sensor renders a scene: the Kinect v1 (structured light, kinect_model.h) or
// a time-of-flight camera (tof_model.h), chosen by configuration.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/cloud.h"
#include "core/status.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/tof_model.h"

namespace affordance::core {

enum class DepthSensorKind { kKinectV1, kTimeOfFlight };
const char* DepthSensorKindName(DepthSensorKind kind);  // kinect_v1 | tof
std::optional<DepthSensorKind> ParseDepthSensorKind(const std::string& name);

struct DepthSensorConfig {
  DepthSensorKind kind = DepthSensorKind::kKinectV1;
  KinectModelConfig kinect;  // used when kind is kKinectV1
  TofModelConfig tof;        // used when kind is kTimeOfFlight

  // The chosen model's Validate.
  Status Validate() const;
};

// The scene through the chosen sensor, back-projected by DepthToCloud as real frames are:
// organized, NaN where no reading, Cloud::label = the mesh id seen at each pixel.
StatusOr<Cloud> SimulateSensorCloud(const std::vector<PlacedMesh>& scene,
                                    const Eigen::Isometry3f& camera_from_world,
                                    const DepthSensorConfig& config, std::uint64_t seed);

}  // namespace affordance::core
