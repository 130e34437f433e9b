#pragma once
// Depth discontinuities of an organized frame, counted between voxels (internal to core/scene).
// Two 4-neighbouring pixels whose depths differ by more than
//   sigmas * axial_sigma_at_1m * z^2      (z the nearer depth, m)
// lie on two sides of a depth edge: the Kinect's axial noise grows with the square of the depth
// (Khoshelham & Elberink 2012: ~1.5 mm at 1 m), so a jump many times that noise is an occluding
// boundary between surfaces, not noise on one surface. Touching objects one in front of the other
// meet at such a jump even where their voxels are neighbours in 3-D.
//
// Voxels a and b are separated by a depth edge when their 4-neighbouring pixel pairs jump more
// often than jump_fraction of the time. Voxels without a pixel pair between them (neighbours in
// 3-D a few pixels apart) are separated when either holds a jumping pixel: next to a depth edge
// only links that the image confirms are kept.
#include <cstdint>
#include <vector>

#include "core/cloud.h"

namespace affordance::core::scene_internal {

struct DepthEdgeOptions {
  float sigmas = 6.0f;                  // jump threshold in noise sigmas at the pixel's depth
  float axial_sigma_at_1m_m = 0.0015f;  // (m) sigma_z = a z^2
  float jump_fraction = 0.5f;           // of the pixel pairs between two voxels
};

struct PixelPairCount {
  std::uint32_t jumps = 0;   // neighbouring pixel pairs across a depth edge
  std::uint32_t smooth = 0;  // neighbouring pixel pairs without one
};

class DepthEdges {
 public:
  static constexpr std::uint32_t kNoVoxel = 0xffffffffu;
  // cloud: organized; pixel_voxel: per pixel, its voxel (< voxels) or kNoVoxel. Without
  // organisation nothing is ever separated.
  DepthEdges(const Cloud& cloud, const std::vector<std::uint32_t>& pixel_voxel, std::size_t voxels,
             const DepthEdgeOptions& options);
  // The 4-neighbouring pixel pairs with one pixel in voxel a and one in b (a != b).
  PixelPairCount Between(std::uint32_t a, std::uint32_t b) const;
  bool OnEdge(std::uint32_t voxel) const { return on_edge_[voxel]; }
  bool Separated(std::uint32_t a, std::uint32_t b) const;

 private:
  float Threshold(float depth) const { return scale_ * depth * depth; }

  DepthEdgeOptions options_;
  float scale_;
  std::vector<bool> on_edge_;  // per voxel: holds a pixel of a jumping pair
  // Per voxel v, its higher-numbered pixel-neighbour voxels others_[offsets_[v] .. offsets_[v+1])
  // and their pixel pair counts.
  std::vector<std::uint32_t> offsets_, others_;
  std::vector<PixelPairCount> counts_;
};

}  // namespace affordance::core::scene_internal
