#include "core/eval/describe_variants.h"

namespace affordance::core {

std::string DescribeVariants(const std::string& path, const std::vector<const Points*>& clouds,
                             const char* const* names, const PipelineConfig& pipeline,
                             std::optional<Representation>* out) {
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    Cloud input;
    input.points = *clouds[i];
    input.width = static_cast<std::uint32_t>(input.points.size());
    StatusOr<Representation> rep = Describe(input, pipeline);
    if (!rep.ok()) return path + " (" + names[i] + "): " + rep.status().ToString();
    out[i] = std::move(rep).value();
  }
  return "";
}

}  // namespace affordance::core
