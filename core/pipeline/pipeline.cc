#include "core/pipeline/pipeline.h"

namespace affordance::core {

Status PipelineConfig::Validate() const {
  for (const Status& st : {preprocess.Validate(), primgeom.Validate(), descriptor.Validate(),
                           isolation.Validate(), large_objects.Validate()}) {
    if (!st.ok()) return Status(st.code(), "pipeline." + st.message());
  }
  return Status::Ok();
}

PipelineConfig ConfigFor(const Cloud& cloud, const PipelineConfig& config) {
  PipelineConfig resolved = config;
  resolved.large_objects.enabled = false;
  if (!TakesLargeObjectProfile(cloud, config.large_objects)) return resolved;
  const LargeObjectProfile& large = config.large_objects;
  resolved.preprocess.voxel_leaf_m = large.voxel_leaf_m;
  resolved.isolation.max_background_planes = large.max_background_planes;
  resolved.isolation.surfaces.enabled = large.surface_split;
  resolved.isolation.surfaces.box_margin_m = large.crop_box_margin_m;
  resolved.descriptor.absolute_size = large.absolute_size;
  return resolved;
}

StatusOr<Points> PrepareObjectPoints(const Cloud& cloud, const PipelineConfig& config) {
  const IsolationConfig& isolation = config.isolation;
  if (!(isolation.enabled && isolation.surfaces.enabled && cloud.organized()))
    return Preprocess(cloud, config.preprocess);
  AFF_ASSIGN_OR_RETURN(SurfaceSplit split, SplitSurfaces(cloud, isolation.surfaces));
  Cloud object;
  object.points = std::move(split.points);
  object.width = static_cast<std::uint32_t>(object.points.size());
  return Preprocess(object, config.preprocess);
}

StatusOr<Representation> Describe(const Cloud& cloud, const PipelineConfig& given) {
  const PipelineConfig config = ConfigFor(cloud, given);
  Representation rep;
  AFF_ASSIGN_OR_RETURN(rep.cloud, PrepareObjectPoints(cloud, config));
  if (config.isolation.enabled) {
    AFF_ASSIGN_OR_RETURN(IsolatedObject object, IsolateObject(rep.cloud, config.isolation));
    rep.cloud = std::move(object.points);
  }
  AFF_ASSIGN_OR_RETURN(rep.primitives, ComputePrimGeom(rep.cloud, config.primgeom));
  rep.descriptor = ComputeShapeDescriptor(rep.cloud, config.descriptor);
  if (rep.descriptor.empty()) return InvalidArgument("too few points for a shape descriptor");
  rep.BuildIndex();
  return rep;
}

}  // namespace affordance::core
