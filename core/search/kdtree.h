#pragma once
// A static 3-D kd-tree over a copy of the points (exact nearest, k-nearest and radius queries).
// Built once, then read-only: const queries are safe from any number of threads.
// Cells split at the middle of their points' widest side and searched with per-axis distance
// bounds (nanoflann's scheme), wide leaves scanned as coordinate planes. Measured in bench/
// against pcl::KdTreeFLANN, nanoflann and Open3D's KDTreeFlann on the same queries.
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
  // All points within radius (unsorted), and their squared distances when asked for. The order
  // is one fixed order of all points (the tree's traversal), whatever the query and radius: a
  // smaller radius finds the same points less the farther ones, in the same order.
  // Every index returned refers to the order of the points given to the constructor.
  void Radius(const Point& query, float radius, std::vector<int>* indices,
              std::vector<float>* squared_distances = nullptr) const;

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
  // An inner node splits along `axis`: every point of the left child has coordinate <= low,
  // every point of the right child >= high, so a query outside [low, high] is at
  // least that far from the other side; a leaf (axis < 0) holds leaf points [begin, end).
  struct Node {
    float low = 0, high = 0;
    std::int32_t begin = 0, end = 0;  // leaf range when axis < 0
    std::int32_t left = -1, right = -1;
    std::int8_t axis = -1;
  };
  std::int32_t Build(std::int32_t begin, std::int32_t end, int depth);
  // Depth-first search below node `id`, nearer child first; visitor.Bound() is the squared
  // distance a point must beat, visitor.Leaf(begin, end) scans a leaf. min_squared is the squared
  // distance from the query to the node's bounds, axis_squared its part along each axis.
  template <class Visitor>
  void Descend(std::int32_t id, float min_squared, float axis_squared[3], const Point& query,
               Visitor& visitor) const;
  // The query's squared distance to the box of all points, and its part along each axis.
  float RootDistance(const Point& query, float axis_squared[3]) const;

  // Allocated on the first Normal() call (a tree that never serves point-to-plane ICP carries
  // none). Then per point: kEmpty, kWriting (one thread stores it) or kReady (normals[i] final,
  // published by a release store); readers that find it not ready compute their own copy.
  struct NormalCache {
    std::once_flag allocated;
    std::unique_ptr<std::atomic<std::uint8_t>[]> state;
    std::vector<Eigen::Vector3f> normals;
  };

  Points points_;  // original order (what points() returns)
  // The same points in leaf order, coordinate planes apart (x of all, then y, then z) so that a
  // leaf's distances are computed several at a time.
  std::vector<float> leaf_coordinates_;
  std::vector<std::int32_t> order_;  // order_[i] = original index of leaf point i
  std::vector<Node> nodes_;
  Point lower_ = Point::Zero(), upper_ = Point::Zero();  // box of all points
  std::shared_ptr<NormalCache> normal_cache_;            // null for an empty or moved-from tree
};

}  // namespace affordance::core
