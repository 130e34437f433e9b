// ICP of Section 4.2.1 and its multi-start wrapper.
//
// Each iteration pairs every source point with its nearest target point over unlimited range,
// which gives the error the result reports (mean squared NN distance, PCL's getFitnessScore) for
// the current pose: the best pose seen is kept, so a run never ends worse than it started. The
// fit uses the pairs within max_correspondence_distance_m.
//
// A run is coarse to fine. It first aligns a subsample of kRefinePoints source points: the first
// kPlaneSteps updates are point-to-plane (target normals cached in the kd-tree), which slide
// along flat faces and round surfaces where point-to-point creeps, then
// point-to-point to convergence, which minimises the reported error itself. A point-to-point
// polish over every source point, pairing every point whatever its distance, then settles the
// pose the subsample found, for as long as each iteration still gains kPolishEpsilon of the
// error; most iterations thus cost a fraction of a full pass. Of several starts, only the
// subsample stages run for each; the one whose pose has the lowest error over every point is
// polished. Agreeing point-to-point updates are extrapolated (kAgreeingUpdateCosine).
#include "core/registration/icp.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/registration/rigid_fit.h"

namespace affordance::core {
namespace {

using registration::PointToPlaneFit;
using registration::PointToPointFit;
using registration::SmallUpdate;

// Relative change of the error below which a run has converged (PCL's default
// DefaultConvergenceCriteria::mse_threshold_relative_ is 1e-5).
constexpr double kRelativeMseEpsilon = 1e-5;
// Point-to-plane updates at the start of a refined run from a coarse pose. They may raise the
// reported error on the way (the plane metric lets points slide); the best pose seen is kept
// regardless. One such step here and none in the coarse runs that rank the starts gave the lowest
// time at PCL's error over the bench's 40 sampled pairs of learn objects (icp_pair_sample).
constexpr int kPlaneSteps = 1;
// Source points of the subsample stage; the iterations kept for the polish over all of them
// (both stages together stay within IcpConfig::max_iterations), which ends once an iteration
// gains less than kPolishEpsilon of the error.
constexpr int kRefinePoints = 100;
constexpr int kPolishIterations = 20;
constexpr double kPolishEpsilon = 1e-3;
// Coarse runs of AlignIcpRobust: points and iterations per start candidate. A source no larger
// than a subsample (whose refined run is its whole run) gets more: with 3 its starts were ranked
// into another minimum on the bench's 40 sampled pairs of learn objects (icp_pair_sample).
constexpr int kCoarsePoints = 60;
constexpr int kCoarseIterations = 3;
constexpr int kSmallSourceCoarseIterations = 5;
// Starts refined fully: those whose coarse error is within this factor of the best, at most
// kMaxFullRuns. 1.3 (was 1.5) left every error of the bench's 40 sampled pairs of learn objects
// unchanged (icp_pair_sample) and refines fewer runner-ups; 1.2 raised two pairs' errors by 25%.
constexpr float kRunnerUpRatio = 1.3f;
constexpr int kMaxFullRuns = 2;
// Besl & McKay's (1992) accelerated ICP, simplified: when a point-to-point update points the same
// way as the one before (cosine of their twists above this), the step is taken twice; a step
// that then raises the error is undone (back to the best pose) and none is extrapolated for the
// next two updates. Point-to-point creeps along shallow valleys one small step at a time, and
// most of a polish's passes were such steps. Chosen with the polish constants above on the
// bench's 40 sampled pairs of learn objects (icp_pair_sample).
constexpr float kAgreeingUpdateCosine = 0.8f;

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

struct RunResult {
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();       // the best pose evaluated
  double mse = std::numeric_limits<double>::infinity();  // its unlimited-range error
  std::size_t inliers = 0;                               // its points within inlier distance
  int iterations = 0;
  bool converged = false;
};

// How one run iterates: at most max_iterations updates, the first plane_steps point-to-plane;
// converged once a point-to-point update changes the error by at most relative_epsilon.
struct RunPlan {
  int max_iterations;
  int plane_steps;
  double relative_epsilon = kRelativeMseEpsilon;
  bool accelerate = false;  // extrapolate agreeing point-to-point updates (Besl & McKay 1992)
};

// An update as a 6-vector about the point `centre`: rotation vector scaled by kTwistLength (so
// that a rotation and a translation of the same surface motion weigh alike), then translation.
constexpr float kTwistLength = 0.1f;
Eigen::Matrix<float, 6, 1> Twist(const Eigen::Matrix4f& delta, const Eigen::Vector3f& centre) {
  const Eigen::Matrix3f r = delta.topLeftCorner<3, 3>();
  const Eigen::AngleAxisf angle_axis(r);
  Eigen::Matrix<float, 6, 1> twist;
  twist.head<3>() = angle_axis.axis() * angle_axis.angle() * kTwistLength;
  twist.tail<3>() = r * centre + delta.topRightCorner<3, 1>() - centre;
  return twist;
}

// ICP over `source` from `initial`. Each point remembers its last neighbour: the distance to it
// under the new pose bounds the next search, which prunes most of the tree once the motion has
// become small.
RunResult RunIcp(const KdTree& target, const Points& source, const IcpConfig& config,
                 const RunPlan& plan, const Eigen::Matrix4f& initial) {
  const int max_iterations = plan.max_iterations, plane_steps = plan.plane_steps;
  RunResult run;
  const Points& target_points = target.points();
  const float max_squared =
      config.max_correspondence_distance_m * config.max_correspondence_distance_m;
  const float inlier_squared = config.inlier_distance_m * config.inlier_distance_m;
  const Eigen::Vector3f pivot = Centroid(source).cast<float>();
  std::vector<int> last_neighbour(source.size(), -1);
  Eigen::Matrix4f pose = initial;
  double previous_mse = -1;
  Eigen::Matrix<float, 6, 1> previous_twist = Eigen::Matrix<float, 6, 1>::Zero();
  bool accelerated = false;
  int cooldown = 0;
  for (int iteration = 0; iteration <= max_iterations; ++iteration) {
    const Eigen::Matrix3f r = pose.topLeftCorner<3, 3>();
    const Eigen::Vector3f t = pose.topRightCorner<3, 1>();
    const bool plane_stage = iteration < plane_steps;
    PointToPlaneFit plane_fit(r * pivot + t);
    PointToPointFit point_fit;
    double sum_squared = 0;
    std::size_t inliers = 0;
    for (std::size_t i = 0; i < source.size(); ++i) {
      const Point moved = r * source[i] + t;
      float bound = std::numeric_limits<float>::infinity();
      const int last = last_neighbour[i];
      if (last >= 0) bound = (target_points[last] - moved).norm() * (1.f + 1e-5f) + 1e-9f;
      float squared = 0;
      int nearest = target.Nearest(moved, &squared, bound);
      if (nearest < 0) {  // rounding at the bound: keep the last neighbour
        nearest = last;
        squared = (target_points[last] - moved).squaredNorm();
      }
      last_neighbour[i] = nearest;
      sum_squared += squared;
      if (squared <= inlier_squared) ++inliers;
      if (squared > max_squared) continue;
      point_fit.Add(moved, target_points[nearest]);  // cheap: the fallback of a plane step
      if (plane_stage) {
        const Eigen::Vector3f normal = target.Normal(nearest);
        if (normal.squaredNorm() > 0) plane_fit.Add(moved, target_points[nearest], normal);
      }
    }
    const double mse = sum_squared / static_cast<double>(source.size());
    if (accelerated && mse > run.mse) {  // the extrapolated step overshot: back to the best pose
      accelerated = false;
      cooldown = 2;
      pose = run.T;
      previous_mse = -1;  // the best pose is evaluated again: no change to judge
      continue;
    }
    accelerated = false;
    if (mse < run.mse) {
      run.mse = mse;
      run.T = pose;
      run.inliers = inliers;
    }
    if (iteration == max_iterations) break;  // the last pose is evaluated, not refined
    // The error's change is judged between point-to-point steps only (plane steps may raise it).
    const bool point_stage = iteration > plane_steps;
    const double change =
        previous_mse < 0 || !point_stage ? 1.0 : (previous_mse - mse) / previous_mse;
    previous_mse = mse;
    if (std::abs(change) <= plan.relative_epsilon) {
      run.converged = true;
      break;
    }
    const bool plane_step = plane_stage && plane_fit.count() >= 6;
    if (!plane_step && point_fit.count() < 3) break;  // too few pairs: best pose, not converged
    const Eigen::Matrix4f delta = plane_step ? plane_fit.Solve() : point_fit.Solve();
    Eigen::Matrix4f applied = delta;
    if (plan.accelerate && !plane_step) {
      const Eigen::Matrix<float, 6, 1> twist = Twist(delta, r * pivot + t);
      const float norms = twist.norm() * previous_twist.norm();
      if (cooldown > 0) {
        --cooldown;
      } else if (norms > 0 && twist.dot(previous_twist) > kAgreeingUpdateCosine * norms) {
        applied = delta * delta;  // consecutive updates agree: take the step twice
        accelerated = true;
      }
      previous_twist = twist;
    }
    pose = applied * pose;
    run.iterations = iteration + 1;
    if (!plane_step && SmallUpdate(delta, config.transformation_epsilon)) {
      run.converged = true;  // a negligible update: the evaluated pose is as good
      break;
    }
  }
  return run;
}

// The subsample stage of a coarse-to-fine run from `start` over `used`, or the whole run when
// `used` is no larger than a subsample (`complete`).
struct Refined {
  RunResult run;
  bool complete = false;
};
Refined Refine(const KdTree& target, const Points& used, const IcpConfig& config,
               const Eigen::Matrix4f& start) {
  if (used.size() <= static_cast<std::size_t>(kRefinePoints) * 3 / 2)
    return {RunIcp(target, used, config, {config.max_iterations, kPlaneSteps}, start), true};
  const int kept_for_polish = std::min(kPolishIterations, config.max_iterations / 2);
  return {RunIcp(target, Subsample(used, kRefinePoints), config,
                 {config.max_iterations - kept_for_polish, kPlaneSteps, kRelativeMseEpsilon, true},
                 start),
          false};
}

// The polish over every point of `used` that settles a refined pose, within max_iterations in
// all. Once the subsample's gated fit has moved (found the basin), the polish pairs every point
// whatever its distance, so that it minimises the reported error itself (as PCL's ICP with its
// unlimited default range): a pair beyond the gate then is a part of the error, not an outlier.
// A subsample that found no pairs within the gate leaves the gate in place.
RunResult Polish(const KdTree& target, const Points& used, const IcpConfig& config,
                 const Refined& refined) {
  if (refined.complete) return refined.run;
  IcpConfig polish_config = config;
  if (refined.run.iterations > 0)
    polish_config.max_correspondence_distance_m = std::numeric_limits<float>::infinity();
  RunResult polished = RunIcp(
      target, used, polish_config,
      {config.max_iterations - refined.run.iterations, 0, kPolishEpsilon, true}, refined.run.T);
  polished.iterations += refined.run.iterations;
  return polished;
}

// Mean squared nearest distance of `points` moved by `pose` (unlimited range).
double MeanSquaredError(const KdTree& target, const Points& points, const Eigen::Matrix4f& pose) {
  const Eigen::Matrix3f r = pose.topLeftCorner<3, 3>();
  const Eigen::Vector3f t = pose.topRightCorner<3, 1>();
  double sum = 0;
  for (const Point& p : points) {
    float squared = 0;
    target.Nearest(r * p + t, &squared);
    sum += squared;
  }
  return points.empty() ? 0.0 : sum / static_cast<double>(points.size());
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

// The result of a run over the whole source: its error is over every source point (the run's
// own figure when no point was left out by subsampling).
IcpResult Finish(const KdTree& target, const Points& source, const Points& used,
                 const RunResult& run, const IcpConfig& config) {
  IcpResult result;
  result.T_target_source = run.T;
  result.iterations = run.iterations;
  result.converged = run.converged;
  double mse = run.mse;
  std::size_t inliers = run.inliers;
  if (used.size() != source.size()) {
    const Eigen::Matrix3f r = run.T.topLeftCorner<3, 3>();
    const Eigen::Vector3f t = run.T.topRightCorner<3, 1>();
    const float inlier_squared = config.inlier_distance_m * config.inlier_distance_m;
    double sum = 0;
    inliers = 0;
    for (const Point& p : source) {
      float squared = 0;
      target.Nearest(r * p + t, &squared);
      sum += squared;
      if (squared <= inlier_squared) ++inliers;
    }
    mse = sum / static_cast<double>(source.size());
  }
  result.mean_squared_error_m2 = static_cast<float>(mse);
  result.inlier_fraction = static_cast<float>(static_cast<double>(inliers) / source.size());
  return result;
}

}  // namespace

IcpResult AlignIcp(const KdTree& target, const Points& source, const IcpConfig& config,
                   const Eigen::Matrix4f& initial) {
  if (target.size() == 0 || source.empty()) {
    IcpResult result;
    result.T_target_source = initial;
    return result;
  }
  const Points used = Subsample(source, config.max_source_points);
  return Finish(target, source, used,
                Polish(target, used, config, Refine(target, used, config, initial)), config);
}

IcpResult AlignIcpRobust(const KdTree& target, const Points& source, const IcpConfig& config) {
  if (target.size() == 0 || source.empty()) return AlignIcp(target, source, config);
  const Points used = Subsample(source, config.max_source_points);
  std::vector<Eigen::Matrix4f> starts = StartCandidates(target, used, config.principal_axes_start);
  if (config.principal_axes_start) starts.push_back(Eigen::Matrix4f::Identity());  // as given
  if (starts.size() == 1) return AlignIcp(target, source, config, starts.front());
  // Coarse run per start, ranked by the coarse subsample's error.
  const Points coarse = Subsample(used, kCoarsePoints);
  const bool small = used.size() <= static_cast<std::size_t>(kRefinePoints) * 3 / 2;
  const int coarse_iterations =
      std::min(small ? kSmallSourceCoarseIterations : kCoarseIterations, config.max_iterations);
  std::vector<std::pair<double, Eigen::Matrix4f>> ranked;
  for (const Eigen::Matrix4f& start : starts) {
    const RunResult run = RunIcp(target, coarse, config, {coarse_iterations, 0}, start);
    ranked.emplace_back(run.mse, run.T);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // The subsample stage from the best start, and from the next ones while the coarse run cannot
  // tell them apart (coarse error within kRunnerUpRatio of the best, at most kMaxFullRuns); the
  // refined pose with the lowest error over every used point is polished.
  Refined best = Refine(target, used, config, ranked[0].second);
  double best_mse = best.complete ? best.run.mse : -1;
  for (std::size_t i = 1; i < ranked.size() && static_cast<int>(i) < kMaxFullRuns; ++i) {
    if (ranked[i].first > kRunnerUpRatio * ranked[0].first) break;
    Refined other = Refine(target, used, config, ranked[i].second);
    if (best_mse < 0) best_mse = MeanSquaredError(target, used, best.run.T);
    const double other_mse =
        other.complete ? other.run.mse : MeanSquaredError(target, used, other.run.T);
    if (other_mse < best_mse) {
      best = other;
      best_mse = other_mse;
    }
  }
  RunResult polished = Polish(target, used, config, best);
  return Finish(target, source, used, polished, config);
}

}  // namespace affordance::core
