#pragma once
// Pictures of evaluation reports, drawn with cairo (PNG, SVG or PDF by extension): the confusion
// matrix (a row per true label set, a column per label set true or answered, every cell shown with
// its count and its share of the row, titled axes) and the
// accuracy of several methods side by side (axis with ticks, one colour per learner with a
// legend, and how many training instances each learner kept), and a thumbnail of each object
// the learner got wrong.
#include <string>
#include <vector>

#include "core/cloud.h"
#include "core/eval/evaluation.h"
#include "core/status.h"

namespace affordance::drawing {

core::Status DrawConfusion(const core::EvalReport& report, const std::string& path);
// `voxel_m` is named in the title (0: no downsampling).
core::Status DrawMethodComparison(const std::vector<core::EvalReport>& reports, float voxel_m,
                                  const std::string& path);
// A misclassified object's points as the sensor saw them (orthographic along the optical axis,
// image right and up; nearer points darker and drawn over farther ones) with a 5 cm scale bar,
// above its file name, its true label set and the answer given with its confidence.
// InvalidArgument without a finite point or for an unknown extension.
core::Status DrawMisclassified(const core::Points& points, const core::Misclassified& object,
                               const std::string& path);

}  // namespace affordance::drawing
