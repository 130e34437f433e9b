#include "core/primgeom/shape_model.h"

#include <algorithm>
#include <cmath>

namespace affordance::core::primgeom {

float LineAngle(const Point& a, const Point& b) {
  // acos(x) for x in [0, 1] by Abramowitz & Stegun 4.4.45 (|error| <= 7e-5 rad, i.e. below
  // 1e-5 m after the normal weight): the inlier test's hot spot, ~4x cheaper than std::acos.
  const float x = std::min(1.f, std::abs(a.dot(b)));
  return std::sqrt(1.f - x) * (1.5707288f + x * (-0.2121144f + x * (0.0742610f - 0.0187293f * x)));
}

}  // namespace affordance::core::primgeom
