#pragma once
// Pictures of open-set answers (core/eval/open_set_metrics.h): the risk-coverage curve and the
// reliability diagram with its expected calibration error, as SVG like the other eval pictures.
#include <string>
#include <vector>

#include "core/eval/open_set_metrics.h"

namespace affordance::client {

std::string RiskCoverageSvg(const std::vector<core::OpenSetOutcome>& outcomes,
                            const std::string& title);
std::string ReliabilitySvg(const std::vector<core::OpenSetOutcome>& outcomes,
                           const std::string& title);

}  // namespace affordance::client
