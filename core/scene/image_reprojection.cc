#include "core/scene/image_reprojection.h"

#include <cmath>

namespace affordance::core::scene_internal {
namespace {

// Pixel index of every input point under `camera` (kNoSource for non-finite points), or nullopt
// when the cloud does not re-project under it (the contract in the header).
std::optional<std::vector<std::uint32_t>> PixelsUnder(const Cloud& cloud,
                                                      const ReprojectionCamera& camera,
                                                      const ReprojectionOptions& options) {
  const CameraIntrinsics& k = camera.intrinsics;
  std::vector<std::uint32_t> pixel(cloud.points.size(), ReprojectedFrame::kNoSource);
  std::vector<bool> taken(std::size_t{camera.width} * camera.height, false);
  std::size_t finite = 0, on_grid = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Point& p = cloud.points[i];
    if (!p.allFinite()) continue;
    ++finite;
    if (!(p.z() > 0)) return std::nullopt;
    const float u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
    const float col = std::round(u), row = std::round(v);
    if (!(col >= 0 && row >= 0 && col < static_cast<float>(camera.width) &&
          row < static_cast<float>(camera.height)))
      return std::nullopt;
    if (std::abs(u - col) <= options.max_offset_px && std::abs(v - row) <= options.max_offset_px)
      ++on_grid;
    const std::size_t at =
        static_cast<std::size_t>(row) * camera.width + static_cast<std::size_t>(col);
    if (taken[at]) return std::nullopt;
    taken[at] = true;
    pixel[i] = static_cast<std::uint32_t>(at);
  }
  if (finite == 0 ||
      static_cast<double>(on_grid) < options.min_on_grid_fraction * static_cast<double>(finite))
    return std::nullopt;
  return pixel;
}

}  // namespace

std::vector<ReprojectionCamera> KinectV1Cameras() {
  return {{CameraIntrinsics{525.0f, 525.0f, 319.5f, 239.5f}, 640, 480},
          {CameraIntrinsics::KinectV1(), 640, 480}};
}

std::optional<ReprojectedFrame> ReprojectToImage(const Cloud& cloud,
                                                 const ReprojectionOptions& options) {
  if (cloud.organized() || cloud.points.size() >= ReprojectedFrame::kNoSource) return std::nullopt;
  for (const ReprojectionCamera& camera : options.cameras) {
    const std::optional<std::vector<std::uint32_t>> pixel = PixelsUnder(cloud, camera, options);
    if (!pixel) continue;
    const std::size_t size = std::size_t{camera.width} * camera.height;
    ReprojectedFrame frame;
    frame.camera = camera;
    frame.image.width = camera.width;
    frame.image.height = camera.height;
    frame.image.points.assign(size, Point::Constant(NAN));
    const bool rgb = cloud.rgb.size() == cloud.points.size();
    const bool label = cloud.label.size() == cloud.points.size();
    if (rgb) frame.image.rgb.assign(size, 0);
    if (label) frame.image.label.assign(size, 0);
    frame.source.assign(size, ReprojectedFrame::kNoSource);
    for (std::size_t i = 0; i < pixel->size(); ++i) {
      const std::uint32_t at = (*pixel)[i];
      if (at == ReprojectedFrame::kNoSource) continue;
      frame.image.points[at] = cloud.points[i];
      if (rgb) frame.image.rgb[at] = cloud.rgb[i];
      if (label) frame.image.label[at] = cloud.label[i];
      frame.source[at] = static_cast<std::uint32_t>(i);
    }
    return frame;
  }
  return std::nullopt;
}

}  // namespace affordance::core::scene_internal
