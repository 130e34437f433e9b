#pragma once
// The layout of the shape descriptor (kDescriptorLength floats) and how DescriptorDistance
// weighs its blocks. Histograms are normalised to sum 1; blocks are compared with L1:
//   [0, 3)    log of the robust principal extents (5th-95th percentile, metres), descending
//   [3, 19)   D2: distances of random point pairs / largest extent (shape, scale-free)
//   [19, 29)  |n_i . n_j| of random point pairs (flat faces: peaks at 0 and 1; curved: spread)
//   [29, 39)  surface variation per point, in [0, 1/3]
//   [39, 49)  |n . a_min|: normals against the axis of least extent (object frame)
namespace affordance::core::descriptor_layout {

constexpr int kScaleBegin = 0, kScaleEnd = 3;
constexpr int kD2Begin = 3, kD2End = 19;
constexpr int kNormalPairBegin = 19, kNormalPairEnd = 29;
constexpr int kVariationBegin = 29, kVariationEnd = 39;
constexpr int kAxisBegin = 39, kAxisEnd = 49;
constexpr int kDescriptorLength = 49;

// The distance from the L1 sums of the five blocks, in this one order of operations (every
// caller gets the same float, bit for bit). Scale: the mean absolute log-ratio of the extents
// (0.69 = a factor of 2 on every axis).
inline float WeightedDistance(float scale_l1, float d2_l1, float normal_pair_l1, float variation_l1,
                              float axis_l1) {
  const float scale = scale_l1 / 3.f;
  return 1.0f * scale + 0.5f * d2_l1 + 1.0f * normal_pair_l1 + 0.5f * variation_l1 + 0.5f * axis_l1;
}

// The surface blocks alone, weighted as in WeightedDistance: the kind of surfaces an object has
// (flat faces, curved ones, how they meet), whatever its size and outline.
inline float WeightedSurfaceDistance(float normal_pair_l1, float variation_l1) {
  return 1.0f * normal_pair_l1 + 0.5f * variation_l1;
}

}  // namespace affordance::core::descriptor_layout
