// Two exact ways to the same clusters (the connected components of "within tolerance"):
// - a uniform grid of tolerance-sized cells: a point's neighbours lie in its own or one of the 26
//   cells around it, so each pair of adjacent cells is compared once and joined by union-find;
// - region growing over kd-tree radius searches (PCL's algorithm), for clouds whose points crowd
//   the cells (dense raw scans), where comparing all pairs of two cells would cost more.
// Both give every point the label of its component; a link predicate, when given, must also
// hold for a pair to be joined.
#include "core/search/euclidean_clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace affordance::core {
namespace {

// Mean points per occupied cell above which the grid gives way to radius searches.
constexpr double kMaxMeanCellOccupancy = 16;
// A cell's key packs its three coordinates, offset by kCellOffset, into 21 bits each; clouds
// spanning more cells than that (far-away or degenerate input) use radius searches.
constexpr int kCellBits = 21;
constexpr std::int64_t kCellOffset = std::int64_t{1} << (kCellBits - 1);
constexpr std::int64_t kCellLimit = kCellOffset - 2;  // so that a neighbour +-1 still packs

std::uint64_t CellKey(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kCellOffset) << (2 * kCellBits)) |
         (static_cast<std::uint64_t>(y + kCellOffset) << kCellBits) |
         static_cast<std::uint64_t>(z + kCellOffset);
}

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving
      x = parent_[x];
    }
    return x;
  }
  void Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

struct CellPoint {
  std::uint64_t key;
  int index;
  bool operator<(const CellPoint& o) const { return key != o.key ? key < o.key : index < o.index; }
};

// Component label (its smallest point index) of every point, or empty when the grid does not
// suit this cloud.
std::vector<int> GridComponents(const Points& points, float tolerance,
                                const LinkPredicate& linkable) {
  std::vector<CellPoint> sorted(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::int64_t c[3];
    for (int axis = 0; axis < 3; ++axis) {
      const double x = std::floor(static_cast<double>(points[i][axis]) / tolerance);
      if (!(std::abs(x) <= static_cast<double>(kCellLimit))) return {};
      c[axis] = static_cast<std::int64_t>(x);
    }
    sorted[i] = CellPoint{CellKey(c[0], c[1], c[2]), static_cast<int>(i)};
  }
  std::sort(sorted.begin(), sorted.end());
  // Cells as runs [begin, end) of `sorted`, with their keys.
  std::vector<std::size_t> begins;
  std::vector<std::uint64_t> keys;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (i == 0 || sorted[i].key != sorted[i - 1].key) {
      begins.push_back(i);
      keys.push_back(sorted[i].key);
    }
  }
  if (static_cast<double>(points.size()) > kMaxMeanCellOccupancy * keys.size()) return {};
  begins.push_back(sorted.size());
  Points cell_ordered(points.size());  // the points in the order of `sorted`, for locality
  for (std::size_t i = 0; i < sorted.size(); ++i) cell_ordered[i] = points[sorted[i].index];
  const float squared_tolerance = tolerance * tolerance;
  DisjointSets sets(points.size());
  auto within = [&](std::size_t i, std::size_t j) {
    return (cell_ordered[j] - cell_ordered[i]).squaredNorm() <= squared_tolerance &&
           (!linkable || linkable(sorted[i].index, sorted[j].index));
  };
  // Pass 1, inside each cell. A cell is `whole` when its points then form one component.
  const std::size_t cells = keys.size();
  std::vector<char> whole(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::size_t i = begins[c]; i < begins[c + 1]; ++i)
      for (std::size_t j = i + 1; j < begins[c + 1]; ++j)
        if (within(i, j)) sets.Join(sorted[i].index, sorted[j].index);
    const int root = sets.Find(sorted[begins[c]].index);
    bool one = true;
    for (std::size_t i = begins[c] + 1; one && i < begins[c + 1]; ++i)
      one = sets.Find(sorted[i].index) == root;
    whole[c] = one;
  }
  // Pass 2, between adjacent cells a and b. When both are whole one close pair joins them all,
  // and none is needed if they are joined already; otherwise every pair is compared.
  auto join_cells = [&](std::size_t a, std::size_t b) {
    const bool both_whole = whole[a] && whole[b];
    if (both_whole && sets.Find(sorted[begins[a]].index) == sets.Find(sorted[begins[b]].index))
      return;
    for (std::size_t i = begins[a]; i < begins[a + 1]; ++i) {
      for (std::size_t j = begins[b]; j < begins[b + 1]; ++j) {
        if (!within(i, j)) continue;
        sets.Join(sorted[i].index, sorted[j].index);
        if (both_whole) return;
      }
    }
  };
  // The 13 neighbours after a cell in key order, as 5 rows of consecutive keys (dx, dy, dz in
  // [dz_min, 1]): every adjacent pair of cells is compared once. Keys grow with c, so each row
  // keeps a cursor that only moves forward.
  struct Row {
    std::int64_t offset;  // key offset of (dx, dy, 0)
    int dz_min;
    std::size_t cursor = 0;
  };
  const std::int64_t x_step = std::int64_t{1} << (2 * kCellBits),
                     y_step = std::int64_t{1} << kCellBits;
  Row rows[] = {{0, 1}, {y_step, -1}, {x_step - y_step, -1}, {x_step, -1}, {x_step + y_step, -1}};
  for (std::size_t c = 0; c < cells; ++c) {
    for (Row& row : rows) {
      const std::uint64_t lo = keys[c] + static_cast<std::uint64_t>(row.offset + row.dz_min);
      const std::uint64_t hi = keys[c] + static_cast<std::uint64_t>(row.offset + 1);
      while (row.cursor < cells && keys[row.cursor] < lo) ++row.cursor;
      for (std::size_t k = row.cursor; k < cells && keys[k] <= hi; ++k) join_cells(c, k);
    }
  }
  std::vector<int> label(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) label[i] = sets.Find(static_cast<int>(i));
  return label;
}

// The same labels by region growing from each unvisited point over radius searches.
std::vector<int> RadiusComponents(const KdTree& tree, float tolerance,
                                  const LinkPredicate& linkable) {
  const Points& points = tree.points();
  std::vector<int> label(points.size(), -1);
  std::vector<int> queue, neighbours;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (label[seed] >= 0) continue;
    queue.assign(1, static_cast<int>(seed));
    label[seed] = static_cast<int>(seed);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      tree.Radius(points[queue[head]], tolerance, &neighbours);
      for (int j : neighbours) {
        if (label[j] >= 0 || (linkable && !linkable(queue[head], j))) continue;
        label[j] = static_cast<int>(seed);
        queue.push_back(j);
      }
    }
  }
  return label;
}

// Components from labels (each the smallest index of its component): members ascending,
// components in the order of their smallest member.
std::vector<std::vector<std::uint32_t>> Group(const std::vector<int>& label) {
  std::vector<int> slot(label.size(), -1);
  std::vector<std::vector<std::uint32_t>> components;
  for (std::size_t i = 0; i < label.size(); ++i) {
    int& s = slot[label[i]];
    if (s < 0) {
      s = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[s].push_back(static_cast<std::uint32_t>(i));
  }
  return components;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> EuclideanComponents(const KdTree& tree, float tolerance,
                                                            const LinkPredicate& linkable) {
  std::vector<int> label = GridComponents(tree.points(), tolerance, linkable);
  if (label.empty() && tree.size() > 0) label = RadiusComponents(tree, tolerance, linkable);
  return Group(label);
}

std::vector<std::vector<std::uint32_t>> EuclideanComponents(const Points& points, float tolerance,
                                                            const LinkPredicate& linkable) {
  std::vector<int> label = GridComponents(points, tolerance, linkable);
  if (label.empty() && !points.empty())
    label = RadiusComponents(KdTree(points), tolerance, linkable);
  return Group(label);
}

std::vector<std::vector<int>> ExtractEuclideanClusters(const KdTree& tree, float tolerance,
                                                       int min_size, int max_size) {
  std::vector<std::vector<int>> clusters;
  for (const std::vector<std::uint32_t>& c : EuclideanComponents(tree, tolerance)) {
    const int size = static_cast<int>(c.size());
    if (size >= min_size && size <= max_size) clusters.emplace_back(c.begin(), c.end());
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace affordance::core
