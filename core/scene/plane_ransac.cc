#include "core/scene/plane_ransac.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/scene/scene_threads.h"

namespace affordance::core::scene_internal {
namespace {

std::vector<std::uint32_t> Inliers(const Points& points, const std::vector<std::uint32_t>& cand,
                                   const PlaneModel& plane, float distance) {
  std::vector<std::uint32_t> inliers;
  for (std::uint32_t i : cand) {
    if (std::abs(plane.Distance(points[i])) <= distance) inliers.push_back(i);
  }
  return inliers;
}

}  // namespace

std::optional<PlaneModel> FitPlaneLeastSquares(const Points& points,
                                               const std::vector<std::uint32_t>& indices) {
  if (indices.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : indices) mean += points[i].cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d d = points[i].cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  if (solver.info() != Eigen::Success || solver.eigenvalues()(1) <= 0) return std::nullopt;
  PlaneModel plane;
  plane.normal = solver.eigenvectors().col(0).cast<float>().normalized();
  plane.offset = static_cast<float>(-plane.normal.cast<double>().dot(mean));
  return plane;
}

std::optional<PlaneFit> FitPlaneRansac(const Points& points,
                                       const std::vector<std::uint32_t>& candidates,
                                       const PlaneRansacOptions& options) {
  if (candidates.size() < 3) return std::nullopt;
  std::mt19937 rng(options.seed);
  std::vector<std::uint32_t> sample = candidates;
  if (sample.size() > options.score_sample) {
    std::shuffle(sample.begin(), sample.end(), rng);
    sample.resize(options.score_sample);
  }
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  // The hypotheses are drawn in order, scored on both cores, and the first of the best wins.
  const auto iterations = static_cast<std::size_t>(options.iterations);
  std::vector<std::optional<PlaneModel>> models(iterations);
  for (std::size_t it = 0; it < iterations; ++it) {
    const Point& a = points[candidates[pick(rng)]];
    const Point& b = points[candidates[pick(rng)]];
    const Point& c = points[candidates[pick(rng)]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-9f) continue;
    PlaneModel& model = models[it].emplace();
    model.normal = n.normalized();
    model.offset = -model.normal.dot(a);
  }
  std::vector<std::size_t> scores(iterations, 0);
  constexpr std::size_t kMinScoredPerThread = 256 * 1024;  // point-to-plane distances
  ForBlocks(iterations, kMinScoredPerThread / std::max<std::size_t>(sample.size(), 1),
            [&](std::size_t begin, std::size_t end) {
              for (std::size_t it = begin; it < end; ++it) {
                if (!models[it]) continue;
                std::size_t score = 0;
                for (std::uint32_t i : sample) {
                  if (std::abs(models[it]->Distance(points[i])) <= options.distance_m) ++score;
                }
                scores[it] = score;
              }
            });
  std::optional<PlaneModel> best;
  std::size_t best_score = 0;
  for (std::size_t it = 0; it < iterations; ++it) {
    if (models[it] && scores[it] > best_score) {
      best_score = scores[it];
      best = models[it];
    }
  }
  if (!best) return std::nullopt;
  PlaneFit fit;
  fit.plane = *best;
  fit.inliers = Inliers(points, candidates, fit.plane, options.distance_m);
  for (int round = 0; round < 2; ++round) {  // least-squares refinement on the inliers
    std::optional<PlaneModel> refined = FitPlaneLeastSquares(points, fit.inliers);
    if (!refined) break;
    std::vector<std::uint32_t> inliers = Inliers(points, candidates, *refined, options.distance_m);
    if (inliers.size() < fit.inliers.size()) break;
    fit.plane = *refined;
    fit.inliers = std::move(inliers);
  }
  return fit;
}

}  // namespace affordance::core::scene_internal
