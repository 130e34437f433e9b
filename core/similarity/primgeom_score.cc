#include "core/similarity/primgeom_score.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

double Ratio(double x, double y) {
  // smaller / larger in (0, 1]; two zeros are equal.
  x = std::abs(x);
  y = std::abs(y);
  const double hi = std::max(x, y);
  if (!(hi > 0)) return 1.0;
  return std::max(std::min(x, y), 1e-9) / hi;
}

Points Shifted(const Points& points, const Point& offset) {
  Points out(points);
  for (Point& p : out) p += offset;
  return out;
}

int CountUnmatched(const KdTree& tree, const Points& points, const Eigen::Matrix4f& T,
                   float max_distance) {
  int unmatched = 0;
  float d2 = 0;
  for (const Point& p : points) {
    const Point q = T.block<3, 3>(0, 0) * p + T.block<3, 1>(0, 3);
    if (tree.Nearest(q, &d2, max_distance) < 0) ++unmatched;
  }
  return unmatched;
}

}  // namespace

double PrimGeomCountScore(const std::vector<Primitive>& a, const std::vector<Primitive>& b) {
  const double n = static_cast<double>(a.size()), m = static_cast<double>(b.size());
  return (std::min(n, m) + 1.0) / (std::max(n, m) + 1.0);
}

double PrimGeomTypesScore(const std::vector<Primitive>& a, const std::vector<Primitive>& b) {
  int count_a[4] = {0, 0, 0, 0}, count_b[4] = {0, 0, 0, 0};
  for (const Primitive& p : a) ++count_a[static_cast<int>(p.type)];
  for (const Primitive& p : b) ++count_b[static_cast<int>(p.type)];
  int equal = 0;
  for (int t = 0; t < 4; ++t) equal += std::min(count_a[t], count_b[t]);
  const double n = static_cast<double>(std::max(a.size(), b.size()));
  return (equal + 1.0) / (n + 1.0);
}

double TypeFactor(PrimitiveType a, PrimitiveType b) {
  // The study's table: plane-sphere and cylinder-cone 0.5, other unlike pairs 0.25.
  static constexpr double kFactor[4][4] = {{1.0, 0.5, 0.25, 0.25},
                                           {0.5, 1.0, 0.25, 0.25},
                                           {0.25, 0.25, 1.0, 0.5},
                                           {0.25, 0.25, 0.5, 1.0}};
  return kFactor[static_cast<int>(a)][static_cast<int>(b)];
}

double ClusterPairScore(const Primitive& a, const Primitive& b, const IcpConfig& icp,
                        float match_distance_m) {
  if (a.type == b.type) {
    switch (a.type) {
      case PrimitiveType::kPlane:
        return Ratio(a.area_m2, b.area_m2);  // eq. 4.1
      case PrimitiveType::kSphere:
        return Ratio(a.radius(), b.radius());  // eq. 4.2
      case PrimitiveType::kCylinder:
        return Ratio(a.radius(), b.radius());  // eq. 4.3
      case PrimitiveType::kCone:
        return Ratio(a.volume_m3, b.volume_m3);  // eq. 4.4
    }
  }
  // eq. 4.5: spatial difference after centroid alignment and ICP.
  if (a.points.empty() || b.points.empty()) return TypeFactor(a.type, b.type) * 1e-3;
  const KdTree tree_b(b.points);
  const Points a_centred = Shifted(a.points, b.centroid - a.centroid);
  const IcpResult fit = AlignIcp(tree_b, a_centred, icp);
  const int unmatched_a = CountUnmatched(tree_b, a_centred, fit.T_target_source, match_distance_m);
  const KdTree tree_a(a_centred);
  const Eigen::Matrix4f T_a_b = fit.T_target_source.inverse();
  const int unmatched_b = CountUnmatched(tree_a, b.points, T_a_b, match_distance_m);
  const double max_diff = static_cast<double>(a.points.size() + b.points.size());
  const double score_diff = std::max(1e-3, 1.0 - (unmatched_a + unmatched_b) / max_diff);
  return TypeFactor(a.type, b.type) * score_diff;
}

double PairingScore(const std::vector<std::vector<double>>& s, bool optimal) {
  const std::size_t n = s.size();
  const std::size_t m = n ? s[0].size() : 0;
  const std::size_t larger = std::max(n, m);
  if (larger == 0) return 1.0;
  if (n == 0 || m == 0) return 0.1 / (1.0 + larger);
  double best_sum = 0;
  if (optimal && std::min(n, m) <= 12 && std::max(n, m) <= 24) {
    // eq. 4.6 exactly: assignment by DP over subsets of the smaller side.
    const bool rows_small = n <= m;
    const std::size_t small = rows_small ? n : m, big = rows_small ? m : n;
    auto at = [&](std::size_t i_small, std::size_t j_big) {
      return rows_small ? s[i_small][j_big] : s[j_big][i_small];
    };
    // dp[mask] = best sum using the first k big-side items, mask = used small-side items.
    std::vector<double> dp(std::size_t(1) << small, -1.0);
    dp[0] = 0;
    for (std::size_t j = 0; j < big; ++j) {
      std::vector<double> next = dp;
      for (std::size_t mask = 0; mask < dp.size(); ++mask) {
        if (dp[mask] < 0) continue;
        for (std::size_t i = 0; i < small; ++i) {
          if (mask & (std::size_t(1) << i)) continue;
          const std::size_t to = mask | (std::size_t(1) << i);
          next[to] = std::max(next[to], dp[mask] + at(i, j));
        }
      }
      dp.swap(next);
    }
    for (double v : dp) best_sum = std::max(best_sum, v);
  } else {
    // eq. 4.7: greedily take the largest remaining pair score, discard its row and column.
    std::vector<bool> row_used(n, false), col_used(m, false);
    for (std::size_t step = 0; step < std::min(n, m); ++step) {
      double best = -1;
      std::size_t bi = 0, bj = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (row_used[i]) continue;
        for (std::size_t j = 0; j < m; ++j)
          if (!col_used[j] && s[i][j] > best) best = s[i][j], bi = i, bj = j;
      }
      row_used[bi] = col_used[bj] = true;
      best_sum += best;
    }
  }
  return std::max(best_sum / static_cast<double>(larger), 1e-6);
}

double PrimGeomHeuristicScore(const std::vector<Primitive>& a, const std::vector<Primitive>& b,
                              const IcpConfig& icp, bool optimal_pairing, float match_distance_m,
                              bool size_weighted) {
  std::vector<std::vector<double>> scores(a.size(), std::vector<double>(b.size(), 0.0));
  auto shares = [](const std::vector<Primitive>& clusters) {
    double total = 0;
    for (const Primitive& p : clusters) total += std::max(1, p.inliers);
    std::vector<double> out;
    for (const Primitive& p : clusters) out.push_back(std::max(1, p.inliers) / total);
    return out;
  };
  const std::vector<double> share_a = shares(a), share_b = shares(b);
  const double larger = static_cast<double>(std::max(a.size(), b.size()));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      scores[i][j] = ClusterPairScore(a[i], b[j], icp, match_distance_m);
      // PairingScore divides by max(n, m): pre-multiplying by it leaves sum(weight * score).
      if (size_weighted) scores[i][j] *= larger * 0.5 * (share_a[i] + share_b[j]);
    }
  return PairingScore(scores, optimal_pairing);
}

}  // namespace affordance::core
