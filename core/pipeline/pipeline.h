#pragma once
#include "core/cloud.h"
#include "core/descriptor/shape_descriptor.h"
#include "core/pipeline/large_object_profile.h"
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
  IsolationConfig isolation;         // after preprocessing: the object is cut out of its crop
  LargeObjectProfile large_objects;  // furniture-sized clouds: the settings it names instead
  // Each part's Validate, its message under "pipeline." ("pipeline.primgeom.ransac_iterations:
  // must be >= 1"): the key of the field in the daemon's configuration file.
  Status Validate() const;
};

// The configuration a cloud is described with: `config` with the large-object profile's settings
// when the cloud takes it (large_object_profile.h), and the profile itself resolved (disabled), so
// that describing the returned configuration's output again does not gate twice.
PipelineConfig ConfigFor(const Cloud& cloud, const PipelineConfig& config);

// The points a cloud is described from: the surface split of an organized crop when enabled
// (surface_split.h), then preprocessing. `config` as ConfigFor returns it.
StatusOr<Points> PrepareObjectPoints(const Cloud& cloud, const PipelineConfig& config);

// ConfigFor, then preprocess, object isolation (when enabled), PrimGeom, descriptor, kd-tree.
// Errors from preprocessing and isolation pass through.
StatusOr<Representation> Describe(const Cloud& cloud, const PipelineConfig& config);

}  // namespace affordance::core
