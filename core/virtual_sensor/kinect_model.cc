#include "core/virtual_sensor/kinect_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/capture/depth_to_cloud.h"

namespace affordance::core {
namespace {

// KinectDisparityToMetres: depth = 1 / (raw * kSlope + kOffset).
constexpr double kSlope = -0.0030711016;
constexpr double kOffset = 3.3309495161;
constexpr std::uint16_t kNoReading = 2047;

// Pixels of `render` the projector does not light: the surface point is hidden behind something
// closer to the projector. The projector image is sampled at the 2x2 pixels around the projected
// point; the point is shadowed only when all four are closer by more than a tolerance.
std::vector<bool> ProjectorShadow(const std::vector<PlacedMesh>& scene,
                                  const Eigen::Isometry3f& camera_from_world,
                                  const KinectModelConfig& config, const DepthRender& render) {
  const ImageSize size = render.size;
  std::vector<bool> shadow(render.depth.size(), false);
  if (config.baseline_m == 0) return shadow;
  Eigen::Isometry3f projector_from_camera = Eigen::Isometry3f::Identity();
  projector_from_camera.translation() = Eigen::Vector3f(-config.baseline_m, 0, 0);
  DepthRender projector;
  Rasterize(scene, projector_from_camera * camera_from_world, config.intrinsics, size, &projector);
  const CameraIntrinsics& k = config.intrinsics;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const std::size_t i = std::size_t(v) * size.width + u;
      const float z = render.depth[i];
      if (!std::isfinite(z)) continue;
      const float x = (u - k.cx) * z / k.fx - config.baseline_m;
      const float y = (v - k.cy) * z / k.fy;
      const float pu = k.fx * x / z + k.cx, pv = k.fy * y / z + k.cy;
      const int u0 = static_cast<int>(std::floor(pu)), v0 = static_cast<int>(std::floor(pv));
      const float tolerance = 0.005f + 0.01f * z;
      bool lit = false;
      for (int dv = 0; dv <= 1 && !lit; ++dv)
        for (int du = 0; du <= 1 && !lit; ++du) {
          const int uu = u0 + du, vv = v0 + dv;
          if (uu < 0 || vv < 0 || uu >= size.width || vv >= size.height) {
            lit = true;
            break;
          }
          lit = projector.depth[std::size_t(vv) * size.width + uu] >= z - tolerance;
        }
      shadow[i] = !lit;
    }
  }
  return shadow;
}

// A width x height field of unit-variance Gaussian noise, correlated over `correlation` pixels:
// white noise averaged over a correlation x correlation box, rescaled to unit variance.
std::vector<float> CorrelatedNoise(int width, int height, int correlation,
                                   std::normal_distribution<float>& gauss, std::mt19937_64& rng) {
  const int margin = correlation / 2;
  const int w = width + 2 * margin, h = height + 2 * margin;
  std::vector<float> white(std::size_t(w) * h);
  for (float& x : white) x = gauss(rng);
  if (correlation <= 1) return white;
  std::vector<float> rows(std::size_t(width) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < width; ++x) {
      float sum = 0;
      for (int d = 0; d < correlation; ++d) sum += white[std::size_t(y) * w + x + d];
      rows[std::size_t(y) * width + x] = sum;
    }
  std::vector<float> field(std::size_t(width) * height);
  const float scale = 1.f / static_cast<float>(correlation);  // sqrt(1 / correlation^2)
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      float sum = 0;
      for (int d = 0; d < correlation; ++d) sum += rows[std::size_t(y + d) * width + x];
      field[std::size_t(y) * width + x] = sum * scale;
    }
  return field;
}

// Whether a depth edge lies within `reach` pixels of (u, v): a neighbour that far (8 directions)
// has no reading or differs in depth by more than 2 cm. Only there does the blur move readings;
// inside a smooth surface the sensor's matching window sees one surface.
bool NearEdge(const std::vector<float>& depth, ImageSize size, int u, int v, int reach) {
  const float z = depth[std::size_t(v) * size.width + u];
  for (int dv = -reach; dv <= reach; dv += reach)
    for (int du = -reach; du <= reach; du += reach) {
      const int uu = std::clamp(u + du, 0, size.width - 1);
      const int vv = std::clamp(v + dv, 0, size.height - 1);
      const float n = depth[std::size_t(vv) * size.width + uu];
      if (std::isnan(z) || std::isnan(n) || std::abs(n - z) > 0.02f) return true;
    }
  return false;
}

}  // namespace

Status KinectModelConfig::Validate() const {
  if (!(intrinsics.fx > 0 && intrinsics.fy > 0 && std::isfinite(intrinsics.cx) &&
        std::isfinite(intrinsics.cy)))
    return InvalidArgument("virtual Kinect: focal lengths must be positive");
  if (size.width <= 0 || size.height <= 0 || size.width > 4096 || size.height > 4096)
    return InvalidArgument("virtual Kinect: image size must be 1..4096 pixels a side");
  if (!(axial_sigma_at_1m_m >= 0 && axial_sigma_at_1m_m < 0.1f))
    return InvalidArgument("virtual Kinect: axial_sigma_at_1m_m must be in [0, 0.1)");
  if (noise_correlation_px < 1 || noise_correlation_px > 15)
    return InvalidArgument("virtual Kinect: noise_correlation_px must be in 1..15");
  if (!(lateral_sigma_px >= 0 && lateral_sigma_px <= 5))
    return InvalidArgument("virtual Kinect: lateral_sigma_px must be in [0, 5]");
  if (!(grazing_start_deg >= 0 && grazing_start_deg <= grazing_end_deg && grazing_end_deg <= 90))
    return InvalidArgument("virtual Kinect: need 0 <= grazing_start_deg <= grazing_end_deg <= 90");
  if (!(std::abs(baseline_m) <= 0.5f))
    return InvalidArgument("virtual Kinect: baseline_m must be within 0.5 m");
  // The raw 11-bit model reaches about 9.8 m (raw 1084).
  if (!(min_depth_m > 0 && min_depth_m < max_depth_m && max_depth_m <= 9.5f))
    return InvalidArgument("virtual Kinect: need 0 < min_depth_m < max_depth_m <= 9.5");
  return Status::Ok();
}

float MetresToKinectDisparity(float depth_m) {
  return static_cast<float>((1.0 / depth_m - kOffset) / kSlope);
}

StatusOr<SimulatedFrame> SimulateKinect(const std::vector<PlacedMesh>& scene,
                                        const Eigen::Isometry3f& camera_from_world,
                                        const KinectModelConfig& config, std::uint64_t seed) {
  AFF_RETURN_IF_ERROR(config.Validate());
  for (const PlacedMesh& placed : scene)
    if (placed.mesh == nullptr) return InvalidArgument("virtual Kinect: scene holds no mesh");
  const ImageSize size = config.size;
  const CameraIntrinsics& k = config.intrinsics;
  DepthRender render;
  Rasterize(scene, camera_from_world, k, size, &render);
  const std::vector<bool> shadow = ProjectorShadow(scene, camera_from_world, config, render);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.f, 1.f);
  std::normal_distribution<float> gauss(0.f, 1.f);
  const float cos_start = std::cos(config.grazing_start_deg * static_cast<float>(M_PI) / 180);
  const float cos_end = std::cos(config.grazing_end_deg * static_cast<float>(M_PI) / 180);

  // Which pixels return a reading at all (before the lateral blur moves them about).
  const std::size_t pixels = render.depth.size();
  std::vector<float> depth(pixels, std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const std::size_t i = std::size_t(v) * size.width + u;
      const float z = render.depth[i];
      if (!std::isfinite(z) || shadow[i]) continue;
      const Eigen::Vector3f ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.f);
      const float cos_incidence =
          std::abs(render.face_normal[render.face[i]].dot(ray)) / ray.norm();
      if (cos_incidence < cos_start) {
        const float keep =
            cos_start > cos_end ? (cos_incidence - cos_end) / (cos_start - cos_end) : 0.f;
        if (uniform(rng) >= keep) continue;
      }
      depth[i] = z;
    }
  }

  SimulatedFrame out;
  out.frame.width = static_cast<std::uint32_t>(size.width);
  out.frame.height = static_cast<std::uint32_t>(size.height);
  out.frame.encoding = DepthEncoding::kKinectDisparity11Bit;
  out.frame.intrinsics = k;
  out.frame.depth.assign(pixels, kNoReading);
  out.id.assign(pixels, 0);
  const float disparity_sigma = config.axial_sigma_at_1m_m / static_cast<float>(-kSlope);
  // Lateral blur: each reading comes from a neighbour; only pixels within reach of a surface
  // can receive one.
  const int reach = static_cast<int>(std::ceil(3 * config.lateral_sigma_px));
  int umin = size.width, umax = -1, vmin = size.height, vmax = -1;
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u)
      if (!std::isnan(depth[std::size_t(v) * size.width + u])) {
        umin = std::min(umin, u), umax = std::max(umax, u);
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
      }
  const float deepest = MetresToKinectDisparity(config.max_depth_m);
  const int u_first = std::max(0, umin - reach), u_last = std::min(size.width - 1, umax + reach);
  const int v_first = std::max(0, vmin - reach), v_last = std::min(size.height - 1, vmax + reach);
  const std::vector<float> noise = u_first > u_last
                                       ? std::vector<float>{}
                                       : CorrelatedNoise(u_last - u_first + 1, v_last - v_first + 1,
                                                         config.noise_correlation_px, gauss, rng);
  for (int v = v_first; v <= v_last; ++v) {
    for (int u = u_first; u <= u_last; ++u) {
      int su = u, sv = v;
      if (config.lateral_sigma_px > 0 && NearEdge(depth, size, u, v, reach)) {
        su = std::clamp(u + static_cast<int>(std::lround(config.lateral_sigma_px * gauss(rng))), 0,
                        size.width - 1);
        sv = std::clamp(v + static_cast<int>(std::lround(config.lateral_sigma_px * gauss(rng))), 0,
                        size.height - 1);
      }
      const std::size_t source = std::size_t(sv) * size.width + su;
      const float z = depth[source];
      if (std::isnan(z) || z < config.min_depth_m || z > config.max_depth_m) continue;
      // Axial noise, then the integer disparity the sensor reports.
      const float n = noise[std::size_t(v - v_first) * (u_last - u_first + 1) + (u - u_first)];
      const float disparity = std::round(MetresToKinectDisparity(z) + disparity_sigma * n);
      if (!(disparity >= 0 && disparity <= deepest)) continue;
      const std::size_t i = std::size_t(v) * size.width + u;
      out.frame.depth[i] = static_cast<std::uint16_t>(std::lround(disparity));
      out.id[i] = render.face_id[render.face[source]];
    }
  }
  return out;
}

StatusOr<Cloud> SimulatedCloud(const SimulatedFrame& simulated, const KinectModelConfig& config) {
  AFF_ASSIGN_OR_RETURN(Cloud cloud, DepthToCloud(simulated.frame, config.intrinsics));
  cloud.label = simulated.id;
  return cloud;
}

}  // namespace affordance::core
