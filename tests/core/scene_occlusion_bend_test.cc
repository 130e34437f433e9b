// The occlusion merge's bend test (core/scene/occlusion_merge.h, max_bend_deg) on a frame of the
// virtual Kinect (core/virtual_sensor, its noise model; ground truth = the mesh seen at each
// pixel): two boxes turned 40 degrees either way stand in a V behind a post, their inner ends at
// one depth. Along an image row each face runs at its own angle, so they are two objects; a
// wide box behind the same post runs straight on and is one.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/segmentation_metrics.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/primitive_meshes.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::core {
namespace {

struct Solid {
  TriangleMesh mesh;
  Eigen::Vector3f at;  // base centre on the table (z = 0 top), m
  float yaw_deg = 0;
};

// Table (id 1) and the solids (ids 2..), seen from 0.9 m in front and 0.55 m above; labels in the
// mOSD convention (1 the table, 10 * id objects).
Cloud Render(const std::vector<Solid>& solids) {
  const TriangleMesh table = MakeBox({1.2f, 0.8f, 0.03f});
  std::vector<PlacedMesh> placed;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.translation().z() = -0.03f;
  placed.push_back({&table, pose, 1});
  for (std::size_t s = 0; s < solids.size(); ++s) {
    Eigen::Isometry3f p = Eigen::Isometry3f::Identity();
    p.translation() = solids[s].at;
    p.rotate(Eigen::AngleAxisf(solids[s].yaw_deg * static_cast<float>(M_PI) / 180.0f,
                               Eigen::Vector3f::UnitZ()));
    placed.push_back({&solids[s].mesh, p, static_cast<std::uint32_t>(s + 2)});
  }
  const KinectModelConfig sensor;
  StatusOr<SimulatedFrame> frame =
      SimulateKinect(placed, LookAt({0, -0.9f, 0.55f}, {0, 0.05f, 0.05f}), sensor, /*seed=*/7);
  EXPECT_TRUE(frame.ok()) << frame.status().ToString();
  StatusOr<Cloud> cloud = SimulatedCloud(*frame, sensor);
  EXPECT_TRUE(cloud.ok());
  for (std::uint32_t& l : cloud->label) l = l >= 2 ? 10 * l : l;
  return std::move(cloud).value();
}

SegmentationMetrics Score(const Cloud& frame, const SceneConfig& config) {
  StatusOr<std::vector<SceneObject>> objects = ExtractObjects(frame, config);
  EXPECT_TRUE(objects.ok()) << objects.status().ToString();
  return objects.ok() ? EvaluateSegmentation(frame.label, *objects) : SegmentationMetrics{};
}

TEST(SceneOcclusionBend, FacesMeetingAtAnAngleBehindAnOccluderStayApart) {
  const Cloud frame = Render({{MakeCylinder(0.04f, 0.30f), {0, -0.12f, 0}},
                              {MakeBox({0.20f, 0.08f, 0.12f}), {-0.085f, 0.07f, 0}, 40},
                              {MakeBox({0.20f, 0.08f, 0.12f}), {0.085f, 0.07f, 0}, -40}});
  SceneConfig bend;
  bend.occlusion_max_bend_deg = 25;
  const SegmentationMetrics m = Score(frame, bend);
  EXPECT_EQ(m.gt_objects, 3);
  EXPECT_EQ(m.recovered, 3);
  EXPECT_EQ(m.under_segmented, 0);

  SceneConfig any_bend = bend;
  any_bend.occlusion_max_bend_deg = 0;
  EXPECT_EQ(Score(frame, any_bend).under_segmented, 1);
}

TEST(SceneOcclusionBend, AFaceRunningStraightOnBehindAnOccluderIsJoined) {
  const Cloud frame = Render({{MakeCylinder(0.04f, 0.30f), {0, -0.12f, 0}},
                              {MakeBox({0.40f, 0.08f, 0.12f}), {0, 0.07f, 0}}});
  SceneConfig bend;
  bend.occlusion_max_bend_deg = 25;
  const SegmentationMetrics m = Score(frame, bend);
  EXPECT_EQ(m.gt_objects, 2);
  EXPECT_EQ(m.recovered, 2);
  EXPECT_EQ(m.over_segmented, 0);
  SceneConfig no_merge = bend;
  no_merge.merge_occluded = false;
  EXPECT_EQ(Score(frame, no_merge).over_segmented, 1);
}

}  // namespace
}  // namespace affordance::core
