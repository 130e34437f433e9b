#include "core/eval/describe_variants.h"

namespace affordance::core {

std::string DescribeVariants(const std::string& path, const std::vector<const Points*>& clouds,
                             const char* const* names, const PipelineConfig& pipeline,
                             std::optional<Representation>* out) {
  std::vector<Cloud> inputs(clouds.size());
  std::vector<const Cloud*> pointers;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    inputs[i].points = *clouds[i];
    inputs[i].width = static_cast<std::uint32_t>(inputs[i].points.size());
    pointers.push_back(&inputs[i]);
  }
  return DescribeVariants(path, pointers, names, pipeline, out);
}

std::string DescribeVariants(const std::string& path, const std::vector<const Cloud*>& clouds,
                             const char* const* names, const PipelineConfig& pipeline,
                             std::optional<Representation>* out) {
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    StatusOr<Representation> rep = Describe(*clouds[i], pipeline);
    if (!rep.ok()) return path + " (" + names[i] + "): " + rep.status().ToString();
    out[i] = std::move(rep).value();
  }
  return "";
}

}  // namespace affordance::core
