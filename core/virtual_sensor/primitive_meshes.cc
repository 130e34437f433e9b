#include "core/virtual_sensor/primitive_meshes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

namespace affordance::core {

TriangleMesh MakeBox(const Eigen::Vector3f& size) {
  TriangleMesh mesh;
  const Eigen::Vector3f h(size.x() / 2, size.y() / 2, size.z());
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : 0);
  // Two triangles per face, counter-clockwise seen from outside.
  mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return mesh;
}

TriangleMesh MakeCylinder(float diameter, float height, int segments) {
  segments = std::max(segments, 3);
  TriangleMesh mesh;
  const float r = diameter / 2;
  for (int i = 0; i < segments; ++i) {
    const float a = 2 * static_cast<float>(M_PI) * i / segments;
    mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), 0.f);
    mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), height);
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.f, 0.f, 0.f);
  mesh.vertices.emplace_back(0.f, 0.f, height);
  const int top = bottom + 1;
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    mesh.triangles.emplace_back(b0, b1, t1);
    mesh.triangles.emplace_back(b0, t1, t0);
    mesh.triangles.emplace_back(bottom, b1, b0);
    mesh.triangles.emplace_back(top, t0, t1);
  }
  return mesh;
}

TriangleMesh MakeLathe(const std::vector<Eigen::Vector2f>& profile, int segments) {
  segments = std::max(segments, 3);
  TriangleMesh mesh;
  // First vertex of each profile point: one on the axis, a ring of `segments` off it.
  std::vector<int> first(profile.size());
  for (std::size_t k = 0; k < profile.size(); ++k) {
    first[k] = static_cast<int>(mesh.vertices.size());
    const float r = profile[k].x(), z = profile[k].y();
    if (r == 0) {
      mesh.vertices.emplace_back(0.f, 0.f, z);
      continue;
    }
    for (int j = 0; j < segments; ++j) {
      const float a = 2 * static_cast<float>(M_PI) * j / segments;
      mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  auto at = [&](std::size_t k, int j) {
    return profile[k].x() == 0 ? first[k] : first[k] + j % segments;
  };
  for (std::size_t k = 0; k + 1 < profile.size(); ++k)
    for (int j = 0; j < segments; ++j) {
      const int a0 = at(k, j), a1 = at(k, j + 1), b0 = at(k + 1, j), b1 = at(k + 1, j + 1);
      if (b0 != b1) mesh.triangles.emplace_back(a0, b1, b0);
      if (a0 != a1) mesh.triangles.emplace_back(a0, a1, b1);
    }
  return mesh;
}

TriangleMesh MakePot(float diameter, float height, float wall, int segments) {
  const float r = diameter / 2;
  return MakeLathe({{0, 0}, {r, 0}, {r, height}, {r - wall, height}, {r - wall, wall}, {0, wall}},
                   segments);
}

TriangleMesh MakeBowl(float diameter, float height, float wall, int segments) {
  constexpr int kArcSteps = 12;
  const float r = diameter / 2, foot = 0.4f * r;
  const float quarter = static_cast<float>(M_PI) / 2;
  std::vector<Eigen::Vector2f> profile{{0, 0}};
  for (int i = 0; i <= kArcSteps; ++i) {  // outside, foot to rim
    const float t = quarter * i / kArcSteps;
    profile.emplace_back(foot + (r - foot) * std::sin(t), height * (1 - std::cos(t)));
  }
  for (int i = kArcSteps; i > 0; --i) {  // inside, rim down to the axis
    const float t = quarter * i / kArcSteps;
    profile.emplace_back((r - wall) * std::sin(t), wall + (height - wall) * (1 - std::cos(t)));
  }
  profile.emplace_back(0, wall);
  return MakeLathe(profile, segments);
}

namespace {

// Appends `part` moved by `offset` to `mesh`.
void Append(const TriangleMesh& part, const Eigen::Vector3f& offset, TriangleMesh* mesh) {
  const int base = static_cast<int>(mesh->vertices.size());
  for (const Eigen::Vector3f& v : part.vertices) mesh->vertices.push_back(v + offset);
  for (const Eigen::Vector3i& t : part.triangles)
    mesh->triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

}  // namespace

TriangleMesh MakeMug(float diameter, float height, float wall, float reach, int segments) {
  TriangleMesh mug = MakePot(diameter, height, wall, segments);
  const float r = diameter / 2, bar = 2.5f * wall;
  const float low = 0.2f * height, high = 0.8f * height;
  Append(MakeBox({bar, bar, high - low}), {r + reach - bar / 2, 0, low}, &mug);
  for (const float z : {low, high - bar})  // the arms, from inside the wall to the bar
    Append(MakeBox({reach + wall, bar, bar}), {r + (reach - wall) / 2, 0, z}, &mug);
  return mug;
}

TriangleMesh MakeSphere(float diameter, int segments) {
  const int along = std::max(segments / 2, 2);
  const float r = diameter / 2;
  std::vector<Eigen::Vector2f> profile;
  for (int i = 0; i <= along; ++i) {  // bottom pole to top pole, outside up
    const float t = static_cast<float>(M_PI) * i / along;
    profile.emplace_back(i == 0 || i == along ? 0.f : r * std::sin(t), r * (1 - std::cos(t)));
  }
  return MakeLathe(profile, segments);
}

TriangleMesh MakeRectangle(float size_x, float size_y) {
  TriangleMesh mesh;
  const float hx = size_x / 2, hy = size_y / 2;
  mesh.vertices = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

TriangleMesh Subdivide(const TriangleMesh& mesh, int levels) {
  TriangleMesh current = mesh;
  for (int level = 0; level < levels; ++level) {
    TriangleMesh next;
    next.vertices = current.vertices;
    std::map<std::pair<int, int>, int> midpoint;  // shared by the two triangles of an edge
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.emplace(key, static_cast<int>(next.vertices.size()));
      if (inserted) next.vertices.push_back(0.5f * (current.vertices[a] + current.vertices[b]));
      return it->second;
    };
    for (const Eigen::Vector3i& t : current.triangles) {
      const int ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
      next.triangles.emplace_back(t[0], ab, ca);
      next.triangles.emplace_back(ab, t[1], bc);
      next.triangles.emplace_back(ca, bc, t[2]);
      next.triangles.emplace_back(ab, bc, ca);
    }
    current = std::move(next);
  }
  return current;
}

}  // namespace affordance::core
