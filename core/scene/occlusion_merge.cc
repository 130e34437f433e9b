#include "core/scene/occlusion_merge.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "core/scene/scene_threads.h"

namespace affordance::core::scene_internal {
namespace {

constexpr std::int32_t kNoSegment = -1;

// Whether the surface of segment label[at(end)] before `end` and of label[at(start)] from
// `start` on both run along the chord between them (see max_bend_deg in the header). True when
// off, or when either run is shorter than bend_pixels.
template <typename At>
bool RunsOn(const Cloud& cloud, const std::vector<std::int32_t>& label, const At& at,
            std::size_t end, std::size_t start, std::size_t count, const OcclusionMergeOptions& o) {
  if (o.max_bend_deg <= 0) return true;
  const auto n = static_cast<std::size_t>(o.bend_pixels);
  if (end < n || start + n >= count) return true;
  const std::size_t before = at(end - n), after = at(start + n);
  if (label[before] != label[at(end)] || label[after] != label[at(start)] ||
      !cloud.points[before].allFinite() || !cloud.points[after].allFinite())
    return true;
  const Eigen::Vector3f chord = (cloud.points[at(start)] - cloud.points[at(end)]).normalized();
  const Eigen::Vector3f into = (cloud.points[at(end)] - cloud.points[before]).normalized();
  const Eigen::Vector3f out = (cloud.points[after] - cloud.points[at(start)]).normalized();
  const float min_cos = std::cos(o.max_bend_deg * static_cast<float>(M_PI) / 180.0f);
  return into.dot(chord) >= min_cos && out.dot(chord) >= min_cos;
}

// Walks one scan line (pixel i = first + k * stride, k < count) and adds its votes.
void ScanLine(const Cloud& cloud, const std::vector<std::int32_t>& label, std::size_t first,
              std::size_t stride, std::size_t count, const OcclusionMergeOptions& o,
              std::map<std::pair<std::int32_t, std::int32_t>, int>* line_votes) {
  auto at = [&](std::size_t k) { return first + k * stride; };
  for (std::size_t k = 0; k + 1 < count; ++k) {
    const std::int32_t a = label[at(k)];
    if (a == kNoSegment || label[at(k + 1)] == a) continue;  // not the end of a run of A
    const Point& end = cloud.points[at(k)];
    int nearer = 0, invalid = 0, gap = 0;
    std::size_t gap_begin = k + 1;
    for (std::size_t m = gap_begin; m < count && gap <= o.max_gap_pixels; ++m, ++gap) {
      const Point& q = cloud.points[at(m)];
      if (!q.allFinite()) {
        ++invalid;
        continue;
      }
      if (q.z() < end.z() - o.occluder_margin_m) {
        ++nearer;
        continue;
      }
      const std::int32_t b = label[at(m)];
      // The occluder must be something else than A and B themselves (a segment's own nearer
      // part, e.g. the front edge of a box, is no occluder of it).
      bool self_occluded = false;
      for (std::size_t g = gap_begin; g < m && !self_occluded; ++g) {
        self_occluded = label[at(g)] == b;
      }
      if (b != kNoSegment && b != a && nearer > 0 && !self_occluded &&
          static_cast<float>(invalid) <= o.max_invalid_fraction * static_cast<float>(gap)) {
        const Eigen::Vector3f d = q - end;
        const float lateral = Eigen::Vector2f(d.x(), d.y()).norm();
        if (std::abs(d.z()) <= o.depth_step_m + o.depth_slope * lateral &&
            RunsOn(cloud, label, at, k, m, count, o)) {
          (*line_votes)[{std::min(a, b), std::max(a, b)}] = 1;
        }
      }
      break;
    }
  }
}

std::uint32_t Find(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

}  // namespace

std::vector<std::uint32_t> OcclusionGroups(const Cloud& cloud,
                                           const std::vector<std::vector<std::uint32_t>>& segments,
                                           const OcclusionMergeOptions& o,
                                           const LinkPredicate& kept_apart) {
  std::vector<std::uint32_t> parent(segments.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const std::size_t w = cloud.width, h = cloud.height;
  if (!cloud.organized() || cloud.points.size() != w * h || segments.size() < 2) return parent;
  std::vector<std::int32_t> label(cloud.points.size(), kNoSegment);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (std::uint32_t i : segments[s]) {
      if (i < label.size()) label[i] = static_cast<std::int32_t>(s);
    }
  }
  // The rows on one thread, the columns on the other; the votes are counts, summed after.
  using Votes = std::map<std::pair<std::int32_t, std::int32_t>, int>;
  Votes votes, column_votes;
  ParallelFor(2, kSceneThreads, [&](std::size_t columns) {
    Votes& into = columns == 0 ? votes : column_votes;
    Votes line_votes;
    for (std::size_t k = 0; k < (columns == 0 ? h : w); ++k) {
      line_votes.clear();
      if (columns == 0) {
        ScanLine(cloud, label, k * w, 1, w, o, &line_votes);
      } else {
        ScanLine(cloud, label, k, w, h, o, &line_votes);
      }
      for (const auto& [pair, one] : line_votes) into[pair] += one;
    }
  });
  for (const auto& [pair, count] : column_votes) votes[pair] += count;
  for (const auto& [pair, count] : votes) {
    if (count < o.min_votes || (kept_apart && kept_apart(static_cast<std::uint32_t>(pair.first),
                                                         static_cast<std::uint32_t>(pair.second))))
      continue;
    const std::uint32_t a = Find(parent, static_cast<std::uint32_t>(pair.first));
    const std::uint32_t b = Find(parent, static_cast<std::uint32_t>(pair.second));
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  for (std::uint32_t s = 0; s < parent.size(); ++s) parent[s] = Find(parent, s);
  return parent;
}

}  // namespace affordance::core::scene_internal
