#pragma once
// Teaching each object's own partial views too (SYNTHETIC): a taught cloud seen again from
// viewpoints turned about its centroid, hidden points removed (core/eval/sensor_model.h
// VisibleFrom), each view described as the object is. An object seen oddly (cut by a neighbour,
// turned, seen from higher) may then find a near view of its class where the whole taught clouds
// are all far (docs/EVALUATION.md "Open set": the known objects the novelty test rejects).
// The views share their object's group, so the calibration's held-out probes leave an object
// and its views out together (core/learning/calibration.h): the base's own spread, the novelty
// threshold's scale, is measured between objects, never between an object and its own views.
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/io/manifest.h"

namespace affordance::core {

struct SelfViewOptions {
  // Views per object: turned by +-angle_deg about the image's vertical axis (left, right), then
  // about its horizontal axis (from above, from below), in that order; 0: none.
  int views = 0;
  float angle_deg = 30.f;
  // Views keeping fewer than this share of the object's points are dropped (a glancing view).
  float min_share = 0.3f;
};

// The viewpoint of view `index` (0-based) of an object whose points have `centroid`, seen by a
// sensor at the origin (image up is -y), turned by `angle_deg` about the centroid.
Point SelfViewpoint(const Point& centroid, int index, float angle_deg);

// The views of every entry not labelled `unknown` (in parallel, options.threads): samples
// "<path>#self<i>", the entry's labels, group "<path>", taught_only. Entries that cannot be
// read or described, or views that cannot be described, are left out silently: the object
// itself is described (and reported) by DescribeAll.
std::vector<Sample> DescribeSelfViews(const std::vector<ManifestEntry>& entries,
                                      const SelfViewOptions& views, const EvalOptions& options);

}  // namespace affordance::core
