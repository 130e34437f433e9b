#pragma once
// `affordance eval --views`: does fusing several views of an object help classification?
//
// The data holds one view per object, so the second view is made from it: each labelled cloud
// is cut across a random direction of the image plane into two overlapping partial views (the
// object as seen half occluded from two sides), and the second one is moved by a random rigid
// transform (a different viewpoint). FuseViews must undo that transform, which is known, so the
// registration error is measured exactly; the points themselves stay real Kinect points with
// their noise. The transform is small (an odometry error, not an unknown viewpoint): FuseViews
// refines poses, it does not search for them (core/fusion/view_fusion.h). Cross-validated, the
// learner is taught and queried with:
//   full objects (the reference), one partial view, the fused views, and (as the baseline that
//   shows what registration buys) the two views concatenated without registration.
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/fusion/view_fusion.h"

namespace affordance::core {

struct ViewFusionEvalOptions {
  EvalOptions eval;
  ViewFusionConfig fusion;
  int folds = 5;
  float keep_fraction = 0.65f;  // share of the object in each partial view (overlap 2k-1)
  // The second view's pose error (known): what odometry leaves between two frames of a robot.
  float min_rotation_deg = 2.f;     // rotation angle in [min, max] about a random axis through
  float max_rotation_deg = 5.f;     //   the view's centroid,
  float max_translation_m = 0.02f;  // then a translation up to this in a random direction
};

// Accuracy of one taught/queried combination.
struct ViewFusionCell {
  std::string taught, queried;  // full | partial | fused | concatenated
  int correct = 0, n = 0;
  double accuracy = 0;
};

struct ViewFusionEvalReport {
  int objects = 0, folds = 0;
  std::vector<ViewFusionCell> cells;
  // Registration of the second view against the known transform.
  int fused = 0;  // pairs FuseViews accepted
  int refused =
      0;  // pairs it refused (too little overlap); their fused variant is the partial view
  // Displacement of the second view's centroid from where it belongs: as given, and registered.
  double given_error_m_p50 = 0, given_error_m_p90 = 0;
  double registered_error_m_p50 = 0, registered_error_m_p90 = 0, registered_error_m_max = 0;
  int improved = 0;        // accepted pairs that registration moved closer to the truth
  double fuse_ms_p50 = 0;  // FuseViews time per pair
  std::vector<std::string> skipped;
};

StatusOr<ViewFusionEvalReport> EvaluateViewFusion(const std::vector<ManifestEntry>& entries,
                                                  const ViewFusionEvalOptions& options);

// The two overlapping partial views of `points` cut across `direction`: the first keeps the
// points whose projection is below the keep_fraction quantile, the second those above the
// 1 - keep_fraction quantile. Exposed for tests.
std::pair<Points, Points> SplitIntoViews(const Points& points, const Eigen::Vector3f& direction,
                                         float keep_fraction);

}  // namespace affordance::core
