#include "core/scene/rim_merge.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace affordance::core::scene_internal {
namespace {

constexpr std::size_t kHeightSamples = 3000;  // points per segment whose heights are read
constexpr std::size_t kSamples = 300;         // of those, tested against the rim circle

struct Part {
  float top = -INFINITY;
  std::vector<Eigen::Vector2f> band;  // top band, on the support
  std::vector<Eigen::Vector2f> all;   // a sample of every point, on the support
};

struct Circle {
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();
  float radius = 0, rms = INFINITY;
};

// Kasa's fit: x^2 + y^2 + D x + E y + F = 0 in the least-squares sense.
Circle FitCircle(const std::vector<Eigen::Vector2f>& p) {
  Circle c;
  if (p.size() < 6) return c;
  Eigen::Vector2f mean = Eigen::Vector2f::Zero();
  for (const auto& q : p) mean += q;
  mean /= static_cast<float>(p.size());
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& q : p) {
    const Eigen::Vector2d d = (q - mean).cast<double>();
    const Eigen::Vector3d row(d.x(), d.y(), 1.0);
    ata += row * row.transpose();
    atb -= row * d.squaredNorm();
  }
  const Eigen::Vector3d s = ata.ldlt().solve(atb);
  const Eigen::Vector2d centre(-s.x() / 2, -s.y() / 2);
  const double r2 = centre.squaredNorm() - s.z();
  if (!(r2 > 0) || !s.allFinite()) return c;
  c.centre = mean + centre.cast<float>();
  c.radius = static_cast<float>(std::sqrt(r2));
  double sum = 0;
  for (const auto& q : p) {
    const double e = (q - c.centre).norm() - c.radius;
    sum += e * e;
  }
  c.rms = static_cast<float>(std::sqrt(sum / static_cast<double>(p.size())));
  return c;
}

}  // namespace

std::vector<std::uint32_t> RimGroups(const Points& points,
                                     const std::vector<std::vector<std::uint32_t>>& segments,
                                     const SupportPlane& support, const RimMergeOptions& o) {
  const std::size_t n = segments.size();
  std::vector<std::uint32_t> group(n);
  std::iota(group.begin(), group.end(), 0u);
  // Support coordinates: u, v across the plane.
  const Eigen::Vector3f normal = support.normal;
  const Eigen::Vector3f u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Part> parts(n);
  for (std::size_t s = 0; s < n; ++s) {
    const auto& seg = segments[s];
    if (seg.size() < 30) continue;
    // Heights of a sample (a stride through the segment) give its top and its top band.
    const std::size_t stride = std::max<std::size_t>(seg.size() / kHeightSamples, 1);
    std::vector<float> h;
    std::vector<Eigen::Vector2f> across;
    for (std::size_t j = 0; j < seg.size(); j += stride) {
      const Point& p = points[seg[j]];
      h.push_back(support.SignedHeight(p));
      across.emplace_back(u.dot(p), v.dot(p));
    }
    std::vector<float> sorted = h;
    const std::size_t k = (sorted.size() * 98) / 100;
    std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
    Part& part = parts[s];
    part.top = sorted[k];
    for (std::size_t j = 0; j < h.size(); ++j) {
      if (h[j] >= part.top - o.band_m) part.band.push_back(across[j]);
    }
    const std::size_t every = std::max<std::size_t>(across.size() / kSamples, 1);
    for (std::size_t j = 0; j < across.size(); j += every) part.all.push_back(across[j]);
  }
  auto root = [&](std::uint32_t s) {
    while (group[s] != s) s = group[s];
    return s;
  };
  const float min_coverage_bins = o.min_coverage_deg / 10.0f;
  for (std::size_t a = 0; a < n; ++a) {
    if (parts[a].band.empty()) continue;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (parts[b].band.empty() || std::abs(parts[a].top - parts[b].top) > o.top_tolerance_m)
        continue;
      const std::uint32_t ra = root(static_cast<std::uint32_t>(a));
      const std::uint32_t rb = root(static_cast<std::uint32_t>(b));
      if (ra == rb) continue;
      std::vector<Eigen::Vector2f> band;
      for (const std::size_t s : {a, b}) {
        const auto& x = parts[s].band;
        const std::size_t stride = std::max<std::size_t>(x.size() / kSamples, 1);
        for (std::size_t j = 0; j < x.size(); j += stride) band.push_back(x[j]);
      }
      const Circle c = FitCircle(band);
      if (!(c.radius >= o.min_radius_m && c.radius <= o.max_radius_m &&
            c.rms <= o.max_residual * c.radius))
        continue;
      std::vector<bool> bins(36, false);
      for (const auto& q : band) {
        const float angle = std::atan2(q.y() - c.centre.y(), q.x() - c.centre.x());
        bins[std::min(35, static_cast<int>((angle + static_cast<float>(M_PI)) /
                                           (2 * static_cast<float>(M_PI)) * 36))] = true;
      }
      if (static_cast<float>(std::count(bins.begin(), bins.end(), true)) < min_coverage_bins)
        continue;
      const auto under = [&](const Part& part) {
        std::size_t inside = 0;
        for (const auto& q : part.all) inside += (q - c.centre).norm() <= c.radius + o.margin_m;
        return static_cast<float>(inside) >= o.fraction * static_cast<float>(part.all.size());
      };
      if (!under(parts[a]) || !under(parts[b])) continue;
      const bool a_larger = segments[ra].size() >= segments[rb].size();
      group[a_larger ? rb : ra] = a_larger ? ra : rb;
    }
  }
  for (std::size_t s = 0; s < n; ++s) group[s] = root(static_cast<std::uint32_t>(s));
  return group;
}

}  // namespace affordance::core::scene_internal
