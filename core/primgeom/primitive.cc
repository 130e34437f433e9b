#include "core/primgeom/primitive.h"

namespace affordance::core {

const char* PrimitiveTypeName(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kPlane:
      return "plane";
    case PrimitiveType::kSphere:
      return "sphere";
    case PrimitiveType::kCylinder:
      return "cylinder";
    case PrimitiveType::kCone:
      return "cone";
  }
  return "unknown";
}

float Primitive::radius() const {
  if (type == PrimitiveType::kSphere && coefficients.size() >= 4) return coefficients[3];
  if (type == PrimitiveType::kCylinder && coefficients.size() >= 7) return coefficients[6];
  return 0.f;
}

}  // namespace affordance::core
