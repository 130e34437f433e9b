// Point-to-point ICP (Section 4.2.1) with the closed-form rigid fit of Umeyama/Arun per
// iteration, and a multi-start wrapper that picks the start by a cheap coarse run.
#include "core/registration/icp.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace affordance::core {
namespace {

// Relative change of the correspondence MSE below which ICP has converged (as PCL's default
// DefaultConvergenceCriteria::mse_threshold_relative_).
constexpr double kRelativeMseEpsilon = 1e-5;
// Coarse runs of AlignIcpRobust: points and iterations per start candidate.
constexpr int kCoarsePoints = 150;
constexpr int kCoarseIterations = 12;
// Starts refined fully: those whose coarse error is within this factor of the best, at most
// kMaxFullRuns.
constexpr float kRunnerUpRatio = 2.0f;
constexpr int kMaxFullRuns = 3;

// Every k-th point so that at most max_points remain, deterministic; max_points <= 0 keeps all.
Points Subsample(const Points& points, int max_points) {
  if (max_points <= 0 || points.size() <= static_cast<std::size_t>(max_points)) return points;
  Points out(static_cast<std::size_t>(max_points));
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = points[(i * n) / out.size()];
  return out;
}

Eigen::Vector3d Centroid(const Points& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Point& p : points) sum += p.cast<double>();
  return sum / static_cast<double>(std::max<std::size_t>(points.size(), 1));
}

// Sums for the closed-form fit over one iteration's correspondences (source s, target t).
struct PairSums {
  Eigen::Vector3d sum_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_t = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_st = Eigen::Matrix3d::Zero();  // sum of s t^T
  double sum_squared = 0;
  int count = 0;
};

// Least-squares rigid motion mapping the sources onto the targets (Arun/Umeyama: H = U S V^T,
// R = V diag(1, 1, det(V U^T)) U^T, t = c_t - R c_s).
Eigen::Matrix4f RigidFit(const PairSums& sums) {
  const double n = sums.count;
  const Eigen::Vector3d cs = sums.sum_s / n, ct = sums.sum_t / n;
  const Eigen::Matrix3d h = sums.sum_st - n * cs * ct.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  out.topLeftCorner<3, 3>() = r.cast<float>();
  out.topRightCorner<3, 1>() = (ct - r * cs).cast<float>();
  return out;
}

// Convergence on the size of one update, as PCL: squared translation <= epsilon and
// cos(rotation angle) >= 1 - epsilon.
bool SmallUpdate(const Eigen::Matrix4f& delta, float epsilon) {
  const float cos_angle = 0.5f * (delta.topLeftCorner<3, 3>().trace() - 1.f);
  return delta.topRightCorner<3, 1>().squaredNorm() <= epsilon && cos_angle >= 1.f - epsilon;
}

struct RunResult {
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  int iterations = 0;
  bool converged = false;
};

// The ICP iterations over `source` (already subsampled). Each point remembers its last
// neighbour: the distance to it under the new pose bounds the next search, which prunes most
// of the tree once the motion has become small.
RunResult RunIcp(const KdTree& target, const Points& source, const IcpConfig& config,
                 int max_iterations, const Eigen::Matrix4f& initial) {
  RunResult run;
  run.T = initial;
  const Points& target_points = target.points();
  const float max_distance = config.max_correspondence_distance_m;
  std::vector<int> last_neighbour(source.size(), -1);
  double previous_mse = -1;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Eigen::Matrix3f r = run.T.topLeftCorner<3, 3>();
    const Eigen::Vector3f t = run.T.topRightCorner<3, 1>();
    PairSums sums;
    for (std::size_t i = 0; i < source.size(); ++i) {
      const Point moved = r * source[i] + t;
      float bound = max_distance;
      const int last = last_neighbour[i];
      if (last >= 0) {
        const float d = (target_points[last] - moved).norm();
        if (d < bound) bound = d * (1.f + 1e-5f) + 1e-9f;
      }
      float squared = 0;
      int nearest = target.Nearest(moved, &squared, bound);
      if (nearest < 0 && bound < max_distance) {  // rounding: keep the last neighbour
        nearest = last;
        squared = (target_points[last] - moved).squaredNorm();
      }
      last_neighbour[i] = nearest;
      if (nearest < 0) continue;
      const Eigen::Vector3d s = moved.cast<double>(), p = target_points[nearest].cast<double>();
      sums.sum_s += s;
      sums.sum_t += p;
      sums.sum_st += s * p.transpose();
      sums.sum_squared += squared;
      ++sums.count;
    }
    if (sums.count < 3) break;  // too few pairs for a rigid fit: keep the pose, not converged
    const Eigen::Matrix4f delta = RigidFit(sums);
    run.T = delta * run.T;
    run.iterations = iteration + 1;
    const double mse = sums.sum_squared / sums.count;
    const bool mse_settled =
        previous_mse >= 0 && std::abs(mse - previous_mse) <= kRelativeMseEpsilon * previous_mse;
    previous_mse = mse;
    if (SmallUpdate(delta, config.transformation_epsilon) || mse_settled) {
      run.converged = true;
      break;
    }
  }
  return run;
}

// Mean squared NN distance over all points (unlimited range, as PCL's getFitnessScore) and the
// fraction within inlier_distance.
void Score(const KdTree& target, const Points& source, const Eigen::Matrix4f& T,
           float inlier_distance, float* mse, float* inlier_fraction) {
  const Eigen::Matrix3f r = T.topLeftCorner<3, 3>();
  const Eigen::Vector3f t = T.topRightCorner<3, 1>();
  const float inlier_squared = inlier_distance * inlier_distance;
  double sum = 0;
  std::size_t inliers = 0;
  for (const Point& p : source) {
    float squared = 0;
    target.Nearest(r * p + t, &squared);
    sum += squared;
    if (squared <= inlier_squared) ++inliers;
  }
  const double n = static_cast<double>(std::max<std::size_t>(source.size(), 1));
  *mse = static_cast<float>(sum / n);
  if (inlier_fraction) *inlier_fraction = static_cast<float>(inliers / n);
}

// Principal axes (columns, major first) of the points about their centroid, as a rotation.
Eigen::Matrix3d PrincipalAxes(const Points& points, const Eigen::Vector3d& centroid) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Point& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - centroid;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Matrix3d axes = solver.eigenvectors().rowwise().reverse();  // eigenvalues ascending
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  return axes;
}

Eigen::Matrix4f Pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& source_centroid,
                     const Eigen::Vector3d& target_centroid) {
  Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
  pose.topLeftCorner<3, 3>() = r.cast<float>();
  pose.topRightCorner<3, 1>() = (target_centroid - r * source_centroid).cast<float>();
  return pose;
}

// Start poses: centroids aligned; then source principal axes onto target principal axes with
// the four sign flips that keep det = +1.
std::vector<Eigen::Matrix4f> StartCandidates(const KdTree& target, const Points& source,
                                             bool principal_axes) {
  const Eigen::Vector3d cs = Centroid(source), ct = Centroid(target.points());
  std::vector<Eigen::Matrix4f> starts{Pose(Eigen::Matrix3d::Identity(), cs, ct)};
  if (!principal_axes) return starts;
  const Eigen::Matrix3d es = PrincipalAxes(source, cs), et = PrincipalAxes(target.points(), ct);
  const std::array<Eigen::Vector3d, 4> flips{Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, -1, -1),
                                             Eigen::Vector3d(-1, 1, -1),
                                             Eigen::Vector3d(-1, -1, 1)};
  for (const auto& flip : flips)
    starts.push_back(Pose(et * flip.asDiagonal() * es.transpose(), cs, ct));
  return starts;
}

}  // namespace

IcpResult AlignIcp(const KdTree& target, const Points& source, const IcpConfig& config,
                   const Eigen::Matrix4f& initial) {
  IcpResult result;
  result.T_target_source = initial;
  if (target.size() == 0 || source.empty()) return result;
  const Points subsampled = Subsample(source, config.max_source_points);
  const RunResult run = RunIcp(target, subsampled, config, config.max_iterations, initial);
  result.T_target_source = run.T;
  result.iterations = run.iterations;
  result.converged = run.converged;
  Score(target, source, run.T, config.inlier_distance_m, &result.mean_squared_error_m2,
        &result.inlier_fraction);
  return result;
}

IcpResult AlignIcpRobust(const KdTree& target, const Points& source, const IcpConfig& config) {
  if (target.size() == 0 || source.empty()) return AlignIcp(target, source, config);
  const Points coarse = Subsample(source, kCoarsePoints);
  std::vector<Eigen::Matrix4f> starts = StartCandidates(
      target, Subsample(source, config.max_source_points), config.principal_axes_start);
  if (config.principal_axes_start) starts.push_back(Eigen::Matrix4f::Identity());  // as given
  if (starts.size() == 1) return AlignIcp(target, source, config, starts.front());
  // Coarse run per start, ranked by the coarse subsample's error.
  std::vector<std::pair<float, Eigen::Matrix4f>> ranked;
  for (const Eigen::Matrix4f& start : starts) {
    const RunResult run =
        RunIcp(target, coarse, config, std::min(kCoarseIterations, config.max_iterations), start);
    float mse = 0;
    Score(target, coarse, run.T, config.inlier_distance_m, &mse, nullptr);
    ranked.emplace_back(mse, run.T);
  }
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // Full ICP from the best start, and from the next ones while the coarse run cannot tell them
  // apart (coarse error within kRunnerUpRatio of the best, at most kMaxFullRuns); the lowest
  // final error wins.
  IcpResult best = AlignIcp(target, source, config, ranked[0].second);
  for (std::size_t i = 1; i < ranked.size() && static_cast<int>(i) < kMaxFullRuns; ++i) {
    if (ranked[i].first > kRunnerUpRatio * ranked[0].first) break;
    IcpResult other = AlignIcp(target, source, config, ranked[i].second);
    if (other.mean_squared_error_m2 < best.mean_squared_error_m2) best = other;
  }
  return best;
}

}  // namespace affordance::core
