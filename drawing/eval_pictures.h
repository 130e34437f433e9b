#pragma once
// Pictures of evaluation reports, drawn with cairo (PNG, SVG or PDF by extension): the confusion
// matrix (every cell shown with its count and its share of the row, titled axes) and the
// accuracy of several methods side by side (axis with ticks, one colour per learner with a
// legend, and how many training instances each learner kept).
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/status.h"

namespace affordance::drawing {

core::Status DrawConfusion(const core::EvalReport& report, const std::string& path);
// `voxel_m` is named in the title (0: no downsampling).
core::Status DrawMethodComparison(const std::vector<core::EvalReport>& reports, float voxel_m,
                                  const std::string& path);

}  // namespace affordance::drawing
