#pragma once
// A picture of a segmented scene for people, drawn with cairo: a top view and a front view side by
// side (same scale, orthographic), every object's points in its own colour with its caption (the
// CLI writes "#id label confidence") beside it, no two captions overlapping, the support plane
// (tinted in the top view, a dashed line in the front view) and a scale bar in each view. Other
// valid points are grey, lighter when higher (top) or nearer (front). PNG, SVG or PDF by the
// file's extension (drawing/canvas.h).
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

namespace affordance::drawing {

// The picture is the two views side by side, kScenePanelGap apart: 2 * panel_width +
// kScenePanelGap wide, panel_height high.
inline constexpr int kScenePanelGap = 6;

struct ScenePictureOptions {
  int panel_width = 560;  // pixels (points for SVG/PDF) per view
  int panel_height = 460;
  Eigen::Vector3f up = Eigen::Vector3f::Zero();  // zero: the support normal, else (0, -1, 0)
  float margin_m = 0.12f;                        // shown around the objects' extent
  float max_depth_m = 2.5f;       // points farther along the optical axis are not drawn
  int point_size = 2;             // square splat side in pixels
  float support_band_m = 0.015f;  // background points this close to the support plane are tinted
};

// The colour object k is drawn in (distinct for the first 12, then cycling).
std::array<std::uint8_t, 3> ObjectColour(std::size_t k);

// captions[k] names segmentation.objects[k] ("#k" when missing or empty). Object indices out of
// range are ignored. InvalidArgument for bad options, an unknown extension or a cloud without a
// point to draw; NotFound when the file cannot be written.
core::Status DrawScenePicture(const core::Cloud& cloud, const core::SceneSegmentation& segmentation,
                              const std::vector<std::string>& captions, const std::string& path,
                              ScenePictureOptions options = {});

}  // namespace affordance::drawing
