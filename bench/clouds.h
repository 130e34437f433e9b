#pragma once
// Loading and converting the real clouds of ../shared/data for the bench (PCL-free header).
// Cases whose inputs do not exist are skipped with a note.
#include <string>
#include <vector>

#include "core/cloud.h"

namespace affordance::bench {

// The .pcd files in `dir`, sorted; empty when it does not exist.
std::vector<std::string> PcdFilesIn(const std::string& dir);
// Finite points of a PCD file; empty when it cannot be read.
core::Points LoadPcdPoints(const std::string& path);
// pcl::VoxelGrid centroids (leaf in metres): the bench's common input preparation.
core::Points PclVoxelized(const core::Points& points, float leaf_m);

}  // namespace affordance::bench
