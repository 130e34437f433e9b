#include "bench/tools/peers.h"

namespace affordance::bench::peers {

std::vector<IcpPeer> IcpPeers(const core::Points& source, const core::Points& target,
                              const IcpSettings& settings) {
  std::vector<IcpPeer> peers;
  AppendPclNoOmpIcp(source, target, settings, &peers);
#ifdef AFFORDANCE_BENCH_HAVE_OPEN3D
  AppendOpen3dIcp(source, target, settings, &peers);
#endif
  return peers;
}

std::vector<KnnPeer> KnnPeers(const core::Points& points) {
  std::vector<KnnPeer> peers;
  AppendPclNoOmpKnn(points, &peers);
#ifdef AFFORDANCE_BENCH_HAVE_NANOFLANN
  AppendNanoflannKnn(points, &peers);
#endif
#ifdef AFFORDANCE_BENCH_HAVE_OPEN3D
  AppendOpen3dKnn(points, &peers);
#endif
  return peers;
}

std::vector<VoxelPeer> VoxelPeers(const core::Points& points, float leaf_m) {
  std::vector<VoxelPeer> peers;
#ifdef AFFORDANCE_BENCH_HAVE_OPEN3D
  AppendOpen3dVoxel(points, leaf_m, &peers);
#else
  (void)points;
  (void)leaf_m;
#endif
  return peers;
}

}  // namespace affordance::bench::peers
