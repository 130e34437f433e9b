#pragma once
// Ideal depth of a scene of meshes as a pinhole camera sees it: a z-buffer rasteriser (pixel
// centres at integer (u, v), the convention DepthToCloud back-projects with), no noise. The
// Kinect model (kinect_model.h) turns it into a sensor frame.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/capture/frame_source.h"
#include "core/virtual_sensor/triangle_mesh.h"

namespace affordance::core {

// One mesh placed in the world. `id` (> 0) labels its pixels and points.
struct PlacedMesh {
  const TriangleMesh* mesh = nullptr;
  Eigen::Isometry3f world_from_mesh = Eigen::Isometry3f::Identity();
  std::uint32_t id = 1;
};

struct ImageSize {
  int width = 640;
  int height = 480;
};

// Per pixel (row-major): depth z in metres along the optical axis (+inf where nothing is hit) and
// the hit face (-1 where nothing is hit), whose camera-frame unit normal and mesh id are in
// face_normal / face_id.
struct DepthRender {
  ImageSize size;
  std::vector<float> depth;
  std::vector<std::int32_t> face;
  std::vector<Eigen::Vector3f> face_normal;
  std::vector<std::uint32_t> face_id;
  // Every hit lies in columns [first_column, end_column) and rows [first_row, end_row): the whole
  // image, or less where the renderer knows (Rasterize: its drawn triangles' bounding boxes).
  int first_column = 0, end_column = 0, first_row = 0, end_row = 0;
};

// Triangles with a vertex closer than this to the camera plane are not drawn (no clipping: the
// sensor sees nothing that close anyway).
constexpr float kRasterNearPlaneM = 0.05f;

// How Rasterize walks a triangle's pixels. Every traversal draws exactly the pixel centres that
// pass one coverage test (the edge functions >= 0, evaluated one way) with the same depth, so the
// render does not depend on it (a line's ends are solved per edge, then any centre within 1e-3 px
// of an end is tested; solving errs by orders of magnitude less). kFastest picks per triangle: a
// bounding box of a few pixels is tested centre by centre, a triangle whose rows outnumber its
// columns by more than its area in pixels (a vertical sliver) is walked by columns, any other by
// rows. kRows walks every triangle by rows (the general path; tests).
enum class RasterTraversal { kFastest, kRows };

// Renders `scene` seen from `camera_from_world` (camera frame: x right, y down, z forward).
// Both faces of every triangle are drawn.
void Rasterize(const std::vector<PlacedMesh>& scene, const Eigen::Isometry3f& camera_from_world,
               const CameraIntrinsics& intrinsics, ImageSize size, DepthRender* out,
               RasterTraversal traversal = RasterTraversal::kFastest);

}  // namespace affordance::core
