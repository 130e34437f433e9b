// Incremental convex hull: a tetrahedron of extreme points, then every further point (farthest
// from the centroid first) replaces the faces it sees by a fan over their horizon. Faces keep
// their vertices counter-clockwise seen from outside; a map of directed edges gives each face
// its neighbours, so the visible faces are grown as one connected patch from a seed face.
#include "core/primgeom/hull_3d.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace affordance::core::primgeom {
namespace {

using V3 = Eigen::Vector3d;

struct Face {
  int v[3];
  V3 normal;  // unit, outwards
  double offset = 0;
  bool alive = true;
};

std::uint64_t Key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

class Hull {
 public:
  Hull(const std::vector<V3>& p, double eps) : p_(p), eps_(eps) {}

  // Adds face (a, b, c), flipped if needed so that `inside` is behind it.
  void AddOriented(int a, int b, int c, const V3& inside) {
    const V3 n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    if (n.dot(inside - p_[a]) > 0) std::swap(b, c);
    Add(a, b, c);
  }

  // False when the point is inside (or on) the hull or its visible patch is not a disc.
  bool Insert(int q) {
    const V3& x = p_[q];
    int seed = -1;
    for (std::size_t f = 0; f < faces_.size() && seed < 0; ++f) {
      if (faces_[f].alive && Height(faces_[f], x) > eps_) seed = static_cast<int>(f);
    }
    if (seed < 0) return false;
    visible_.assign(1, seed);
    marked_.assign(faces_.size(), 0);
    marked_[seed] = 1;
    for (std::size_t i = 0; i < visible_.size(); ++i) {
      const Face& face = faces_[visible_[i]];
      for (int e = 0; e < 3; ++e) {
        const int g = edges_.at(Key(face.v[(e + 1) % 3], face.v[e]));  // the neighbour
        if (marked_[g]) continue;
        if (Height(faces_[g], x) > eps_) {
          marked_[g] = 1;
          visible_.push_back(g);
        } else {
          marked_[g] = 2;  // seen, not visible (may be revisited: harmless)
        }
      }
    }
    // Horizon: edges of visible faces whose neighbour is not visible; a disc has one loop, in
    // which every vertex starts exactly one edge.
    horizon_.clear();
    for (int f : visible_) {
      const Face& face = faces_[f];
      for (int e = 0; e < 3; ++e) {
        const int a = face.v[e], b = face.v[(e + 1) % 3];
        if (marked_[edges_.at(Key(b, a))] != 1) horizon_.emplace_back(a, b);
      }
    }
    next_.clear();
    for (const auto& [a, b] : horizon_) {
      if (!next_.emplace(a, b).second) return false;
    }
    int steps = 0;
    for (int v = horizon_.front().first;;) {
      v = next_.at(v);
      ++steps;
      if (v == horizon_.front().first) break;
      if (steps > static_cast<int>(horizon_.size())) return false;
    }
    if (steps != static_cast<int>(horizon_.size())) return false;
    for (int f : visible_) {
      Face& face = faces_[f];
      face.alive = false;
      for (int e = 0; e < 3; ++e) edges_.erase(Key(face.v[e], face.v[(e + 1) % 3]));
    }
    for (const auto& [a, b] : horizon_) Add(a, b, q);
    return true;
  }

  Hull3DMeasures Measures() const {
    Hull3DMeasures m;
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      const V3 &a = p_[f.v[0]], &b = p_[f.v[1]], &c = p_[f.v[2]];
      m.area += 0.5 * (b - a).cross(c - a).norm();
      m.volume += a.dot(b.cross(c)) / 6.0;  // signed: exact for a closed mesh from any origin
    }
    m.volume = std::abs(m.volume);
    m.ok = true;
    return m;
  }

 private:
  static double Height(const Face& f, const V3& x) { return f.normal.dot(x) - f.offset; }

  void Add(int a, int b, int c) {
    Face f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    const V3 n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    const double norm = n.norm();
    f.normal = norm > 0 ? V3(n / norm) : V3::Zero();
    f.offset = f.normal.dot(p_[a]);
    const int id = static_cast<int>(faces_.size());
    faces_.push_back(f);
    edges_[Key(a, b)] = id;
    edges_[Key(b, c)] = id;
    edges_[Key(c, a)] = id;
  }

  const std::vector<V3>& p_;
  const double eps_;
  std::vector<Face> faces_;
  std::unordered_map<std::uint64_t, int> edges_;  // directed edge -> the face it belongs to
  std::vector<int> visible_;
  std::vector<char> marked_;
  std::vector<std::pair<int, int>> horizon_;
  std::unordered_map<int, int> next_;
};

}  // namespace

Hull3DMeasures ConvexHull3DMeasures(const std::vector<V3>& input) {
  if (input.size() < 4) return {};
  V3 centroid = V3::Zero();
  for (const V3& x : input) centroid += x;
  centroid /= static_cast<double>(input.size());
  std::vector<V3> p(input.size());
  double extent = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = input[i] - centroid;
    extent = std::max(extent, p[i].cwiseAbs().maxCoeff());
  }
  if (!(extent > 0) || !std::isfinite(extent)) return {};
  const double eps = 1e-10 * extent;
  // Initial tetrahedron: the point farthest from the centroid, the one farthest from it, the
  // one farthest from their line, the one farthest from their plane.
  auto farthest = [&](auto&& distance) {
    int best = 0;
    double best_distance = -1;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double d = distance(p[i]);
      if (d > best_distance) best_distance = d, best = static_cast<int>(i);
    }
    return std::make_pair(best, best_distance);
  };
  const int i0 = farthest([](const V3& x) { return x.squaredNorm(); }).first;
  const auto [i1, d1] = farthest([&](const V3& x) { return (x - p[i0]).squaredNorm(); });
  if (!(std::sqrt(d1) > eps)) return {};
  const V3 line = (p[i1] - p[i0]).normalized();
  const auto [i2, d2] = farthest([&](const V3& x) { return (x - p[i0]).cross(line).norm(); });
  if (!(d2 > eps)) return {};
  const V3 plane = (p[i1] - p[i0]).cross(p[i2] - p[i0]).normalized();
  const auto [i3, d3] = farthest([&](const V3& x) { return std::abs((x - p[i0]).dot(plane)); });
  if (!(d3 > eps)) return {};

  Hull hull(p, eps);
  const V3 inside = 0.25 * (p[i0] + p[i1] + p[i2] + p[i3]);
  hull.AddOriented(i0, i1, i2, inside);
  hull.AddOriented(i0, i1, i3, inside);
  hull.AddOriented(i0, i2, i3, inside);
  hull.AddOriented(i1, i2, i3, inside);
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return p[a].squaredNorm() > p[b].squaredNorm(); });
  for (int q : order) {
    if (q != i0 && q != i1 && q != i2 && q != i3) hull.Insert(q);
  }
  return hull.Measures();
}

}  // namespace affordance::core::primgeom
