#include "engine/describe_timed.h"

#include <chrono>

#include "engine/ms_since.h"

namespace affordance::engine {

core::StatusOr<core::Representation> DescribeTimed(const core::Cloud& cloud,
                                                   const core::PipelineConfig& given,
                                                   DescribeTiming* timing) {
  auto start = std::chrono::steady_clock::now();
  const core::PipelineConfig config = core::ConfigFor(cloud, given);
  core::StatusOr<core::Points> points = core::PrepareObjectPoints(cloud, config);
  timing->preprocess_ms = MsSince(start);
  if (!points.ok()) return points.status();

  core::Cloud preprocessed;
  preprocessed.points = std::move(points).value();
  preprocessed.width = static_cast<std::uint32_t>(preprocessed.points.size());
  timing->preprocessed_points = preprocessed.points.size();
  // Already split, filtered, downsampled and cropped: only the validity checks run again.
  core::PipelineConfig rest = config;
  rest.preprocess.voxel_leaf_m = 0;
  rest.preprocess.remove_outliers = false;
  rest.preprocess.crop.reset();
  rest.isolation.surfaces.enabled = false;
  start = std::chrono::steady_clock::now();
  core::StatusOr<core::Representation> representation = core::Describe(preprocessed, rest);
  timing->describe_ms = MsSince(start);
  return representation;
}

}  // namespace affordance::engine
