#pragma once
// `affordance eval --sensors --train MANIFEST.csv`: taught with whole objects, asked with one
// partial view of each from another viewpoint, as another sensor would see it. The view is made
// from the held-out object (core/eval/sensor_model.h, SYNTHETIC): the viewpoint is the sensor's
// own position turned by view_angle_deg (alternately left and right) about the vertical axis
// (image up) through the object's centroid; hidden points are removed; then the view is asked
// undisturbed, with the Kinect noise model, at half and at double density. Stratified k-fold
// cross-validation; the reference row asks the whole held-out objects.
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/eval/sensor_model.h"

namespace affordance::core {

struct SensorEvalOptions {
  EvalOptions eval;
  int folds = 5;
  float view_angle_deg = 30.f;
  KinectNoiseModel noise;
};

struct SensorEvalRow {
  std::string queried;  // full | view | view+kinect | view+half | view+double
  int correct = 0, n = 0;
  double accuracy = 0;
};

struct SensorEvalReport {
  int objects = 0, folds = 0;
  double view_share = 0;    // mean share of an object's points its view keeps
  double kinect_share = 0;  // mean share of the view's points the noise model keeps
  std::vector<SensorEvalRow> rows;
  std::vector<std::string> skipped;
};

StatusOr<SensorEvalReport> EvaluateSensors(const std::vector<ManifestEntry>& entries,
                                           const SensorEvalOptions& options);

}  // namespace affordance::core
