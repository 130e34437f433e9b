#pragma once
// One trial of an evaluation describes several variants of one object (whole, one view, noisy,
// fused, ...) the same way.
#include <optional>
#include <string>
#include <vector>

#include "core/cloud.h"
#include "core/pipeline/pipeline.h"

namespace affordance::core {

// Describes *clouds[i] into out[i] for every i. Returns "" when all are described, else
// "<path> (<names[i]>): <status>" for the first that failed; the ones after it are left empty.
std::string DescribeVariants(const std::string& path, const std::vector<const Points*>& clouds,
                             const char* const* names, const PipelineConfig& pipeline,
                             std::optional<Representation>* out);
// The same for clouds that may be organized (a crop's image patch).
std::string DescribeVariants(const std::string& path, const std::vector<const Cloud*>& clouds,
                             const char* const* names, const PipelineConfig& pipeline,
                             std::optional<Representation>* out);

}  // namespace affordance::core
