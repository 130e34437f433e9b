#pragma once
#include "core/cloud.h"
#include "core/descriptor/shape_descriptor.h"
#include "core/pipeline/object_isolation.h"
#include "core/pipeline/representation.h"
#include "core/preprocess/preprocess.h"
#include "core/primgeom/primgeom.h"
#include "core/status.h"

namespace affordance::core {

struct PipelineConfig {
  PreprocessConfig preprocess;
  PrimGeomConfig primgeom;
  DescriptorConfig descriptor;
  IsolationConfig isolation;  // after preprocessing: the object is cut out of its crop
  // Each part's Validate, its message under "pipeline." ("pipeline.primgeom.ransac_iterations:
  // must be >= 1"): the key of the field in the daemon's configuration file.
  Status Validate() const;
};

// Preprocess, object isolation (when enabled), PrimGeom, descriptor, kd-tree. Errors from
// preprocessing and isolation pass through.
StatusOr<Representation> Describe(const Cloud& cloud, const PipelineConfig& config);

}  // namespace affordance::core
