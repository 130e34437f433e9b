#include "core/learning/open_set.h"

#include <cmath>

namespace affordance::core {

bool IsReservedLabel(const std::string& label) { return label == kUnknownLabel; }

Status CheckTeachableLabels(const std::vector<std::string>& labels) {
  for (const std::string& label : labels)
    if (IsReservedLabel(label))
      return InvalidArgument("'" + label +
                             "' is the reserved answer for foreign objects and "
                             "cannot be taught");
  return Status::Ok();
}

Status OpenSetConfig::Validate() const {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (novelty_neighbours < 1 || novelty_neighbours > 5)
    return InvalidArgument("open_set.novelty_neighbours: in [1, 5]");
  if (!in(novelty_quantile, 0, 1)) return InvalidArgument("open_set.novelty_quantile: in [0, 1]");
  if (!in(novelty_factor, 0, 100)) return InvalidArgument("open_set.novelty_factor: in [0, 100]");
  if (!in(min_agreement, 0, 1)) return InvalidArgument("open_set.min_agreement: in [0, 1]");
  if (!in(min_confidence, 0, 1)) return InvalidArgument("open_set.min_confidence: in [0, 1]");
  if (!in(novel_weight, 0, 100)) return InvalidArgument("open_set.novel_weight: in [0, 100]");
  if (!in(novelty_gate_slope, 0, 1000))
    return InvalidArgument("open_set.novelty_gate_slope: in [0, 1000]");
  if (!in(surface_quantile, 0, 1)) return InvalidArgument("open_set.surface_quantile: in [0, 1]");
  if (!in(novelty_gate_centre, -10, 10))
    return InvalidArgument("open_set.novelty_gate_centre: in [-10, 10]");
  return Status::Ok();
}

}  // namespace affordance::core
