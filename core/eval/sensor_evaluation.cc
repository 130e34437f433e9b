#include "core/eval/sensor_evaluation.h"

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "core/eval/describe_variants.h"
#include "core/eval/fold_split.h"
#include "core/preprocess/preprocess.h"
#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

enum Condition { kFull, kView, kKinect, kHalf, kDouble, kConditions };
constexpr const char* kConditionNames[kConditions] = {"full", "view", "view+kinect", "view+half",
                                                      "view+double"};

struct SensorTrial {
  std::vector<std::string> labels;
  std::optional<Representation> described[kConditions];
  double view_share = 0, kinect_share = 0;
  std::string error;
};

SensorTrial RunTrial(const ManifestEntry& entry, std::size_t index,
                     const SensorEvalOptions& options) {
  SensorTrial trial;
  trial.labels = entry.labels;
  StatusOr<Cloud> cloud = ReadCloudFile(entry.file, options.eval.read_limits);
  if (!cloud.ok()) {
    trial.error = entry.file + ": " + cloud.status().ToString();
    return trial;
  }
  const Points full =
      FinitePoints(cloud->points, options.eval.pipeline.preprocess.max_abs_coordinate_m);
  if (full.empty()) {
    trial.error = entry.file + ": no valid point";
    return trial;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Point& p : full) sum += p.cast<double>();
  const Point centroid = (sum / double(full.size())).cast<float>();
  // The sensor sits at the origin of the cloud's frame; image up is -y.
  const float turn =
      (index % 2 ? 1.f : -1.f) * options.view_angle_deg * static_cast<float>(M_PI) / 180.f;
  const Point viewpoint = centroid + Eigen::AngleAxisf(turn, Point::UnitY()) * (-centroid);
  const auto seed = options.eval.seed * 7919u + static_cast<std::uint32_t>(index);
  const Points view = VisibleFrom(full, viewpoint);
  const Points noisy = AddKinectNoise(view, viewpoint, options.noise, seed);
  trial.view_share = double(view.size()) / double(full.size());
  trial.kinect_share = view.empty() ? 0.0 : double(noisy.size()) / double(view.size());
  const Points half = Resample(view, 0.5f, seed), twice = Resample(view, 2.f, seed);
  trial.error = DescribeVariants(entry.file, {&full, &view, &noisy, &half, &twice}, kConditionNames,
                                 options.eval.pipeline, trial.described);
  return trial;
}

}  // namespace

StatusOr<SensorEvalReport> EvaluateSensors(const std::vector<ManifestEntry>& entries,
                                           const SensorEvalOptions& options) {
  if (options.folds < 2) return InvalidArgument("cross-validation needs at least 2 folds");
  std::vector<SensorTrial> trials(entries.size());
  ParallelFor(entries.size(), options.eval.threads,
              [&](std::size_t i) { trials[i] = RunTrial(entries[i], i, options); });
  SensorEvalReport report;
  std::vector<const SensorTrial*> usable;
  for (const SensorTrial& t : trials) {
    if (!t.error.empty()) {
      report.skipped.push_back(t.error);
      continue;
    }
    usable.push_back(&t);
    report.view_share += t.view_share;
    report.kinect_share += t.kinect_share;
  }
  if (static_cast<int>(usable.size()) < options.folds)
    return InvalidArgument("fewer usable objects (" + std::to_string(usable.size()) +
                           ") than folds");
  report.objects = static_cast<int>(usable.size());
  report.folds = options.folds;
  report.view_share /= report.objects;
  report.kinect_share /= report.objects;

  std::vector<std::vector<Sample>> samples(kConditions);
  std::vector<std::vector<std::string>> label_sets;
  for (const SensorTrial* t : usable) {
    label_sets.push_back(t->labels);
    for (int c = 0; c < kConditions; ++c)
      samples[c].push_back(Sample{kConditionNames[c], t->labels, *t->described[c]});
  }
  const std::vector<int> fold_of = StratifiedFolds(label_sets, options.folds, options.eval.seed);
  for (int c = 0; c < kConditions; ++c) {
    SensorEvalRow row;
    row.queried = kConditionNames[c];
    const FoldSplitResult result =
        EvaluateAcrossFolds(fold_of, options.folds, samples[kFull], samples[c], options.eval);
    row.correct = result.correct;
    row.n = result.n;
    row.accuracy = row.n ? double(row.correct) / row.n : 0.0;
    report.rows.push_back(row);
  }
  return report;
}

}  // namespace affordance::core
