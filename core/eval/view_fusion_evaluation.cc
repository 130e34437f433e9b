#include "core/eval/view_fusion_evaluation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "core/eval/describe_variants.h"
#include "core/preprocess/preprocess.h"
#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

using Clock = std::chrono::steady_clock;

enum Variant { kFull, kPartial, kFused, kConcatenated, kVariants };
constexpr const char* kVariantNames[kVariants] = {"full", "partial", "fused", "concatenated"};

// The combinations reported: (taught, queried).
constexpr std::pair<Variant, Variant> kCells[] = {
    {kFull, kFull},    {kPartial, kPartial}, {kFused, kFused},
    {kFull, kPartial}, {kFull, kFused},      {kFull, kConcatenated},
};

struct ObjectTrial {
  std::vector<std::string> labels;
  std::optional<Representation> variants[kVariants];
  bool fused = false;
  double given_error_m = 0, registered_error_m = 0, fuse_ms = 0;
  std::string error;
};

Eigen::Vector3f Centroid(const Points& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Point& p : points) sum += p.cast<double>();
  return (sum / static_cast<double>(std::max<std::size_t>(points.size(), 1))).cast<float>();
}

Eigen::Vector3f RandomUnit(std::mt19937& rng) {
  std::normal_distribution<float> normal;
  Eigen::Vector3f v;
  do v = Eigen::Vector3f(normal(rng), normal(rng), normal(rng));
  while (v.norm() < 1e-3f);
  return v.normalized();
}

// Rotation about a random axis through `pivot` by an angle in [min, max], then a random
// translation of at most max_translation_m.
Eigen::Matrix4f RandomMotion(const Eigen::Vector3f& pivot, const ViewFusionEvalOptions& o,
                             std::mt19937& rng) {
  std::uniform_real_distribution<float> angle_deg(o.min_rotation_deg, o.max_rotation_deg);
  std::uniform_real_distribution<float> length(0.f, o.max_translation_m);
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(angle_deg(rng) * static_cast<float>(M_PI) / 180.f, RandomUnit(rng))
          .toRotationMatrix();
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = pivot - R * pivot + length(rng) * RandomUnit(rng);
  return T;
}

Points Apply(const Eigen::Matrix4f& T, const Points& points) {
  Points out;
  out.reserve(points.size());
  for (const Point& p : points) out.push_back((T * p.homogeneous()).head<3>());
  return out;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t i = static_cast<std::size_t>(std::lround(q * (values.size() - 1)));
  return values[std::min(i, values.size() - 1)];
}

ObjectTrial RunTrial(const ManifestEntry& entry, std::size_t index,
                     const ViewFusionEvalOptions& options) {
  ObjectTrial trial;
  trial.labels = entry.labels;
  StatusOr<Cloud> cloud = ReadCloudFile(entry.file, options.eval.read_limits);
  if (!cloud.ok()) {
    trial.error = entry.file + ": " + cloud.status().ToString();
    return trial;
  }
  const Points full =
      FinitePoints(cloud->points, options.eval.pipeline.preprocess.max_abs_coordinate_m);
  std::mt19937 rng(options.eval.seed * 1'000'003u + static_cast<unsigned>(index));
  std::uniform_real_distribution<float> theta(0.f, static_cast<float>(M_PI));
  const float a = theta(rng);
  auto [first, second] =
      SplitIntoViews(full, Eigen::Vector3f(std::cos(a), std::sin(a), 0.f), options.keep_fraction);
  const Eigen::Matrix4f motion = RandomMotion(Centroid(second), options, rng);
  const Points moved = Apply(motion, second);

  const auto start = Clock::now();
  StatusOr<FusedViews> fused = FuseViews({first, moved}, options.fusion);
  trial.fuse_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  Points fused_points = first;  // a refused pair leaves the robot with its first view
  if (fused.ok()) {
    trial.fused = true;
    const Eigen::Matrix4f truth = motion.inverse();
    const Eigen::Matrix4f& found = fused->alignments[1].T_reference_view;
    const Eigen::Vector3f c = Centroid(moved);  // displacement error at the view itself
    trial.given_error_m =
        ((Eigen::Matrix4f::Identity() - truth) * c.homogeneous()).head<3>().norm();
    trial.registered_error_m = ((found - truth) * c.homogeneous()).head<3>().norm();
    fused_points = std::move(fused->points);
  }
  Points concatenated = first;
  concatenated.insert(concatenated.end(), moved.begin(), moved.end());

  trial.error = DescribeVariants(entry.file, {&full, &first, &fused_points, &concatenated},
                                 kVariantNames, options.eval.pipeline, trial.variants);
  return trial;
}

}  // namespace

std::pair<Points, Points> SplitIntoViews(const Points& points, const Eigen::Vector3f& direction,
                                         float keep_fraction) {
  std::vector<float> along;
  along.reserve(points.size());
  for (const Point& p : points) along.push_back(p.dot(direction));
  std::vector<float> sorted = along;
  std::sort(sorted.begin(), sorted.end());
  std::pair<Points, Points> views;
  if (sorted.empty()) return views;
  const auto quantile = [&](float q) {
    const std::size_t i = static_cast<std::size_t>(q * static_cast<float>(sorted.size() - 1));
    return sorted[std::min(i, sorted.size() - 1)];
  };
  const float first_below = quantile(keep_fraction);
  const float second_above = quantile(1.f - keep_fraction);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (along[i] <= first_below) views.first.push_back(points[i]);
    if (along[i] >= second_above) views.second.push_back(points[i]);
  }
  return views;
}

StatusOr<ViewFusionEvalReport> EvaluateViewFusion(const std::vector<ManifestEntry>& entries,
                                                  const ViewFusionEvalOptions& options) {
  if (options.folds < 2) return InvalidArgument("cross-validation needs at least 2 folds");
  if (!(options.keep_fraction > 0.5f && options.keep_fraction < 1.f)) {
    return InvalidArgument("keep_fraction must lie in (0.5, 1) for the views to overlap");
  }
  std::vector<ObjectTrial> trials(entries.size());
  ParallelFor(entries.size(), options.eval.threads,
              [&](std::size_t i) { trials[i] = RunTrial(entries[i], i, options); });

  ViewFusionEvalReport report;
  std::vector<const ObjectTrial*> usable;
  std::vector<double> given, registered, fuse_ms;
  for (const ObjectTrial& t : trials) {
    if (!t.error.empty()) {
      report.skipped.push_back(t.error);
      continue;
    }
    usable.push_back(&t);
    fuse_ms.push_back(t.fuse_ms);
    if (!t.fused) {
      ++report.refused;
      continue;
    }
    ++report.fused;
    given.push_back(t.given_error_m);
    registered.push_back(t.registered_error_m);
    if (t.registered_error_m < t.given_error_m) ++report.improved;
  }
  if (static_cast<int>(usable.size()) < options.folds) {
    return InvalidArgument("fewer usable objects (" + std::to_string(usable.size()) +
                           ") than folds");
  }
  report.objects = static_cast<int>(usable.size());
  report.folds = options.folds;
  report.given_error_m_p50 = Percentile(given, 0.5);
  report.given_error_m_p90 = Percentile(given, 0.9);
  report.registered_error_m_p50 = Percentile(registered, 0.5);
  report.registered_error_m_p90 = Percentile(registered, 0.9);
  report.registered_error_m_max = Percentile(registered, 1.0);
  report.fuse_ms_p50 = Percentile(fuse_ms, 0.5);

  // Samples of every variant, in the same order, for EvaluateSplit.
  std::vector<std::vector<Sample>> samples(kVariants);
  std::vector<std::vector<std::string>> label_sets;
  for (const ObjectTrial* t : usable) {
    label_sets.push_back(t->labels);
    for (int v = 0; v < kVariants; ++v)
      samples[v].push_back(Sample{kVariantNames[v], t->labels, *t->variants[v]});
  }
  const std::vector<int> fold_of = StratifiedFolds(label_sets, options.folds, options.eval.seed);
  for (const auto& [taught, queried] : kCells) {
    ViewFusionCell cell;
    cell.taught = kVariantNames[taught];
    cell.queried = kVariantNames[queried];
    for (int f = 0; f < options.folds; ++f) {
      std::vector<const Sample*> train, test;
      for (std::size_t i = 0; i < usable.size(); ++i) {
        if (fold_of[i] == f)
          test.push_back(&samples[queried][i]);
        else
          train.push_back(&samples[taught][i]);
      }
      EvalOptions fold_options = options.eval;
      fold_options.seed = options.eval.seed + static_cast<unsigned>(f);
      const EvalReport part = EvaluateSplit(train, test, fold_options);
      cell.correct += part.correct;
      cell.n += part.n_test;
    }
    cell.accuracy = cell.n ? static_cast<double>(cell.correct) / cell.n : 0.0;
    report.cells.push_back(cell);
  }
  return report;
}

}  // namespace affordance::core
