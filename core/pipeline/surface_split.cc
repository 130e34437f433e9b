#include "core/pipeline/surface_split.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/scene/depth_edges.h"

namespace affordance::core {
namespace {

using scene_internal::DepthEdges;

// Per pixel, the unit normal from the valid pixels `r` to either side (one-sided at a missing
// neighbour); zero where no pair of differences exists.
std::vector<Eigen::Vector3f> PixelNormals(const Cloud& patch, int r) {
  const int w = static_cast<int>(patch.width), h = static_cast<int>(patch.height);
  const auto valid = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && patch.points[y * w + x].allFinite();
  };
  const auto at = [&](int x, int y) -> const Point& { return patch.points[y * w + x]; };
  // The difference across pixel (x, y) along (dx, dy), or zero if neither side is valid.
  const auto across = [&](int x, int y, int dx, int dy) -> Eigen::Vector3f {
    const bool lo = valid(x - r * dx, y - r * dy), hi = valid(x + r * dx, y + r * dy);
    if (lo && hi) return at(x + r * dx, y + r * dy) - at(x - r * dx, y - r * dy);
    if (hi) return at(x + r * dx, y + r * dy) - at(x, y);
    if (lo) return at(x, y) - at(x - r * dx, y - r * dy);
    return Eigen::Vector3f::Zero();
  };
  std::vector<Eigen::Vector3f> normals(patch.points.size(), Eigen::Vector3f::Zero());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!valid(x, y)) continue;
      const Eigen::Vector3f n = across(x, y, 1, 0).cross(across(x, y, 0, 1));
      if (n.squaredNorm() > 0) normals[y * w + x] = n.normalized();
    }
  return normals;
}

}  // namespace

Status SurfaceSplitConfig::Validate() const {
  const auto fail = [](const char* key, const char* why) {
    return InvalidArgument(std::string("isolation.surfaces.") + key + ": " + why);
  };
  if (normal_window_px < 1) return fail("normal_window_px", "must be >= 1");
  if (!(max_normal_angle_deg > 0 && max_normal_angle_deg <= 180))
    return fail("max_normal_angle_deg", "must lie in (0, 180]");
  if (!(jump_sigmas > 0)) return fail("jump_sigmas", "must be positive");
  if (!(axial_sigma_at_1m_m > 0)) return fail("axial_sigma_at_1m_m", "must be positive");
  if (border_px < 0) return fail("border_px", "must be >= 0");
  if (!(box_margin_m >= 0 && box_margin_m <= 1)) return fail("box_margin_m", "must lie in [0, 1]");
  return {};
}

StatusOr<SurfaceSplit> SplitSurfaces(const Cloud& patch, const SurfaceSplitConfig& config) {
  AFF_RETURN_IF_ERROR(config.Validate());
  const std::size_t w = patch.width, h = patch.height, n = w * h;
  if (!patch.organized() || patch.points.size() != n)
    return InvalidArgument("surface split: the crop is not an organized image patch");
  SurfaceSplit result;
  // Every valid pixel is its own node of the depth-edge graph.
  std::vector<std::uint32_t> node(n, DepthEdges::kNoVoxel);
  for (std::size_t p = 0; p < n; ++p)
    if (patch.points[p].allFinite()) node[p] = static_cast<std::uint32_t>(result.valid_pixels++);
  if (result.valid_pixels == 0) return InvalidArgument("surface split: no valid pixel");
  scene_internal::DepthEdgeOptions edge_options;
  edge_options.sigmas = config.jump_sigmas;
  edge_options.axial_sigma_at_1m_m = config.axial_sigma_at_1m_m;
  const DepthEdges edges(patch, node, result.valid_pixels, edge_options);
  const std::vector<Eigen::Vector3f> normals = PixelNormals(patch, config.normal_window_px);
  const float min_cos = std::cos(config.max_normal_angle_deg * static_cast<float>(M_PI) / 180.f);
  const auto linked = [&](std::size_t p, std::size_t q) {
    if (node[q] == DepthEdges::kNoVoxel || edges.Separated(node[p], node[q])) return false;
    const Eigen::Vector3f &a = normals[p], &b = normals[q];
    // A pixel without a normal joins by depth alone.
    return a.isZero() || b.isZero() || std::abs(a.dot(b)) >= min_cos;
  };

  const auto neighbours = [&](std::size_t p) {
    const std::size_t x = p % w, y = p / w;
    return std::array<std::size_t, 4>{x > 0 ? p - 1 : p, x + 1 < w ? p + 1 : p, y > 0 ? p - w : p,
                                      y + 1 < h ? p + w : p};
  };
  // A flat pixel agrees with every neighbour on its surface side (no depth edge between): only
  // flat pixels grow a surface, so a crease or a flying pixel joins a surface but carries it no
  // further (as PCL's region growing stops at high curvature).
  std::vector<bool> flat(n, false);
  for (std::size_t p = 0; p < n; ++p) {
    if (node[p] == DepthEdges::kNoVoxel || normals[p].isZero()) continue;
    flat[p] = true;
    for (const std::size_t q : neighbours(p))
      if (q != p && node[q] != DepthEdges::kNoVoxel && !edges.Separated(node[p], node[q]) &&
          !(std::abs(normals[p].dot(normals[q])) >= min_cos))
        flat[p] = false;
  }

  // Flood fill from flat pixels: the surface of every pixel it reaches; the rest join none.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> surface(n, kNone);
  std::vector<bool> at_border;
  std::vector<std::size_t> stack;
  const auto at_patch_edge = [&](std::size_t p) {
    const std::size_t x = p % w, y = p / w, b = static_cast<std::size_t>(config.border_px);
    return x <= b || y <= b || x + b + 1 >= w || y + b + 1 >= h;
  };
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!flat[seed] || surface[seed] != kNone) continue;
    const auto id = static_cast<std::uint32_t>(at_border.size());
    at_border.push_back(at_patch_edge(seed));
    surface[seed] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      for (const std::size_t q : neighbours(p)) {
        if (q == p || surface[q] != kNone || !linked(p, q)) continue;
        surface[q] = id;
        if (at_patch_edge(q)) at_border[id] = true;
        if (flat[q]) stack.push_back(q);
      }
    }
  }
  result.surfaces = static_cast<int>(at_border.size());

  // The centre surface: the one with the most pixels in the middle third of the patch (a
  // handle or a fragment under the very centre does not stand for the object).
  std::vector<std::size_t> central(at_border.size() + 1, 0);  // the last: no surface
  for (std::size_t y = h / 3; y < h - h / 3; ++y)
    for (std::size_t x = w / 3; x < w - w / 3; ++x)
      if (surface[y * w + x] != kNone) ++central[surface[y * w + x]];
  const auto centre_surface =
      static_cast<std::size_t>(std::max_element(central.begin(), central.end()) - central.begin());
  at_border.push_back(false);
  std::vector<bool> keep(at_border.size(), false);
  for (std::size_t s = 0; s + 1 < keep.size(); ++s) keep[s] = !at_border[s];
  if (central[centre_surface] > 0) keep[centre_surface] = true;
  result.dropped_surfaces = static_cast<int>(std::count(keep.begin(), keep.end() - 1, false));
  // The crop box prior: the detector's box, the valid pixels' camera-axes bounds shrunk by
  // box_margin_m in x and y (no bound where the margin is off).
  Eigen::Array2f box_lo = Eigen::Array2f::Constant(-std::numeric_limits<float>::infinity());
  Eigen::Array2f box_hi = -box_lo;
  if (config.box_margin_m > 0) {
    box_lo = -box_lo, box_hi = -box_hi;
    for (const Point& p : patch.points)
      if (p.allFinite()) {
        box_lo = box_lo.min(p.head<2>().array());
        box_hi = box_hi.max(p.head<2>().array());
      }
    box_lo += config.box_margin_m;
    box_hi -= config.box_margin_m;
  }
  const auto in_box = [&](const Point& p) {
    return (p.head<2>().array() >= box_lo).all() && (p.head<2>().array() <= box_hi).all();
  };
  for (std::size_t p = 0; p < n; ++p)
    if (surface[p] != kNone && keep[surface[p]] && in_box(patch.points[p]))
      result.points.push_back(patch.points[p]);
  if (result.points.size() < config.min_object_points) {
    result.points.clear();
    for (std::size_t p = 0; p < n; ++p)
      if (node[p] != DepthEdges::kNoVoxel) result.points.push_back(patch.points[p]);
    result.fell_back = true;
  }
  return result;
}

}  // namespace affordance::core
