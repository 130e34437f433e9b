#include "core/primgeom/ransac.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace affordance::core::primgeom {
namespace {

// Uniform integer in [0, n) from a 32-bit engine, identical on every platform (unlike
// std::uniform_int_distribution).
std::uint32_t Uniform(std::mt19937& engine, std::uint32_t n) {
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(engine()) * n) >> 32);
}

struct Hypothesis {
  int score;
  Coefficients coefficients;
};

}  // namespace

std::vector<int> SelectInliers(const ShapeModel& model, const OrientedPoints& cloud,
                               const std::vector<int>& subset, const Coefficients& coefficients,
                               float threshold) {
  std::vector<int> inliers = model.Inliers(coefficients, cloud, subset, threshold);
  std::sort(inliers.begin(), inliers.end());
  return inliers;
}

std::optional<RansacFit> FitRansac(const ShapeModel& model, const OrientedPoints& cloud,
                                   const std::vector<int>& subset, const RansacOptions& options) {
  const int sample_size = model.sample_size();
  const auto n = static_cast<std::uint32_t>(subset.size());
  if (static_cast<int>(n) < sample_size || options.iterations <= 0) return std::nullopt;
  std::mt19937 engine(options.seed * 2654435761u + static_cast<unsigned>(model.type()));

  // Fixed preview subset (a partial Fisher-Yates shuffle).
  std::vector<int> preview = subset;
  const bool use_preview =
      options.preview_points > 0 && options.preview_points < static_cast<int>(n);
  if (use_preview) {
    for (int k = 0; k < options.preview_points; ++k) {
      std::swap(preview[k], preview[k + Uniform(engine, n - k)]);
    }
    preview.resize(options.preview_points);
  }

  const PackedPoints packed_preview(cloud, preview);
  std::vector<Hypothesis> kept;  // best by preview score, descending
  const int keep = std::max(1, options.hypotheses_kept);
  int sample[8];
  Coefficients coefficients;           // reused: a hypothesis is copied only when it is kept
  double needed = options.iterations;  // adaptive bound, as pcl::RandomSampleConsensus
  const double preview_size = static_cast<double>(preview.size());
  for (int iteration = 0; iteration < options.iterations && iteration < needed; ++iteration) {
    for (int k = 0; k < sample_size; ++k) {
      bool distinct;
      int attempts = 0;
      do {
        sample[k] = subset[Uniform(engine, n)];
        distinct = std::find(sample, sample + k, sample[k]) == sample + k;
      } while (!distinct && ++attempts < 16);
    }
    if (!model.FromSample(cloud, sample, &coefficients)) continue;
    // Only a score above the last kept one matters: counting stops once it cannot get there.
    const bool full = static_cast<int>(kept.size()) == keep;
    const int score =
        model.CountInliersPacked(coefficients, packed_preview, options.distance_threshold_m,
                                 full ? kept.back().score + 1 : 0);
    if (full && score <= kept.back().score) continue;
    auto at = std::upper_bound(kept.begin(), kept.end(), score,
                               [](int s, const Hypothesis& h) { return s > h.score; });
    kept.insert(at, Hypothesis{score, coefficients});
    if (static_cast<int>(kept.size()) > keep) kept.pop_back();
    if (options.probability < 1 && kept.front().score == score) {
      // k = log(1 - p) / log(1 - w^s), w the inlier fraction of the best hypothesis.
      const double w = std::pow(score / preview_size, sample_size);
      if (w >= 1) {
        needed = 0;
      } else if (w > 0) {
        needed = std::log(1 - options.probability) / std::log(1 - w);
      }
    }
  }
  if (kept.empty()) return std::nullopt;

  // The whole subset packed once for the final counts and selections (the preview when it is
  // the whole subset already).
  std::optional<PackedPoints> packed_subset;
  if (use_preview) packed_subset.emplace(cloud, subset);
  const PackedPoints& all = use_preview ? *packed_subset : packed_preview;
  auto select = [&](const Coefficients& c) {
    std::vector<int> inliers = model.InliersPacked(c, all, options.distance_threshold_m);
    if (!std::is_sorted(inliers.begin(), inliers.end())) std::sort(inliers.begin(), inliers.end());
    return inliers;
  };
  RansacFit best;
  int best_count = -1;
  for (const Hypothesis& h : kept) {
    const int count = use_preview
                          ? model.CountInliersPacked(h.coefficients, all,
                                                     options.distance_threshold_m, best_count + 1)
                          : h.score;
    if (count > best_count) {
      best_count = count;
      best.coefficients = h.coefficients;
    }
  }
  best.inliers = select(best.coefficients);
  for (int round = 0; round < options.refinement_rounds; ++round) {
    Coefficients refined = best.coefficients;
    if (!model.Refine(cloud, best.inliers, &refined)) break;
    std::vector<int> inliers = select(refined);
    // As pcl::SACSegmentation the refined model is kept, unless it lost clearly many inliers
    // (the hypothesis maximised the count, so the least-squares fit may lose a few).
    if (20 * inliers.size() < 19 * best.inliers.size()) break;
    best.coefficients = std::move(refined);
    best.inliers = std::move(inliers);
  }
  return best;
}

}  // namespace affordance::core::primgeom
