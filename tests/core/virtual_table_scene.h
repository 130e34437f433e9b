// Test helper: a virtual Kinect frame (core/virtual_sensor) of objects on a 1.0 x 0.8 m table
// whose top is z = 0, seen from 0.6 m up and 0.55 m in front of the table's centre, labelled as
// the mOSD frames are (table 1, the object of mesh id k labelled 10 k), and SegmentScene's
// objects on it scored against that ground truth.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/segmentation_metrics.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/primitive_meshes.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::core::scene_internal {

// `objects` carry ids 2, 3, ... (1 is the table, added here).
inline StatusOr<Cloud> VirtualTableScene(const std::vector<PlacedMesh>& objects) {
  static const TriangleMesh table = MakeBox({1.0f, 0.8f, 0.03f});
  Eigen::Isometry3f table_pose = Eigen::Isometry3f::Identity();
  table_pose.translation() = Eigen::Vector3f(0, 0, -0.03f);
  std::vector<PlacedMesh> placed = {{&table, table_pose, 1}};
  placed.insert(placed.end(), objects.begin(), objects.end());
  const KinectModelConfig sensor;
  AFF_ASSIGN_OR_RETURN(
      auto frame,
      SimulateKinect(placed, LookAt({0.0f, -0.55f, 0.6f}, Eigen::Vector3f::Zero()), sensor, 7));
  AFF_ASSIGN_OR_RETURN(Cloud cloud, SimulatedCloud(frame, sensor));
  for (std::uint32_t& l : cloud.label) l = l < 2 ? l : 10 * l;  // the mOSD convention
  return cloud;
}

// SegmentScene's objects on `cloud` under `config`, scored against the cloud's labels.
inline SegmentationMetrics SegmentAndScore(const Cloud& cloud, const SceneConfig& config) {
  auto objects = ExtractObjects(cloud, config);
  EXPECT_TRUE(objects.ok()) << objects.status().ToString();
  if (!objects.ok()) return {};
  return EvaluateSegmentation(cloud.label, *objects);
}

}  // namespace affordance::core::scene_internal
