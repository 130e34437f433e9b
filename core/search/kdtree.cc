#include "core/search/kdtree.h"

#include <algorithm>
#include <numeric>

namespace affordance::core {
namespace {

// Points per leaf at most. A leaf's distances are computed several at a time, so a wide leaf
// costs less than the nodes above it would: 32 was the best size measured in bench/ over both the
// raw 20k-point object clouds (kdtree_nearest) and the 1 cm ICP targets (icp_pair).
constexpr std::int32_t kLeafSize = 32;

struct Candidate {
  float squared_distance;
  int index;
  bool operator<(const Candidate& o) const { return squared_distance < o.squared_distance; }
};

}  // namespace

KdTree::KdTree(Points points) : points_(std::move(points)) {
  order_.resize(points_.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (!points_.empty()) {
    nodes_.reserve(2 * points_.size() / kLeafSize + 2);
    Build(0, static_cast<std::int32_t>(points_.size()), 0);
    const std::size_t n = points_.size();
    leaf_coordinates_.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) leaf_coordinates_[a * n + i] = points_[order_[i]][a];
    lower_ = upper_ = points_.front();
    for (const Point& p : points_) {
      lower_ = lower_.cwiseMin(p);
      upper_ = upper_.cwiseMax(p);
    }
    normal_cache_ = std::make_shared<NormalCache>();
  }
}

std::int32_t KdTree::Build(std::int32_t begin, std::int32_t end, int depth) {
  const std::int32_t id = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back(Node{});
  if (end - begin <= kLeafSize || depth > 60) {
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    return id;
  }
  Eigen::Vector3f lo = points_[order_[begin]], hi = lo;
  for (std::int32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[order_[i]]);
    hi = hi.cwiseMax(points_[order_[i]]);
  }
  int axis = 0;
  if ((hi - lo).maxCoeff(&axis) <= 0) {  // all points equal: one leaf
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    return id;
  }
  // Split the widest side of the points' box at its middle (cells stay near cubic, as
  // nanoflann's), both sides non-empty since the side is not flat.
  const float middle = 0.5f * (lo[axis] + hi[axis]);
  const std::int32_t mid = static_cast<std::int32_t>(
      std::partition(order_.begin() + begin, order_.begin() + end,
                     [&](std::int32_t i) { return points_[i][axis] < middle; }) -
      order_.begin());
  float low = lo[axis], high = hi[axis];
  for (std::int32_t i = begin; i < mid; ++i) low = std::max(low, points_[order_[i]][axis]);
  for (std::int32_t i = mid; i < end; ++i) high = std::min(high, points_[order_[i]][axis]);
  const std::int32_t left = Build(begin, mid, depth + 1);
  const std::int32_t right = Build(mid, end, depth + 1);
  Node& node = nodes_[id];
  node.axis = static_cast<std::int8_t>(axis);
  node.low = low;
  node.high = high;
  node.left = left;
  node.right = right;
  return id;
}

float KdTree::RootDistance(const Point& query, float axis_squared[3]) const {
  float sum = 0;
  for (int a = 0; a < 3; ++a) {
    const float below = lower_[a] - query[a], above = query[a] - upper_[a];
    const float outside = below > 0 ? below : (above > 0 ? above : 0.f);
    axis_squared[a] = outside * outside;
    sum += axis_squared[a];
  }
  return sum;
}

template <class Visitor>
void KdTree::Descend(std::int32_t id, float min_squared, float axis_squared[3], const Point& query,
                     Visitor& visitor) const {
  const Node& node = nodes_[id];
  if (node.axis < 0) {
    visitor.Leaf(node.begin, node.end);
    return;
  }
  // The near side is the one nearer the query; the far side's bound replaces this axis's part
  // of the distance by the gap to the far child's points (nanoflann's scheme).
  const int axis = node.axis;
  const float value = query[axis];
  const bool left_near = value - node.low < node.high - value;
  const float gap = left_near ? node.high - value : value - node.low;
  Descend(left_near ? node.left : node.right, min_squared, axis_squared, query, visitor);
  const float old_axis = axis_squared[axis];
  const float far_squared = min_squared + gap * gap - old_axis;
  if (!(far_squared < visitor.Bound())) return;
  axis_squared[axis] = gap * gap;
  Descend(left_near ? node.right : node.left, far_squared, axis_squared, query, visitor);
  axis_squared[axis] = old_axis;
}

namespace {

// Squared distances from the query to leaf points [begin, begin + count) of the coordinate
// planes x, y, z (count <= kLeafChunk); a loop the compiler vectorises.
constexpr std::int32_t kLeafChunk = 64;
void LeafDistances(const float* x, const float* y, const float* z, const Point& query,
                   std::int32_t begin, std::int32_t count, float* out) {
  const float qx = query.x(), qy = query.y(), qz = query.z();
  for (std::int32_t i = 0; i < count; ++i) {
    const float dx = x[begin + i] - qx, dy = y[begin + i] - qy, dz = z[begin + i] - qz;
    out[i] = dx * dx + dy * dy + dz * dz;
  }
}

// Calls take(index, squared distance) for every point of leaf points [begin, end).
template <class Take>
void ScanLeaf(const std::vector<float>& planes, const Point& query, std::int32_t begin,
              std::int32_t end, Take&& take) {
  const std::size_t n = planes.size() / 3;
  const float* x = planes.data();
  float distances[kLeafChunk];
  for (std::int32_t chunk = begin; chunk < end; chunk += kLeafChunk) {
    const std::int32_t count = std::min(kLeafChunk, end - chunk);
    LeafDistances(x, x + n, x + 2 * n, query, chunk, count, distances);
    for (std::int32_t i = 0; i < count; ++i) take(chunk + i, distances[i]);
  }
}

// The nearest point strictly closer than the bound it starts with.
struct NearestVisitor {
  const std::vector<float>& planes;
  const Point& query;
  float best;
  std::int32_t best_index = -1;
  float Bound() const { return best; }
  void Leaf(std::int32_t begin, std::int32_t end) {
    // The leaf's minimum first (a vectorised reduction); the index is looked for only when it
    // beats the best, which few leaves do once the search has closed in.
    const std::size_t n = planes.size() / 3;
    const float* x = planes.data();
    float distances[kLeafChunk];
    for (std::int32_t chunk = begin; chunk < end; chunk += kLeafChunk) {
      const std::int32_t count = std::min(kLeafChunk, end - chunk);
      LeafDistances(x, x + n, x + 2 * n, query, chunk, count, distances);
      float leaf_min = best;
      for (std::int32_t i = 0; i < count; ++i)
        leaf_min = distances[i] < leaf_min ? distances[i] : leaf_min;
      if (!(leaf_min < best)) continue;
      for (std::int32_t i = 0; i < count; ++i)
        if (distances[i] == leaf_min) {
          best = leaf_min;
          best_index = chunk + i;
          break;
        }
    }
  }
};

// The k nearest so far, ascending (insertion into a short array beats a heap for small k);
// the k-th best distance once k are found is the pruning bound.
struct KNearestVisitor {
  const std::vector<float>& planes;
  const Point& query;
  Candidate* best;
  int k;
  int count = 0;
  float worst = std::numeric_limits<float>::infinity();
  float Bound() const { return worst; }
  void Leaf(std::int32_t begin, std::int32_t end) {
    ScanLeaf(planes, query, begin, end, [&](std::int32_t i, float d) {
      if (!(d < worst)) return;
      int at = count < k ? count++ : k - 1;  // the last one drops out when full
      while (at > 0 && best[at - 1].squared_distance > d) {
        best[at] = best[at - 1];
        --at;
      }
      best[at] = Candidate{d, i};
      if (count == k) worst = best[k - 1].squared_distance;
    });
  }
};

}  // namespace

int KdTree::Nearest(const Point& query, float* squared_distance, float max_distance) const {
  const float bound = max_distance == std::numeric_limits<float>::infinity()
                          ? std::numeric_limits<float>::infinity()
                          : max_distance * max_distance;
  NearestVisitor visitor{leaf_coordinates_, query, bound};
  if (!nodes_.empty()) {
    float axis_squared[3];
    const float root = RootDistance(query, axis_squared);
    if (root < bound) Descend(0, root, axis_squared, query, visitor);
  }
  if (squared_distance) *squared_distance = visitor.best;
  return visitor.best_index < 0 ? -1 : order_[visitor.best_index];
}

void KdTree::KNearest(const Point& query, int k, std::vector<int>* indices,
                      std::vector<float>* squared_distances) const {
  indices->clear();
  if (squared_distances) squared_distances->clear();
  if (nodes_.empty() || k <= 0) return;
  std::vector<Candidate> best_large;
  Candidate best_small[32];
  Candidate* best = best_small;
  if (k > 32) {
    best_large.resize(static_cast<std::size_t>(k));
    best = best_large.data();
  }
  KNearestVisitor visitor{leaf_coordinates_, query, best, k};
  float axis_squared[3];
  Descend(0, RootDistance(query, axis_squared), axis_squared, query, visitor);
  const int count = visitor.count;
  indices->resize(static_cast<std::size_t>(count));
  if (squared_distances) squared_distances->resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    (*indices)[i] = order_[best[i].index];
    if (squared_distances) (*squared_distances)[i] = best[i].squared_distance;
  }
}

void KdTree::Radius(const Point& query, float radius, std::vector<int>* indices,
                    std::vector<float>* squared_distances) const {
  indices->clear();
  if (squared_distances) squared_distances->clear();
  if (nodes_.empty() || !(radius >= 0)) return;
  const float r2 = radius * radius;
  // Depth-first, right child first. Build stops splitting below depth 61, so the stack (at most
  // one pending sibling per level, plus the node in hand) never holds more than 64 nodes.
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.axis < 0) {
      ScanLeaf(leaf_coordinates_, query, node.begin, node.end, [&](std::int32_t i, float d) {
        if (!(d <= r2)) return;
        indices->push_back(order_[i]);
        if (squared_distances) squared_distances->push_back(d);
      });
      continue;
    }
    const float value = query[node.axis];
    if (value - node.low <= radius) stack[top++] = node.left;
    if (node.high - value <= radius) stack[top++] = node.right;
  }
}

}  // namespace affordance::core
