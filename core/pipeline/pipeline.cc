#include "core/pipeline/pipeline.h"

namespace affordance::core {

StatusOr<Representation> Describe(const Cloud& cloud, const PipelineConfig& config) {
  StatusOr<Points> points = Preprocess(cloud, config.preprocess);
  if (!points.ok()) return points.status();
  Representation rep;
  rep.cloud = std::move(points).value();
  if (config.isolation.enabled) {
    StatusOr<IsolatedObject> object = IsolateObject(rep.cloud, config.isolation);
    if (!object.ok()) return object.status();
    rep.cloud = std::move(object->points);
  }
  StatusOr<std::vector<Primitive>> primitives = ComputePrimGeom(rep.cloud, config.primgeom);
  if (!primitives.ok()) return primitives.status();
  rep.primitives = std::move(primitives).value();
  rep.descriptor = ComputeShapeDescriptor(rep.cloud, config.descriptor);
  if (rep.descriptor.empty()) return InvalidArgument("too few points for a shape descriptor");
  rep.BuildIndex();
  return rep;
}

}  // namespace affordance::core
