// Incremental convex hull with conflict lists (Quickhull order): a tetrahedron of extreme
// points, every further point assigned to one face it sees (the others are inside and dropped),
// then repeatedly the farthest point of a face's outside set replaces the faces it sees by a fan
// over their horizon, and the outside points of the removed faces move to the new faces (or are
// dropped: a point above a removed face and outside the new hull is above a new face). Faces
// keep their vertices counter-clockwise seen from outside and store the face across each edge,
// so the visible faces are grown as one connected patch from the face the point was taken from.
#include "core/primgeom/hull_3d.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace affordance::core::primgeom {
namespace {

using V3 = Eigen::Vector3d;

struct Face {
  int v[3];
  int neighbour[3];  // the face across the edge (v[e], v[e + 1])
  V3 normal;         // unit, outwards
  double offset = 0;
  int outside = -1;   // first point of the outside set (chained by Hull::next_outside_), -1: none
  int farthest = -1;  // the outside point of greatest height
  double farthest_height = 0;
  int visited = -1;      // the insertion that last tested this face against its point
  bool visible = false;  // valid when visited is the current insertion
  bool alive = true;
};

// A directed edge of the visible patch whose other face (outer) stays.
struct HorizonEdge {
  int from, to, outer;
};

class Hull {
 public:
  Hull(const std::vector<V3>& p, double eps)
      : p_(p), eps_(eps), next_outside_(p.size(), -1), horizon_at_(p.size(), -1) {}

  // The tetrahedron (a, b, c, d), its faces oriented outwards and linked to each other.
  void InitTetrahedron(int a, int b, int c, int d) {
    const V3 inside = 0.25 * (p_[a] + p_[b] + p_[c] + p_[d]);
    AddOriented(a, b, c, inside);
    AddOriented(a, b, d, inside);
    AddOriented(a, c, d, inside);
    AddOriented(b, c, d, inside);
    for (Face& f : faces_) {
      for (int e = 0; e < 3; ++e) {
        const int from = f.v[e], to = f.v[(e + 1) % 3];
        for (int g = 0; g < 4; ++g) {
          if (EdgeSlot(faces_[g], to, from) >= 0) f.neighbour[e] = g;
        }
      }
    }
  }

  // Puts point q in the outside set of the first face it sees; false when it sees none.
  bool Assign(int q, int first_face, int end_face) {
    const V3& x = p_[q];
    for (int f = first_face; f < end_face; ++f) {
      Face& face = faces_[f];
      const double height = Height(face, x);
      if (height > eps_) {
        next_outside_[q] = face.outside;
        face.outside = q;
        if (face.farthest < 0 || height > face.farthest_height) {
          face.farthest = q, face.farthest_height = height;
        }
        return true;
      }
    }
    return false;
  }

  // Inserts outside points until no face has any. New faces are appended, so one pass in face
  // order meets every face that ever holds outside points.
  void Build() {
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      while (faces_[f].alive && faces_[f].outside >= 0) {
        const int q = faces_[f].farthest;
        if (!Insert(q, static_cast<int>(f))) DropOutside(static_cast<int>(f), q);
      }
    }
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

  // The e with f.v[e] == from and f.v[e + 1] == to, -1 if f has no such edge.
  static int EdgeSlot(const Face& f, int from, int to) {
    for (int e = 0; e < 3; ++e) {
      if (f.v[e] == from && f.v[(e + 1) % 3] == to) return e;
    }
    return -1;
  }

  // Adds face (a, b, c), flipped if needed so that `inside` is behind it; neighbours unset.
  void AddOriented(int a, int b, int c, const V3& inside) {
    const V3 n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    if (n.dot(inside - p_[a]) > 0) std::swap(b, c);
    Add(a, b, c);
  }

  int Add(int a, int b, int c) {
    Face f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    f.neighbour[0] = f.neighbour[1] = f.neighbour[2] = -1;
    const V3 n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    const double norm = n.norm();
    f.normal = norm > 0 ? V3(n / norm) : V3::Zero();
    f.offset = f.normal.dot(p_[a]);
    faces_.push_back(f);
    return static_cast<int>(faces_.size()) - 1;
  }

  // Point q, which sees face seed, replaces the faces it sees. False (hull unchanged) when its
  // visible patch is not a disc.
  bool Insert(int q, int seed) {
    const V3& x = p_[q];
    ++insertion_;
    visible_.assign(1, seed);
    faces_[seed].visited = insertion_, faces_[seed].visible = true;
    for (std::size_t i = 0; i < visible_.size(); ++i) {
      for (int e = 0; e < 3; ++e) {
        Face& g = faces_[faces_[visible_[i]].neighbour[e]];
        if (g.visited == insertion_) continue;
        g.visited = insertion_;
        g.visible = Height(g, x) > eps_;
        if (g.visible) visible_.push_back(faces_[visible_[i]].neighbour[e]);
      }
    }
    // Horizon: edges of visible faces whose neighbour is not visible; a disc has one loop, in
    // which every vertex starts exactly one edge.
    horizon_.clear();
    for (int f : visible_) {
      const Face& face = faces_[f];
      for (int e = 0; e < 3; ++e) {
        const Face& g = faces_[face.neighbour[e]];
        if (!(g.visited == insertion_ && g.visible)) {
          horizon_.push_back({face.v[e], face.v[(e + 1) % 3], face.neighbour[e]});
        }
      }
    }
    const bool disc = OrderHorizonLoop();
    for (const HorizonEdge& edge : horizon_) horizon_at_[edge.from] = -1;
    if (!disc) return false;

    const int first_new = static_cast<int>(faces_.size());
    const int count = static_cast<int>(loop_.size());
    for (int k = 0; k < count; ++k) {
      const HorizonEdge& edge = horizon_[loop_[k]];
      const int id = Add(edge.from, edge.to, q);
      Face& face = faces_[id];
      face.neighbour[0] = edge.outer;
      face.neighbour[1] = first_new + (k + 1) % count;          // across (to, q)
      face.neighbour[2] = first_new + (k + count - 1) % count;  // across (q, from)
      Face& outer = faces_[edge.outer];
      outer.neighbour[EdgeSlot(outer, edge.to, edge.from)] = id;
    }
    const int end_new = first_new + count;
    for (int f : visible_) {
      Face& face = faces_[f];
      face.alive = false;
      for (int r = face.outside; r >= 0;) {
        const int next = next_outside_[r];
        if (r != q) Assign(r, first_new, end_new);
        r = next;
      }
      face.outside = face.farthest = -1;
    }
    return true;
  }

  // Fills loop_ with the horizon edges in loop order; false unless they form one simple loop.
  bool OrderHorizonLoop() {
    for (std::size_t i = 0; i < horizon_.size(); ++i) {
      int& at = horizon_at_[horizon_[i].from];
      if (at >= 0) return false;  // a vertex starting two edges: entries set so far are reset
      at = static_cast<int>(i);
    }
    loop_.clear();
    for (int i = 0;;) {
      loop_.push_back(i);
      i = horizon_at_[horizon_[i].to];
      if (i == 0) break;
      if (i < 0 || loop_.size() >= horizon_.size()) return false;
    }
    return loop_.size() == horizon_.size();
  }

  // Removes q from the outside set of face f and recomputes its farthest point.
  void DropOutside(int f, int q) {
    Face& face = faces_[f];
    int* link = &face.outside;
    while (*link != q) link = &next_outside_[*link];
    *link = next_outside_[q];
    face.farthest = -1;
    for (int r = face.outside; r >= 0; r = next_outside_[r]) {
      const double height = Height(face, p_[r]);
      if (face.farthest < 0 || height > face.farthest_height) {
        face.farthest = r, face.farthest_height = height;
      }
    }
  }

  const std::vector<V3>& p_;
  const double eps_;
  std::vector<Face> faces_;        // dead faces stay, so face ids are stable
  std::vector<int> next_outside_;  // per point: the next point of the same outside set
  std::vector<int> horizon_at_;    // per vertex: the horizon edge starting there, -1: none
  int insertion_ = 0;
  std::vector<int> visible_;
  std::vector<HorizonEdge> horizon_;
  std::vector<int> loop_;  // indices into horizon_, in loop order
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
  hull.InitTetrahedron(i0, i1, i2, i3);
  for (int q = 0; q < static_cast<int>(p.size()); ++q) {
    if (q != i0 && q != i1 && q != i2 && q != i3) hull.Assign(q, 0, 4);
  }
  hull.Build();
  return hull.Measures();
}

}  // namespace affordance::core::primgeom
