#pragma once
// A virtual time-of-flight depth camera, the second sensor the generalisation tests ask with:
// other intrinsics and resolution than the Kinect v1 (a Kinect v2-like 512x424 at ~70 degrees),
// another noise law and other failures. Error model (Sarbolandi, Lefloch & Kolb 2015, "Kinect
// range sensing: structured-light versus time-of-flight Kinect"; Fankhauser et al. 2015,
// "Kinect v2 for mobile robot navigation: evaluation and modeling"):
//  - axial noise independent per pixel, sigma = a + b z (growing linearly with depth);
//  - no disparity quantisation: depth is reported in whole millimetres;
//  - "flying pixels" at depth edges: a pixel whose footprint straddles two surfaces reads a
//    depth between them;
//  - missing returns at grazing angles (over a narrower band than the Kinect's pattern) and a
//    small share of random dropouts; no projector shadow (the emitter sits by the lens).
// Deterministic for a seed.
#include <cstdint>

#include "core/capture/frame_source.h"
#include "core/status.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/rasterizer.h"

namespace affordance::core {

struct TofModelConfig {
  CameraIntrinsics intrinsics{365.f, 365.f, 255.5f, 211.5f};
  ImageSize size{512, 424};
  float sigma_base_m = 0.0015f;     // a: sigma at the lens
  float sigma_per_metre = 0.0012f;  // b: added per metre of depth
  float dropout = 0.01f;            // share of valid pixels that return nothing at random
  // Flying pixels: a pixel with a neighbour (4-connected) deeper by more than
  // `flying_edge_m` reads, with probability `flying_probability`, a uniform blend of the two.
  float flying_edge_m = 0.05f;
  float flying_probability = 0.5f;
  float grazing_start_deg = 78.f;  // returns fade out from here (all kept) ...
  float grazing_end_deg = 88.f;    // ... to here (none kept)
  float min_depth_m = 0.5f;
  float max_depth_m = 4.5f;

  Status Validate() const;
};

// Renders `scene` from `camera_from_world` (x right, y down, z forward): a kMillimetres frame
// and the mesh id per pixel (0 = no reading).
StatusOr<SimulatedFrame> SimulateTof(const std::vector<PlacedMesh>& scene,
                                     const Eigen::Isometry3f& camera_from_world,
                                     const TofModelConfig& config, std::uint64_t seed);

}  // namespace affordance::core
