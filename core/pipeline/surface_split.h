#pragma once
// Surface split of an organized crop: a detector's box crop handed over as its image patch (the
// pixels of the box, NaN elsewhere) is cut into smooth surfaces, and the surfaces that leave the
// box are dropped. Two 4-neighbouring pixels lie on one surface unless a depth edge separates
// them (core/scene/depth_edges.h: a jump of many axial noise sigmas) or their normals (from the
// pixels normal_window_px to either side) differ by more than max_normal_angle_deg. Only flat
// pixels (agreeing so with all their neighbours) grow a surface: a crease or a flying pixel joins
// one but carries it no further, as PCL's region growing stops at high curvature, and pixels no
// surface reaches are dropped. A floor meets a wall or a piece at a crease; a drawer front and its
// neighbour's meet at a gap whose far side (the body 2 cm behind, the next front's top face)
// breaks the surface where the sensor resolves it.
// A detector's box holds its object whole, so a surface that reaches the patch's edge (within
// border_px) runs on beyond the box: the floor, a wall, a neighbour. It is dropped, except the
// centre surface, the one with the most pixels in the patch's middle third (a detector centres its
// box on the object; with a tight box the object itself reaches the edge). Surfaces inside the
// patch are kept. If fewer than min_object_points would remain, every valid pixel is kept. Pure
// function of its input.
// The crop box prior (box_margin_m > 0): the patch is a detector's box grown by box_margin_m on
// every side, and the box holds one piece, so a kept point that lies outside the valid pixels'
// camera-axes bounds (x, y) shrunk by box_margin_m is dropped too: the part of the centre surface
// that runs on beyond the box (a drawer front's coplanar neighbours, a door's flush frame).
// docs/EVALUATION.md "Surface split and teaching with context" measures it
// on furniture crops: it does not resolve coplanar drawer fronts 6 mm apart at 1.4-3 m.
#include <cstddef>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

struct SurfaceSplitConfig {
  bool enabled = false;  // on: organized inputs are split before preprocessing
  int normal_window_px = 4;
  float max_normal_angle_deg = 20.f;
  float jump_sigmas = 3.f;              // depth-edge threshold, in axial noise sigmas
  float axial_sigma_at_1m_m = 0.0015f;  // sigma_z = a z^2 (m)
  int border_px = 1;
  float box_margin_m = 0.f;  // the crop box prior: the detector's box grown by this; 0: off
  std::size_t min_object_points = 30;

  // InvalidArgument "surfaces.<key>: <why>" for the first key out of range.
  Status Validate() const;
};

struct SurfaceSplit {
  Points points;  // the kept pixels' points, in pixel order
  std::size_t valid_pixels = 0;
  int surfaces = 0, dropped_surfaces = 0;
  bool fell_back = false;  // too little was left: `points` holds every valid pixel
};

// InvalidArgument for an invalid config or a cloud that is not organized or has no valid pixel.
StatusOr<SurfaceSplit> SplitSurfaces(const Cloud& patch, const SurfaceSplitConfig& config);

}  // namespace affordance::core
