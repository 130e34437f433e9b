#include "core/virtual_sensor/tof_model.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/virtual_sensor/sensor_render.h"

namespace affordance::core {

Status TofModelConfig::Validate() const {
  if (!(intrinsics.fx > 0 && intrinsics.fy > 0 && std::isfinite(intrinsics.cx) &&
        std::isfinite(intrinsics.cy)))
    return InvalidArgument("virtual ToF: focal lengths must be positive");
  if (size.width <= 0 || size.height <= 0 || size.width > 4096 || size.height > 4096)
    return InvalidArgument("virtual ToF: image size must be 1..4096 pixels a side");
  if (!(sigma_base_m >= 0 && sigma_base_m < 0.1f && sigma_per_metre >= 0 && sigma_per_metre < 0.1f))
    return InvalidArgument("virtual ToF: sigma_base_m and sigma_per_metre must be in [0, 0.1)");
  if (!(dropout >= 0 && dropout < 1))
    return InvalidArgument("virtual ToF: dropout must be in [0, 1)");
  if (!(flying_edge_m > 0 && flying_probability >= 0 && flying_probability <= 1))
    return InvalidArgument("virtual ToF: need flying_edge_m > 0, flying_probability in [0, 1]");
  if (!(grazing_start_deg >= 0 && grazing_start_deg <= grazing_end_deg && grazing_end_deg <= 90))
    return InvalidArgument("virtual ToF: need 0 <= grazing_start_deg <= grazing_end_deg <= 90");
  // Whole millimetres in 16 bits.
  if (!(min_depth_m > 0 && min_depth_m < max_depth_m && max_depth_m <= 65.f))
    return InvalidArgument("virtual ToF: need 0 < min_depth_m < max_depth_m <= 65");
  return Status::Ok();
}

StatusOr<SimulatedFrame> SimulateTof(const std::vector<PlacedMesh>& scene,
                                     const Eigen::Isometry3f& camera_from_world,
                                     const TofModelConfig& config, std::uint64_t seed) {
  AFF_RETURN_IF_ERROR(config.Validate());
  const ImageSize size = config.size;
  const CameraIntrinsics& k = config.intrinsics;
  DepthRender render;
  AFF_RETURN_IF_ERROR(RenderForSensor(scene, camera_from_world, k, size, "virtual ToF", &render));

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.f, 1.f);
  std::normal_distribution<float> gauss(0.f, 1.f);
  const GrazingDropout grazing(config.grazing_start_deg, config.grazing_end_deg);

  SimulatedFrame out;
  out.frame.width = static_cast<std::uint32_t>(size.width);
  out.frame.height = static_cast<std::uint32_t>(size.height);
  out.frame.encoding = DepthEncoding::kMillimetres;
  out.frame.intrinsics = k;
  out.frame.depth.assign(render.depth.size(), 0);
  out.id.assign(render.depth.size(), 0);
  const int offsets[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const std::size_t i = std::size_t(v) * size.width + u;
      float z = render.depth[i];
      if (!std::isfinite(z)) continue;
      if (!grazing.Returns(render, k, u, v, i, rng, uniform)) continue;
      if (uniform(rng) < config.dropout) continue;
      // The deepest 4-neighbour across an edge (nothing hit counts as no edge: no return mixes).
      float behind = z;
      for (const auto& d : offsets) {
        const int uu = u + d[0], vv = v + d[1];
        if (uu < 0 || vv < 0 || uu >= size.width || vv >= size.height) continue;
        const float n = render.depth[std::size_t(vv) * size.width + uu];
        if (std::isfinite(n) && n > behind) behind = n;
      }
      if (behind - z > config.flying_edge_m && uniform(rng) < config.flying_probability)
        z += (behind - z) * uniform(rng);
      z += (config.sigma_base_m + config.sigma_per_metre * z) * gauss(rng);
      if (!(z >= config.min_depth_m && z <= config.max_depth_m)) continue;
      out.frame.depth[i] = static_cast<std::uint16_t>(std::lround(z * 1000.f));
      out.id[i] = render.face_id[render.face[i]];
    }
  }
  return out;
}

}  // namespace affordance::core
