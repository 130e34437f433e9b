#pragma once
// A virtual Kinect v1: renders a scene into the 640x480 raw 11-bit disparity frame the real sensor
// delivers, with its error model, then back-projects it with the same DepthToCloud as real frames.
// Noise sources (Khoshelham & Elberink 2012, "Accuracy and resolution of Kinect depth data";
// Nguyen et al. 2012, "Modeling Kinect sensor noise"):
//  - axial noise growing with depth^2: Gaussian in disparity units, sigma_z = a z^2, correlated
//    between neighbouring pixels (the sensor matches its pattern over a window of pixels);
//  - disparity quantisation: the raw value is an integer, depth steps grow with z^2 too;
//  - lateral blur at edges: near a depth edge each pixel reads its depth from a neighbour a
//    Gaussian offset away;
//  - missing returns at grazing angles (the pattern does not come back) and in the projector's
//    shadow (the IR projector sits `baseline_m` along the camera's +x axis).
// Deterministic for a seed (the same standard library gives the same frame).
#include <cstdint>
#include <vector>

#include "core/capture/frame_source.h"
#include "core/cloud.h"
#include "core/status.h"
#include "core/virtual_sensor/rasterizer.h"

namespace affordance::core {

struct KinectModelConfig {
  CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  ImageSize size;
  float axial_sigma_at_1m_m = 0.0015f;  // sigma_z = a z^2 (Khoshelham & Elberink: ~1.5 mm at 1 m)
  // Width of the box over which the axial noise is correlated, pixels (1: independent pixels).
  // 5 makes the local noise of rendered boxes and cylinders (RMS distance to the plane of 16
  // neighbours: 0.37 / 0.38 mm) match the real mOSD learn objects' (0.37 / 0.46 mm) at the
  // sigma above; independent pixels give 0.52 / 0.54 mm (tools/mesh_vs_real).
  int noise_correlation_px = 5;
  float lateral_sigma_px = 0.6f;  // 0: no edge blur
  // Returns fade out from `grazing_start_deg` (all kept) to `grazing_end_deg` (none kept), the
  // angle between the viewing ray and the surface normal.
  float grazing_start_deg = 70.f;
  float grazing_end_deg = 85.f;
  float baseline_m = 0.075f;  // projector offset along +x; 0: no shadows
  // Depth range of valid readings.
  float min_depth_m = 0.5f;
  float max_depth_m = 5.0f;

  Status Validate() const;
};

// A simulated frame and its ground truth: the mesh id seen at each pixel (0 = none or no reading).
struct SimulatedFrame {
  DepthFrame frame;
  std::vector<std::uint32_t> id;
  // Every reading lies in columns [first_column, end_column) and rows [first_row, end_row)
  // (clipped to the frame): the virtual Kinect sets the box it wrote, SimulatedMeshPoints scans
  // only it. The default is the whole frame.
  std::uint32_t first_column = 0, end_column = UINT32_MAX, first_row = 0, end_row = UINT32_MAX;
};

// The virtual Kinect as an object that keeps its per-view buffers (the render, the readings, the
// noise field) and reuses the output frame's, so that rendering many views allocates once. The
// frame for a scene, pose and seed is exactly SimulateKinect's, whatever was rendered before.
// One per thread.
class VirtualKinect {
 public:
  explicit VirtualKinect(const KinectModelConfig& config) : config_(config) {}
  const KinectModelConfig& config() const { return config_; }

  // Renders `scene` from `camera_from_world` into `out` (its vectors' capacity reused).
  Status Simulate(const std::vector<PlacedMesh>& scene, const Eigen::Isometry3f& camera_from_world,
                  std::uint64_t seed, SimulatedFrame* out);

 private:
  KinectModelConfig config_;
  DepthRender render_;
  std::vector<bool> shadow_;
  std::vector<float> depth_, noise_, white_, ring_, sum_;
};

// Renders `scene` from `camera_from_world` (x right, y down, z forward) through the sensor model.
StatusOr<SimulatedFrame> SimulateKinect(const std::vector<PlacedMesh>& scene,
                                        const Eigen::Isometry3f& camera_from_world,
                                        const KinectModelConfig& config, std::uint64_t seed);

// DepthToCloud of the frame (organized, NaN where no reading), Cloud::label = the mesh id.
StatusOr<Cloud> SimulatedCloud(const SimulatedFrame& simulated, const KinectModelConfig& config);

// The points of SimulatedCloud whose label is `id`, in pixel order, without the organized cloud
// (what a view of one object needs): the same values as filtering SimulatedCloud, into `out`
// (cleared first, its capacity reused).
Status SimulatedMeshPoints(const SimulatedFrame& simulated, const KinectModelConfig& config,
                           std::uint32_t id, Points* out);

// Raw Kinect v1 disparity of a depth (inverse of KinectDisparityToMetres, not rounded).
float MetresToKinectDisparity(float depth_m);

}  // namespace affordance::core
