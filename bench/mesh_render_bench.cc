// (h) mesh_render: the virtual Kinect's z-buffer rasteriser against the straightforward per-pixel
// ray caster (core/virtual_sensor/ray_caster.h, one ray per pixel against every triangle behind
// a bounding-box test), same scene and pose, 640x480, seen from a table-top pose 0.7 m away:
// a 25 x 16 x 6 cm box evenly tessellated (midpoint subdivision: 768 / 12k / 197k triangles) and
// a 19 cm cylinder of 1k / 10k triangles (cap fans of sliver triangles: the rasteriser's worst
// case). The ray caster only up to 12k triangles (it takes seconds beyond). Also the whole
// sensor model per view (rasterising, the projector shadow, noise, back-projection), fresh
// (SimulateKinect + SimulatedCloud) and as a mesh's views are rendered (a VirtualKinect whose
// buffers are kept, the object's points only).
// And a generated furniture room (core/virtual_sensor/furniture_room.h) seen from a standing
// robot's head: the whole view through the Kinect and the time-of-flight models, against the
// ray caster's ideal depth of the same view.
#include <cmath>
#include <string>

#include "bench/bench_util.h"
#include "core/virtual_sensor/depth_sensor.h"
#include "core/virtual_sensor/furniture_room.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/primitive_meshes.h"
#include "core/virtual_sensor/rasterizer.h"
#include "core/virtual_sensor/ray_caster.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::bench {

namespace {

// Median ms of one whole view of `room` through `sensor`, and its valid points.
double WholeViewMs(const Options& options, const core::FurnitureRoom& room,
                   const Eigen::Isometry3f& camera, const core::DepthSensorConfig& sensor,
                   std::size_t* returns) {
  return MedianMs(options.repeats(), [&] {
    auto cloud = core::RenderRoomView(room, camera, sensor, 1);
    *returns = 0;
    for (const auto& p : cloud->points) *returns += p.allFinite();
  });
}

void RoomViewCase(const Options& options, std::vector<CaseResult>* results) {
  auto room = core::GenerateFurnitureRoom({}, 1);
  if (!room.ok()) return;
  const auto views = core::InstanceViews(*room, core::kWallInstance + 1, 1,
                                         core::ViewSamplingConfig{}.furniture, 1);
  if (!views.ok()) return;
  const Eigen::Isometry3f camera = views->front();
  const core::CameraIntrinsics k = core::CameraIntrinsics::KinectV1();
  std::size_t triangles = 0;
  for (const auto& placed : room->placed) triangles += placed.mesh->triangles.size();
  core::DepthRender raster, rays;
  CaseResult row;
  row.name = "mesh_render/room_whole_kinect_view";
  core::DepthSensorConfig kinect, tof;
  tof.kind = core::DepthSensorKind::kTimeOfFlight;
  std::size_t kinect_returns = 0, tof_returns = 0;
  row.ours_ms = WholeViewMs(options, *room, camera, kinect, &kinect_returns);
  row.baseline_ms = MedianMs(1, [&] { core::RayCast(room->placed, camera, k, {}, &rays); });
  row.extra["raster_ms"] =
      MedianMs(options.repeats(), [&] { core::Rasterize(room->placed, camera, k, {}, &raster); });
  row.extra["tof_view_ms"] = WholeViewMs(options, *room, camera, tof, &tof_returns);
  row.extra["baseline"] = "ray_caster";
  row.extra["triangles"] = triangles;
  row.extra["meshes"] = room->placed.size();
  row.extra["kinect_returns"] = kinect_returns;
  row.extra["tof_returns"] = tof_returns;
  results->push_back(row);
}

}  // namespace

void MeshRenderCase(const Options& options, std::vector<CaseResult>* results,
                    std::vector<std::string>* notes) {
  struct Model {
    std::string name;
    core::TriangleMesh mesh;
  };
  std::vector<Model> models;
  const core::TriangleMesh box = core::MakeBox({0.25f, 0.16f, 0.06f});
  for (const int levels : {3, 5, 7})
    if (!options.quick || levels < 7) models.push_back({"box", core::Subdivide(box, levels)});
  // MakeCylinder: 4 triangles per segment.
  for (const int n : {1000, 10000})
    models.push_back({"cylinder", core::MakeCylinder(0.19f, 0.13f, n / 4)});
  const core::CameraIntrinsics k = core::CameraIntrinsics::KinectV1();
  const Eigen::Isometry3f camera = core::LookAt({0.45f, -0.35f, 0.45f}, {0, 0, 0.05f});
  for (const Model& model : models) {
    const core::TriangleMesh& mesh = model.mesh;
    const std::size_t n = mesh.triangles.size();
    const std::vector<core::PlacedMesh> scene{{&mesh, Eigen::Isometry3f::Identity(), 1}};
    core::DepthRender raster, rays;
    const double ours_ms =
        MedianMs(options.repeats(), [&] { core::Rasterize(scene, camera, k, {}, &raster); });
    // The general row-by-row traversal of every triangle (same render): what choosing the
    // traversal per triangle saves.
    core::DepthRender by_rows;
    const double rows_ms = MedianMs(options.repeats(), [&] {
      core::Rasterize(scene, camera, k, {}, &by_rows, core::RasterTraversal::kRows);
    });
    const core::KinectModelConfig sensor;
    std::size_t returns = 0;
    const double sensor_ms = MedianMs(options.repeats(), [&] {
      auto frame = core::SimulateKinect(scene, camera, sensor, 1);
      auto cloud = core::SimulatedCloud(*frame, sensor);
      returns = 0;
      for (const auto& p : cloud->points) returns += p.allFinite();
    });
    // The same view as a mesh's views are rendered: one sensor and frame kept across views, the
    // object's points only (no organized cloud).
    core::VirtualKinect kinect(sensor);
    core::SimulatedFrame frame;
    core::Points object;
    const double reused_ms = MedianMs(options.repeats(), [&] {
      if (kinect.Simulate(scene, camera, 1, &frame).ok())
        (void)core::SimulatedMeshPoints(frame, sensor, 1, &object);
    });
    CaseResult row;
    row.name = "mesh_render/" + model.name + "_" + std::to_string(n) + "_triangles";
    row.ours_ms = ours_ms;
    std::size_t hit = 0, agree = 0;
    for (std::size_t i = 0; i < raster.depth.size(); ++i) hit += raster.face[i] >= 0;
    if (n <= 13000) {
      row.baseline_ms =
          MedianMs(options.quick ? 1 : 3, [&] { core::RayCast(scene, camera, k, {}, &rays); });
      for (std::size_t i = 0; i < raster.depth.size(); ++i)
        agree += (raster.face[i] >= 0) == (rays.face[i] >= 0) &&
                 (raster.face[i] < 0 || std::abs(raster.depth[i] - rays.depth[i]) < 1e-4f);
      row.extra["pixels_agreeing"] = double(agree) / raster.depth.size();
    } else {
      notes->push_back("mesh_render: ray caster left out at " +
                       std::to_string(mesh.triangles.size()) + " triangles (seconds per view)");
    }
    row.extra["triangles"] = mesh.triangles.size();
    row.extra["raster_rows_ms"] = rows_ms;
    row.extra["pixels_hit"] = hit;
    row.extra["kinect_view_ms"] = sensor_ms;
    row.extra["kinect_returns"] = returns;
    row.extra["kinect_view_reused_ms"] = reused_ms;
    row.extra["kinect_view_reused_points"] = object.size();
    results->push_back(row);
  }
  RoomViewCase(options, results);
}

}  // namespace affordance::bench
