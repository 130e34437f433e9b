#pragma once
// A global shape descriptor: fast similarity and shortlist prefilter for the expensive ones.
#include <vector>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

struct DescriptorConfig {
  int pair_samples = 20000;  // random point pairs/triples sampled for the distributions
  unsigned random_seed = 7;
  // The block of absolute extents (metres): off, the descriptor sees shape alone (the block is
  // left zero, so two clouds of one shape at any scale agree on it).
  bool absolute_size = true;
  // InvalidArgument naming the field by its configuration key ("descriptor.pair_samples: ...").
  Status Validate() const;
};

// Fixed-length vector; see shape_descriptor.cc for the layout. Empty input -> empty vector.
std::vector<float> ComputeShapeDescriptor(const Points& points, const DescriptorConfig& config);
// Distance >= 0 between two descriptors of equal length (infinity if lengths differ).
float DescriptorDistance(const std::vector<float>& a, const std::vector<float>& b);
// The distance of the surface blocks only (descriptor_layout::WeightedSurfaceDistance), as
// DescriptorDistance treats lengths.
float SurfaceDescriptorDistance(const std::vector<float>& a, const std::vector<float>& b);

}  // namespace affordance::core
