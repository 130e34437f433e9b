#pragma once
// The bench's peers, bench-only and never linked into the daemon: PCL built without OpenMP
// (always), Open3D and nanoflann (when found at configure time). Each peer is prepared on fixed
// inputs, so that converting into its own types is not timed, then called under the caller's
// timer. This header names none of their types.
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/cloud.h"

namespace affordance::bench::peers {

// What every ICP peer is given, the settings stock pcl::IterativeClosestPoint runs with in the
// bench: identity start, pairs within max_correspondence_m (set it beyond the clouds' extent for
// PCL's unlimited default), at most max_iterations, done once the error's relative change is
// below relative_mse (PCL's DefaultConvergenceCriteria, 1e-5).
struct IcpSettings {
  int max_iterations = 50;
  double max_correspondence_m = 1.0;
  double relative_mse = 1e-5;
};

struct IcpPeer {
  std::string baseline;  // "pcl-noomp", "open3d"
  std::string variant;   // "point_to_point", "point_to_plane"
  // The whole registration, its search structures (and target normals) built inside.
  std::function<Eigen::Matrix4f()> align;
};
std::vector<IcpPeer> IcpPeers(const core::Points& source, const core::Points& target,
                              const IcpSettings& settings);

struct KnnPeer {
  std::string baseline;         // "pcl-noomp", "nanoflann", "open3d"
  std::function<void()> build;  // builds a fresh index over the points (timed apart)
  // k nearest of every query in the index built at preparation; returns the sum of the squared
  // distances of all neighbours found, so that answers can be compared.
  std::function<double(const core::Points& queries, int k)> search;
};
std::vector<KnnPeer> KnnPeers(const core::Points& points);

struct VoxelPeer {
  std::string baseline;                     // "open3d"
  std::function<std::size_t()> downsample;  // centroid per occupied voxel; returns the count
};
std::vector<VoxelPeer> VoxelPeers(const core::Points& points, float leaf_m);

// Each library's part (defined where the library is found).
void AppendPclNoOmpIcp(const core::Points& source, const core::Points& target,
                       const IcpSettings& settings, std::vector<IcpPeer>* peers);
void AppendPclNoOmpKnn(const core::Points& points, std::vector<KnnPeer>* peers);
void AppendOpen3dIcp(const core::Points& source, const core::Points& target,
                     const IcpSettings& settings, std::vector<IcpPeer>* peers);
void AppendOpen3dKnn(const core::Points& points, std::vector<KnnPeer>* peers);
void AppendOpen3dVoxel(const core::Points& points, float leaf_m, std::vector<VoxelPeer>* peers);
void AppendNanoflannKnn(const core::Points& points, std::vector<KnnPeer>* peers);

}  // namespace affordance::bench::peers
