#pragma once
// A triangle mesh as plain arrays (metres, the mesh's own frame, +z up, resting on its lowest
// point): what the virtual sensor renders. File formats are read by the mesh/ adapter.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/status.h"

namespace affordance::core {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise seen from outside
};

struct MeshBounds {
  Eigen::Vector3f min = Eigen::Vector3f::Zero();
  Eigen::Vector3f max = Eigen::Vector3f::Zero();
  Eigen::Vector3f size() const { return max - min; }
  Eigen::Vector3f centre() const { return 0.5f * (min + max); }
};

// What a mesh must satisfy before it is rendered.
struct MeshLimits {
  std::size_t max_vertices = 2'000'000;
  std::size_t max_triangles = 4'000'000;
  // The largest side of the bounding box, metres: below `min_size_m` or above `max_size_m` the
  // units are almost certainly wrong (a model in millimetres is 1000 times too large).
  float min_size_m = 0.01f;
  float max_size_m = 10.0f;
  // Edges shared by more than two triangles: a few are harmless to a renderer; a mesh where they
  // exceed this fraction of all edges is a triangle soup, not a surface.
  float max_non_manifold_edge_fraction = 0.01f;
};

// Bounding box of the vertices (zero for an empty mesh).
MeshBounds Bounds(const TriangleMesh& mesh);

// InvalidArgument for an empty mesh, non-finite vertices, out-of-range indices, an implausible
// size (naming the scale that would fix it) or a triangle soup; ResourceExhausted above the
// vertex or triangle limit.
Status ValidateMesh(const TriangleMesh& mesh, const MeshLimits& limits = {});

// Scales every vertex, then translates so that the mesh is centred in x, y and rests on z = 0.
void NormalizePlacement(TriangleMesh* mesh, float scale);

}  // namespace affordance::core
