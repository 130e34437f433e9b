#include "core/eval/sensor_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/search/kdtree.h"

namespace affordance::core {

float MedianSpacing(const Points& points) {
  if (points.size() < 2) return 0.f;
  const KdTree tree(points);
  std::vector<float> nearest;
  nearest.reserve(points.size());
  std::vector<int> indices;
  std::vector<float> d2;
  for (const Point& p : points) {
    tree.KNearest(p, 2, &indices, &d2);
    if (d2.size() == 2) nearest.push_back(std::sqrt(d2[1]));
  }
  if (nearest.empty()) return 0.f;
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

Points VisibleFrom(const Points& points, const Point& viewpoint, float splat_pixels,
                   float depth_tolerance_m, float max_slope) {
  Points visible;
  if (points.empty()) return visible;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Point& p : points) sum += p.cast<double>();
  const Eigen::Vector3f axis =
      ((sum / double(points.size())).cast<float>() - viewpoint).normalized();
  const Eigen::Vector3f u = axis.unitOrthogonal(), w = axis.cross(u);
  // Image coordinates (pinhole, unit focal length) and range of every point in front.
  std::vector<float> a(points.size()), b(points.size()), range(points.size());
  std::vector<float> ranges;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f d = points[i] - viewpoint;
    const float z = d.dot(axis);
    range[i] = z > 1e-6f ? d.norm() : -1.f;
    if (range[i] < 0) continue;
    a[i] = d.dot(u) / z;
    b[i] = d.dot(w) / z;
    ranges.push_back(range[i]);
  }
  if (ranges.empty()) return visible;
  std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
  const float spacing = std::max(MedianSpacing(points), 1e-5f);
  const float pixel = splat_pixels * spacing / ranges[ranges.size() / 2];
  float a_lo = std::numeric_limits<float>::infinity(), b_lo = a_lo, a_hi = -a_lo, b_hi = -a_lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (range[i] < 0) continue;
    a_lo = std::min(a_lo, a[i]), a_hi = std::max(a_hi, a[i]);
    b_lo = std::min(b_lo, b[i]), b_hi = std::max(b_hi, b[i]);
  }
  const int cols = std::min(4096, static_cast<int>((a_hi - a_lo) / pixel) + 1);
  const int rows = std::min(4096, static_cast<int>((b_hi - b_lo) / pixel) + 1);
  const auto cell = [&](std::size_t i) {
    const int c = std::clamp(static_cast<int>((a[i] - a_lo) / pixel), 0, cols - 1);
    const int r = std::clamp(static_cast<int>((b[i] - b_lo) / pixel), 0, rows - 1);
    return std::make_pair(c, r);
  };
  // Points grouped by pixel.
  std::vector<std::uint32_t> first(static_cast<std::size_t>(cols) * rows + 1, 0), order;
  std::vector<std::size_t> pixel_of(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (range[i] < 0) continue;
    const auto [c, r] = cell(i);
    pixel_of[i] = static_cast<std::size_t>(r) * cols + c;
    ++first[pixel_of[i] + 1];
  }
  for (std::size_t k = 1; k < first.size(); ++k) first[k] += first[k - 1];
  order.resize(first.back());
  std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (range[i] >= 0) order[fill[pixel_of[i]]++] = static_cast<std::uint32_t>(i);
  // Hidden: a point within a pixel's angle that is nearer by more than the tolerance plus what a
  // surface inclined up to max_slope would rise over their angular distance.
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (range[i] < 0) continue;
    const auto [c, r] = cell(i);
    bool hidden = false;
    for (int dr = -1; dr <= 1 && !hidden; ++dr)
      for (int dc = -1; dc <= 1 && !hidden; ++dc) {
        const int rr = r + dr, cc = c + dc;
        if (rr < 0 || rr >= rows || cc < 0 || cc >= cols) continue;
        const std::size_t k = static_cast<std::size_t>(rr) * cols + cc;
        for (std::uint32_t o = first[k]; o < first[k + 1] && !hidden; ++o) {
          const std::uint32_t j = order[o];
          const float angle = std::hypot(a[j] - a[i], b[j] - b[i]);
          hidden = angle <= pixel &&
                   range[j] < range[i] - depth_tolerance_m - max_slope * angle * range[i];
        }
      }
    if (!hidden) visible.push_back(points[i]);
  }
  return visible;
}

float QuantisedRange(float range_m, const KinectNoiseModel& m) {
  if (!(range_m > 0)) return range_m;
  const float fb = m.focal_px * m.baseline_m;
  const float disparity = std::round(fb / range_m * float(m.subpixel)) / float(m.subpixel);
  return disparity > 0 ? fb / disparity : range_m;
}

Points AddKinectNoise(const Points& points, const Point& viewpoint, const KinectNoiseModel& m,
                      std::uint32_t seed) {
  Points out;
  if (points.empty()) return out;
  const KdTree tree(points);
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  std::uniform_real_distribution<float> uniform(0.f, 1.f);
  const float to_rad = static_cast<float>(M_PI) / 180.f;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f ray = points[i] - viewpoint;
    const float range = ray.norm();
    if (!(range > 0)) continue;
    const Eigen::Vector3f n = tree.Normal(static_cast<int>(i));
    if (n.squaredNorm() > 0) {
      const float incidence = std::acos(std::min(1.f, std::abs(n.dot(ray) / range)));
      const float drop = (incidence - m.min_drop_deg * to_rad) /
                         std::max((m.max_drop_deg - m.min_drop_deg) * to_rad, 1e-6f);
      if (uniform(rng) < drop) continue;
    }
    const float sigma = m.sigma_a + m.sigma_b * (range - m.sigma_c) * (range - m.sigma_c);
    const float reported = QuantisedRange(range + sigma * normal(rng), m);
    out.push_back(viewpoint + ray * (reported / range));
  }
  return out;
}

Points Resample(const Points& points, float factor, std::uint32_t seed) {
  Points out;
  if (factor < 1.f) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution keep(std::max(0.f, factor));
    for (const Point& p : points)
      if (keep(rng)) out.push_back(p);
    return out;
  }
  out = points;
  if (factor <= 1.f || points.size() < 2) return out;
  const KdTree tree(points);
  std::vector<int> indices;
  std::vector<float> d2;
  for (const Point& p : points) {
    tree.KNearest(p, 2, &indices, &d2);
    if (indices.size() == 2) out.push_back(0.5f * (p + points[indices[1]]));
  }
  return out;
}

}  // namespace affordance::core
