#pragma once
// core::Describe with the time of its two stages measured separately: preprocessing (under the
// configuration core::ConfigFor picks for the cloud, the surface split of an organized crop
// included), then the rest (PrimGeom, descriptor, index) on the preprocessed points. The result
// equals core::Describe(cloud, config): preprocessing is idempotent once downsampled (tested).
#include <cstddef>

#include "core/pipeline/pipeline.h"

namespace affordance::engine {

struct DescribeTiming {
  double preprocess_ms = 0;
  double describe_ms = 0;
  std::size_t preprocessed_points = 0;  // before object isolation (the representation: after)
};

core::StatusOr<core::Representation> DescribeTimed(const core::Cloud& cloud,
                                                   const core::PipelineConfig& config,
                                                   DescribeTiming* timing);

}  // namespace affordance::engine
