#pragma once
// A static 3-D kd-tree over a copy of the points (exact nearest, k-nearest and radius queries).
// Built once, then read-only: const queries are safe from any number of threads.
// PCL's KdTreeFLANN costs ~2.8 us per nearest query on these clouds (platform notes); this one
// is measured against it in bench/.
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "core/cloud.h"

namespace affordance::core {

class KdTree {
 public:
  KdTree() = default;
  explicit KdTree(Points points);

  // Index of the nearest point and its squared distance; -1 if the tree is empty or no point
  // lies within max_distance.
  int Nearest(const Point& query, float* squared_distance,
              float max_distance = std::numeric_limits<float>::infinity()) const;
  // Up to k nearest, sorted by distance.
  void KNearest(const Point& query, int k, std::vector<int>* indices,
                std::vector<float>* squared_distances) const;
  // All points within radius (unsorted).
  // Every index returned refers to the order of the points given to the constructor.
  void Radius(const Point& query, float radius, std::vector<int>* indices) const;

  // The points in their original order: points()[i] is the point whose index queries return.
  const Points& points() const { return points_; }
  std::size_t size() const { return points_.size(); }

  // Unit surface normal at points()[index]: the least-variance axis of its kNormalNeighbours
  // nearest points (PCA, as pcl::NormalEstimation with k neighbours), sign unspecified; zero where
  // fewer than 3 points exist or they are collinear (core/geometry/neighbourhood_pca.h).
  // Estimated on first use per point and cached, so ICP pays only for the points it pairs with,
  // once per tree. Thread-safe; copies of a tree share the cache.
  static constexpr int kNormalNeighbours = 10;
  Eigen::Vector3f Normal(int index) const;

 private:
  struct Node {
    float split = 0;
    std::int32_t begin = 0, end = 0;  // leaf range in order_ when axis < 0
    std::int32_t left = -1, right = -1;
    std::int8_t axis = -1;
  };
  std::int32_t Build(std::int32_t begin, std::int32_t end, int depth);

  // Allocated on the first Normal() call (a tree that never serves point-to-plane ICP carries
  // none). Then per point: kEmpty, kWriting (one thread stores it) or kReady (normals[i] final,
  // published by a release store); readers that find it not ready compute their own copy.
  struct NormalCache {
    std::once_flag allocated;
    std::unique_ptr<std::atomic<std::uint8_t>[]> state;
    std::vector<Eigen::Vector3f> normals;
  };

  Points points_;                    // original order (what points() returns)
  Points leaf_points_;               // the same points in leaf order, for cache-friendly search
  std::vector<std::int32_t> order_;  // order_[i] = original index of leaf_points_[i]
  std::vector<Node> nodes_;
  std::shared_ptr<NormalCache> normal_cache_;  // null for an empty or moved-from tree
};

}  // namespace affordance::core
