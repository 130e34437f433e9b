#include "core/search/kdtree.h"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace affordance::core {
namespace {

constexpr std::int32_t kLeafSize = 12;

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
    leaf_points_.resize(points_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) leaf_points_[i] = points_[order_[i]];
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
  (hi - lo).maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(
      order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
      [&](std::int32_t a, std::int32_t b) { return points_[a][axis] < points_[b][axis]; });
  const float split = points_[order_[mid]][axis];
  const std::int32_t left = Build(begin, mid, depth + 1);
  const std::int32_t right = Build(mid, end, depth + 1);
  Node& node = nodes_[id];
  node.axis = static_cast<std::int8_t>(axis);
  node.split = split;
  node.left = left;
  node.right = right;
  return id;
}

int KdTree::Nearest(const Point& query, float* squared_distance, float max_distance) const {
  float best = max_distance == std::numeric_limits<float>::infinity()
                   ? std::numeric_limits<float>::infinity()
                   : max_distance * max_distance;
  int best_index = -1;
  if (nodes_.empty()) {
    if (squared_distance) *squared_distance = best;
    return -1;
  }
  // Iterative descent with an explicit stack of (node, lower bound on squared distance).
  std::int32_t stack_nodes[128];
  float stack_bounds[128];
  int top = 0;
  stack_nodes[top] = 0;
  stack_bounds[top++] = 0.f;
  while (top > 0) {
    --top;
    if (stack_bounds[top] >= best) continue;
    std::int32_t id = stack_nodes[top];
    for (;;) {
      const Node& node = nodes_[id];
      if (node.axis < 0) {
        for (std::int32_t i = node.begin; i < node.end; ++i) {
          const float d = (leaf_points_[i] - query).squaredNorm();
          if (d < best) {
            best = d;
            best_index = i;
          }
        }
        break;
      }
      const float diff = query[node.axis] - node.split;
      const std::int32_t near = diff < 0 ? node.left : node.right;
      const std::int32_t far = diff < 0 ? node.right : node.left;
      const float bound = diff * diff;
      if (bound < best && top < 128) {
        stack_nodes[top] = far;
        stack_bounds[top++] = bound;
      }
      id = near;
    }
  }
  if (squared_distance) *squared_distance = best;
  return best_index < 0 ? -1 : order_[best_index];
}

void KdTree::KNearest(const Point& query, int k, std::vector<int>* indices,
                      std::vector<float>* squared_distances) const {
  indices->clear();
  if (squared_distances) squared_distances->clear();
  if (nodes_.empty() || k <= 0) return;
  // The k best so far, ascending (insertion into a short array beats a heap for small k);
  // `worst` is the k-th best distance once k are found, the pruning bound.
  std::vector<Candidate> best_large;
  Candidate best_small[32];
  Candidate* best = best_small;
  if (k > 32) {
    best_large.resize(static_cast<std::size_t>(k));
    best = best_large.data();
  }
  int count = 0;
  float worst = std::numeric_limits<float>::infinity();
  std::int32_t stack_nodes[128];
  float stack_bounds[128];
  std::vector<std::pair<std::int32_t, float>> overflow;  // only for degenerate deep trees
  int top = 0;
  stack_nodes[top] = 0;
  stack_bounds[top++] = 0.f;
  while (top > 0 || !overflow.empty()) {
    std::int32_t id;
    float bound;
    if (!overflow.empty()) {
      std::tie(id, bound) = overflow.back();
      overflow.pop_back();
    } else {
      --top;
      id = stack_nodes[top];
      bound = stack_bounds[top];
    }
    if (bound >= worst) continue;
    for (;;) {
      const Node& node = nodes_[id];
      if (node.axis < 0) {
        for (std::int32_t i = node.begin; i < node.end; ++i) {
          const float d = (leaf_points_[i] - query).squaredNorm();
          if (!(d < worst)) continue;
          int at = count < k ? count++ : k - 1;  // the last one drops out when full
          while (at > 0 && best[at - 1].squared_distance > d) {
            best[at] = best[at - 1];
            --at;
          }
          best[at] = Candidate{d, i};
          if (count == k) worst = best[k - 1].squared_distance;
        }
        break;
      }
      const float diff = query[node.axis] - node.split;
      const std::int32_t near = diff < 0 ? node.left : node.right;
      const std::int32_t far = diff < 0 ? node.right : node.left;
      if (diff * diff < worst) {
        if (top < 128) {
          stack_nodes[top] = far;
          stack_bounds[top++] = diff * diff;
        } else {
          overflow.emplace_back(far, diff * diff);
        }
      }
      id = near;
    }
  }
  indices->resize(static_cast<std::size_t>(count));
  if (squared_distances) squared_distances->resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    (*indices)[i] = order_[best[i].index];
    if (squared_distances) (*squared_distances)[i] = best[i].squared_distance;
  }
}

void KdTree::Radius(const Point& query, float radius, std::vector<int>* indices) const {
  indices->clear();
  if (nodes_.empty() || !(radius >= 0)) return;
  const float r2 = radius * radius;
  std::vector<std::int32_t> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (node.axis < 0) {
      for (std::int32_t i = node.begin; i < node.end; ++i)
        if ((leaf_points_[i] - query).squaredNorm() <= r2) indices->push_back(order_[i]);
      continue;
    }
    const float diff = query[node.axis] - node.split;
    if (diff <= radius) stack.push_back(node.left);
    if (diff >= -radius) stack.push_back(node.right);
  }
}

}  // namespace affordance::core
