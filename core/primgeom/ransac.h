#pragma once
// Seeded, deterministic RANSAC over a ShapeModel, with the adaptive stopping of
// pcl::RandomSampleConsensus (stop once a better model would have been drawn with the given
// probability, at most `iterations`). Each hypothesis is first scored on a fixed
// random preview subset of the points; only the best few are scored on all points (a
// preemptive RANSAC: same iteration count as pcl::RandomSampleConsensus, a fraction of the
// distance evaluations). The best model is refined by the model's least squares on its inliers
// and kept unless it loses more than 5% of the inliers (pcl::SACSegmentation with
// optimize_coefficients keeps it always).
#include <optional>
#include <vector>

#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {

struct RansacOptions {
  int iterations = 200;       // maximum
  double probability = 0.99;  // adaptive stopping as PCL; >= 1 runs all iterations
  float distance_threshold_m = 0.01f;
  unsigned seed = 42;
  int preview_points = 256;  // <= 0: score every hypothesis on all points
  int hypotheses_kept = 4;   // scored on all points after the preview
  int refinement_rounds = 2;
};

struct RansacFit {
  Coefficients coefficients;
  std::vector<int> inliers;  // indices into the cloud, ascending
};

// Fits `model` to cloud points `subset` (indices). nullopt when the subset is smaller than a
// sample or no sample gives a model.
std::optional<RansacFit> FitRansac(const ShapeModel& model, const OrientedPoints& cloud,
                                   const std::vector<int>& subset, const RansacOptions& options);

// Indices of `subset` within the threshold of the model.
std::vector<int> SelectInliers(const ShapeModel& model, const OrientedPoints& cloud,
                               const std::vector<int>& subset, const Coefficients& coefficients,
                               float threshold);

}  // namespace affordance::core::primgeom
