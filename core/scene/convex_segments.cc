#include "core/scene/convex_segments.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "core/geometry/neighbourhood_pca.h"
#include "core/search/kdtree.h"
#include "core/search/radius_neighbours.h"
#include "core/util/parallel_for.h"

namespace affordance::core::scene_internal {
namespace {

// The per-voxel neighbour searches and normals run on both cores of the 2-core machines the
// daemon serves (as the scene's objects do, engine/engine_classify.cc); every result is the same
// whatever the number of threads.
constexpr int kThreads = 2;
constexpr std::size_t kMinPointsPerThread = 2048;  // fewer: a thread costs more than it saves

// Compressed adjacency lists: the neighbours of i are nbr[off[i] .. off[i+1]).
struct Adjacency {
  std::vector<std::uint32_t> off, nbr;
  auto begin(std::uint32_t i) const { return nbr.begin() + off[i]; }
  auto end(std::uint32_t i) const { return nbr.begin() + off[i + 1]; }
};

// The rows are built in blocks handed out to both cores (linkable is called concurrently), then
// joined in order: the same lists whatever the number of threads.
Adjacency BuildAdjacency(const NeighbourLists& near, const LinkPredicate& linkable) {
  const std::size_t n = near.offsets.size() - 1;
  const std::size_t blocks = std::clamp<std::size_t>(n / kMinPointsPerThread, 1, 8);
  std::vector<Adjacency> parts(blocks);
  ParallelFor(blocks, kThreads, [&](std::size_t block) {
    Adjacency& part = parts[block];
    part.off.push_back(0);
    for (auto i = static_cast<std::uint32_t>(n * block / blocks); i < n * (block + 1) / blocks;
         ++i) {
      for (const int* it = near.begin(i); it != near.end(i); ++it) {
        const auto k = static_cast<std::uint32_t>(*it);
        if (k != i && (!linkable || linkable(i, k))) part.nbr.push_back(k);
      }
      part.off.push_back(static_cast<std::uint32_t>(part.nbr.size()));
    }
  });
  Adjacency adj = std::move(parts[0]);
  for (std::size_t block = 1; block < blocks; ++block) {
    const auto base = static_cast<std::uint32_t>(adj.nbr.size());
    adj.nbr.insert(adj.nbr.end(), parts[block].nbr.begin(), parts[block].nbr.end());
    for (std::size_t i = 1; i < parts[block].off.size(); ++i)
      adj.off.push_back(base + parts[block].off[i]);
  }
  return adj;
}

struct SurfaceFrame {
  std::vector<Eigen::Vector3f> normal;  // unit, towards the viewpoint; zero if undefined
  std::vector<float> curvature;         // lambda_min / trace; 1 if undefined
};

SurfaceFrame EstimateNormals(const NeighbourLists& near, const Points& points,
                             const Eigen::Vector3f& viewpoint) {
  SurfaceFrame f;
  f.normal.assign(points.size(), Eigen::Vector3f::Zero());
  f.curvature.assign(points.size(), 1.0f);
  const std::size_t n = points.size();
  const std::size_t blocks = n < kMinPointsPerThread ? 1 : kThreads;
  ParallelFor(blocks, kThreads, [&](std::size_t block) {
    std::vector<int> found;
    for (std::size_t i = n * block / blocks; i < n * (block + 1) / blocks; ++i) {
      found.assign(near.begin(i), near.end(i));
      if (found.size() < 3) continue;
      const NeighbourhoodPca pca = AnalyseNeighbourhood(points, found, points[i]);
      if (!pca.has_normal()) continue;
      Eigen::Vector3f normal = pca.normal;
      if (normal.dot(viewpoint - points[i]) < 0) normal = -normal;
      f.normal[i] = normal;
      f.curvature[i] = static_cast<float>(pca.surface_variation());
    }
  });
  return f;
}

// Smooth patches by region growing (see the header); returns the patch of every point.
std::vector<std::uint32_t> GrowPatches(const Adjacency& adj, const SurfaceFrame& f,
                                       const ConvexSegmentOptions& o, std::uint32_t* patches) {
  const std::size_t n = f.normal.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return f.curvature[a] < f.curvature[b];
  });
  constexpr std::uint32_t kNone = 0xffffffffu;
  const float min_cos = std::cos(o.smooth_angle_deg * static_cast<float>(M_PI) / 180.0f);
  std::vector<std::uint32_t> patch(n, kNone);
  std::vector<std::uint32_t> queue;
  std::uint32_t next = 0;
  for (std::uint32_t seed : order) {
    if (patch[seed] != kNone) continue;
    patch[seed] = next;
    queue.assign(1, seed);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t a = queue[head];
      for (auto it = adj.begin(a); it != adj.end(a); ++it) {
        const std::uint32_t b = *it;
        if (patch[b] != kNone || f.normal[a].dot(f.normal[b]) < min_cos) continue;
        patch[b] = next;
        if (f.curvature[b] < o.curvature_threshold) queue.push_back(b);
      }
    }
    ++next;
  }
  *patches = next;
  return patch;
}

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t Find(std::uint32_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void Union(std::uint32_t a, std::uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

struct Strip {
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();  // mean, when colours are given
};

// The points of `patch` within `hops` adjacency steps of the seeds, summarised.
Strip MeasureStrip(const std::vector<std::uint32_t>& seeds, std::uint32_t patch_id,
                   const std::vector<std::uint32_t>& patch, const Adjacency& adj,
                   const Points& points, const std::vector<Eigen::Vector3f>& colours,
                   const SurfaceFrame& f, int hops, std::vector<std::uint32_t>* stamp,
                   std::uint32_t stamp_value) {
  std::vector<std::uint32_t> frontier, members;
  for (std::uint32_t s : seeds) {
    if ((*stamp)[s] == stamp_value) continue;
    (*stamp)[s] = stamp_value;
    frontier.push_back(s);
  }
  members = frontier;
  for (int h = 0; h < hops && !frontier.empty(); ++h) {
    std::vector<std::uint32_t> next;
    for (std::uint32_t a : frontier) {
      for (auto it = adj.begin(a); it != adj.end(a); ++it) {
        const std::uint32_t b = *it;
        if (patch[b] != patch_id || (*stamp)[b] == stamp_value) continue;
        (*stamp)[b] = stamp_value;
        next.push_back(b);
      }
    }
    members.insert(members.end(), next.begin(), next.end());
    frontier.swap(next);
  }
  Strip s;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::uint32_t m : members) {
    sum += points[m].cast<double>();
    s.normal += f.normal[m];
    if (!colours.empty()) s.colour += colours[m];
  }
  s.colour /= static_cast<float>(std::max<std::size_t>(members.size(), 1));
  s.centroid = (sum / static_cast<double>(std::max<std::size_t>(members.size(), 1))).cast<float>();
  if (s.normal.norm() > 0) s.normal.normalize();
  return s;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> ConvexSegments(const Points& points,
                                                       const Eigen::Vector3f& viewpoint,
                                                       const ConvexSegmentOptions& o,
                                                       const std::vector<Eigen::Vector3f>& colours,
                                                       const LinkPredicate& linkable) {
  std::vector<std::vector<std::uint32_t>> groups;
  if (points.empty()) return groups;
  const std::size_t n = points.size();
  const std::vector<NeighbourLists> near =
      AllRadiusNeighbours(KdTree(points), {o.neighbour_radius_m, o.normal_radius_m}, kThreads);
  const Adjacency adj = BuildAdjacency(near[0], linkable);
  const SurfaceFrame frame = EstimateNormals(near[1], points, viewpoint);
  std::uint32_t patches = 0;
  const std::vector<std::uint32_t> patch = GrowPatches(adj, frame, o, &patches);

  // Boundary points of every pair of adjacent patches (a < b): first[k] in a, second in b.
  struct Junction {
    std::vector<std::uint32_t> in_a, in_b;
  };
  std::unordered_map<std::uint64_t, Junction> junctions;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (auto it = adj.begin(i); it != adj.end(i); ++it) {
      const std::uint32_t j = *it;
      const std::uint32_t pi = patch[i], pj = patch[j];
      if (pi >= pj) continue;  // each unordered pair once, from the lower patch's side
      Junction& junction = junctions[(std::uint64_t{pi} << 32) | pj];
      junction.in_a.push_back(i);
      junction.in_b.push_back(j);
    }
  }

  UnionFind components(patches);
  const float concave_cos = std::cos(o.concave_angle_deg * static_cast<float>(M_PI) / 180.0f);
  const float crease_cos =
      o.colour_cut_convex_deg > 0
          ? std::cos(o.colour_cut_convex_deg * static_cast<float>(M_PI) / 180.0f)
          : -2.0f;  // off: no junction is a crease
  // Every junction's two strips, measured on both cores (each chunk with its own stamps; a
  // strip depends on nothing but its junction), then judged one by one in the map's order.
  std::vector<const std::pair<const std::uint64_t, Junction>*> in_order;
  in_order.reserve(junctions.size());
  for (const auto& entry : junctions) in_order.push_back(&entry);
  std::vector<std::pair<Strip, Strip>> strips(in_order.size());
  const std::size_t strip_chunks = n < kMinPointsPerThread ? 1 : 8;  // handed out as threads free
  ParallelFor(strip_chunks, kThreads, [&](std::size_t chunk) {
    std::vector<std::uint32_t> stamp(n, 0);
    std::uint32_t stamp_value = 0;
    for (std::size_t k = chunk; k < in_order.size(); k += strip_chunks) {
      const auto& [key, junction] = *in_order[k];
      strips[k].first =
          MeasureStrip(junction.in_a, static_cast<std::uint32_t>(key >> 32), patch, adj, points,
                       colours, frame, o.strip_hops, &stamp, ++stamp_value);
      strips[k].second =
          MeasureStrip(junction.in_b, static_cast<std::uint32_t>(key & 0xffffffffu), patch, adj,
                       points, colours, frame, o.strip_hops, &stamp, ++stamp_value);
    }
  });
  std::vector<std::pair<std::uint32_t, std::uint32_t>> creases, apart;  // patch pairs
  for (std::size_t k = 0; k < in_order.size(); ++k) {
    const std::uint64_t key = in_order[k]->first;
    const auto pa = static_cast<std::uint32_t>(key >> 32);
    const auto pb = static_cast<std::uint32_t>(key & 0xffffffffu);
    const Strip& a = strips[k].first;
    const Strip& b = strips[k].second;
    const float cos_between = a.normal.dot(b.normal);
    const bool smooth = cos_between >= concave_cos;
    const bool convex = (a.normal - b.normal).dot(a.centroid - b.centroid) >= 0;
    const bool colour_edge = !colours.empty() && o.junction_colour_distance > 0 &&
                             (a.colour - b.colour).norm() > o.junction_colour_distance;
    if (colour_edge && convex && cos_between < crease_cos) {
      creases.push_back({pa, pb});
    } else if ((colour_edge && smooth) || !(smooth || convex)) {
      apart.push_back({pa, pb});  // a colour edge within one surface, or a concave edge
    } else if (!colour_edge) {
      components.Union(pa, pb);
    }
  }
  // A colour crease joins its two sides unless their components also meet at a colour edge
  // within one surface (two faces side by side) or at a concave edge (one body against another):
  // then the crease is where two bodies meet (a box's top beside another box's front), not one
  // body's printed faces.
  for (const auto& [pa, pb] : creases) {
    const std::uint32_t ra = components.Find(pa), rb = components.Find(pb);
    if (ra == rb) continue;
    const bool kept_apart = std::any_of(apart.begin(), apart.end(), [&](const auto& cut) {
      const std::uint32_t x = components.Find(cut.first), y = components.Find(cut.second);
      return (x == ra && y == rb) || (x == rb && y == ra);
    });
    if (!kept_apart) components.Union(pa, pb);
  }

  // Components and their sizes, then absorb the small ones into their best-linked neighbour.
  std::vector<std::uint32_t> size(patches, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++size[components.Find(patch[i])];
  std::vector<std::uint32_t> small;
  for (std::uint32_t p = 0; p < patches; ++p) {
    if (components.Find(p) == p && size[p] > 0 &&
        size[p] < static_cast<std::uint32_t>(o.min_segment_voxels)) {
      small.push_back(p);
    }
  }
  std::sort(small.begin(), small.end(),
            [&](std::uint32_t a, std::uint32_t b) { return size[a] < size[b]; });
  std::vector<std::vector<std::uint32_t>> members_of(patches);
  for (std::uint32_t i = 0; i < n; ++i) members_of[components.Find(patch[i])].push_back(i);
  const bool colour_absorb =
      o.absorb_by_colour && !colours.empty() && o.junction_colour_distance > 0;
  for (std::uint32_t c : small) {
    struct Link {
      std::uint32_t count = 0;
      Eigen::Vector3f colour = Eigen::Vector3f::Zero();  // sum over the linked points
    };
    std::unordered_map<std::uint32_t, Link> links;
    Eigen::Vector3f own = Eigen::Vector3f::Zero();
    for (std::uint32_t i : members_of[c]) {
      if (colour_absorb) own += colours[i];
      for (auto it = adj.begin(i); it != adj.end(i); ++it) {
        const std::uint32_t other = components.Find(patch[*it]);
        if (other == components.Find(c)) continue;
        Link& link = links[other];
        ++link.count;
        if (colour_absorb) link.colour += colours[*it];
      }
    }
    own /= static_cast<float>(std::max<std::size_t>(members_of[c].size(), 1));
    std::uint32_t best = c, best_links = 0;
    for (const auto& [other, link] : links) {
      if (colour_absorb &&
          (link.colour / static_cast<float>(link.count) - own).norm() > o.junction_colour_distance)
        continue;  // across a colour edge: the piece is not part of that neighbour
      if (link.count > best_links || (link.count == best_links && other < best)) {
        best = other;
        best_links = link.count;
      }
    }
    if (best_links > 0) components.Union(c, best);
  }

  std::unordered_map<std::uint32_t, std::size_t> slot;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t root = components.Find(patch[i]);
    auto [it, inserted] = slot.emplace(root, groups.size());
    if (inserted) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return groups;
}

}  // namespace affordance::core::scene_internal
