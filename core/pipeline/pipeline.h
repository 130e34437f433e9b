#pragma once
#include "core/cloud.h"
#include "core/descriptor/shape_descriptor.h"
#include "core/pipeline/representation.h"
#include "core/preprocess/preprocess.h"
#include "core/primgeom/primgeom.h"
#include "core/status.h"

namespace affordance::core {

struct PipelineConfig {
  PreprocessConfig preprocess;
  PrimGeomConfig primgeom;
  DescriptorConfig descriptor;
};

// Preprocess, PrimGeom, descriptor, kd-tree. Errors from preprocessing pass through.
StatusOr<Representation> Describe(const Cloud& cloud, const PipelineConfig& config);

}  // namespace affordance::core
