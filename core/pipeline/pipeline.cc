#include "core/pipeline/pipeline.h"

namespace affordance::core {

Status PipelineConfig::Validate() const {
  for (const Status& st :
       {preprocess.Validate(), primgeom.Validate(), descriptor.Validate(), isolation.Validate()}) {
    if (!st.ok()) return Status(st.code(), "pipeline." + st.message());
  }
  return Status::Ok();
}

StatusOr<Representation> Describe(const Cloud& cloud, const PipelineConfig& config) {
  Representation rep;
  const IsolationConfig& isolation = config.isolation;
  if (isolation.enabled && isolation.surfaces.enabled && cloud.organized()) {
    AFF_ASSIGN_OR_RETURN(SurfaceSplit split, SplitSurfaces(cloud, isolation.surfaces));
    Cloud object;
    object.points = std::move(split.points);
    object.width = static_cast<std::uint32_t>(object.points.size());
    AFF_ASSIGN_OR_RETURN(rep.cloud, Preprocess(object, config.preprocess));
  } else {
    AFF_ASSIGN_OR_RETURN(rep.cloud, Preprocess(cloud, config.preprocess));
  }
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
