#pragma once
// A picture of a segmented scene for people: a top view and a front view side by side (same
// scale, orthographic), every object's points in a distinct colour with its label written above
// it, all other valid points grey (lighter = nearer the viewer of that panel). Returns PNG bytes.
//
// Frame: `up` is the support's normal (or image up, -y of the sensor, when zero); forward is the
// sensor's optical axis made perpendicular to up; right = forward x up. Top view: right across,
// forward upwards (far at the top). Front view: right across, up upwards.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud.h"
#include "core/scene/scene.h"
#include "core/status.h"

namespace affordance::core {

struct RenderOptions {
  int panel_width = 480;  // pixels per view
  int panel_height = 400;
  Eigen::Vector3f up = Eigen::Vector3f::Zero();  // zero: (0, -1, 0), image up
  float margin = 0.12f;                          // (m) shown around the objects' extent
  float max_depth = 2.5f;  // points farther along the optical axis are not drawn
  int point_size = 2;      // square splat side in pixels
  int text_scale = 2;      // font magnification
};

// The colour object k is drawn in (distinct for the first 12, then cycling).
std::array<std::uint8_t, 3> ObjectColour(std::size_t k);

// labels[k] names objects[k]; missing or empty labels are written as "#k". Object indices out of
// range are ignored. InvalidArgument for bad options or a cloud without a point to draw.
StatusOr<std::string> RenderScene(const Cloud& cloud, const std::vector<SceneObject>& objects,
                                  const std::vector<std::string>& labels,
                                  const RenderOptions& options = {});
// Same, with the support plane's normal as up when the segmentation found one.
StatusOr<std::string> RenderScene(const Cloud& cloud, const SceneSegmentation& segmentation,
                                  const std::vector<std::string>& labels,
                                  RenderOptions options = {});

}  // namespace affordance::core
