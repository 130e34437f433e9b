#include "core/virtual_sensor/kinect_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/capture/depth_to_cloud.h"
#include "core/virtual_sensor/sensor_render.h"

namespace affordance::core {
namespace {

// KinectDisparityToMetres: depth = 1 / (raw * kSlope + kOffset).
constexpr double kSlope = -0.0030711016;
constexpr double kOffset = 3.3309495161;
constexpr std::uint16_t kNoReading = 2047;

// The smallest box of pixels holding every hit of `render` (empty: first > last); the passes
// over the frame below visit only it, in the same row-major order.
struct PixelBox {
  int u_first, u_last, v_first, v_last;
};

PixelBox HitBox(const DepthRender& render) {
  PixelBox box{render.size.width, -1, render.size.height, -1};
  for (int v = render.first_row; v < render.end_row; ++v) {
    const std::int32_t* row = render.face.data() + std::size_t(v) * render.size.width;
    int u = render.first_column;
    while (u < render.end_column && row[u] < 0) ++u;
    if (u == render.end_column) continue;
    int last = render.end_column - 1;
    while (row[last] < 0) --last;
    box.u_first = std::min(box.u_first, u), box.u_last = std::max(box.u_last, last);
    box.v_first = std::min(box.v_first, v), box.v_last = v;
  }
  return box;
}

// MetresToKinectDisparity, visible to the per-pixel loop below (the same expression, so the
// same values).
inline float ToDisparity(float depth_m) {
  return static_cast<float>((1.0 / depth_m - kOffset) / kSlope);
}

// std::round (halves away from zero) for |x| < 2^31 without the library call: the truncation is
// exact and so is x minus it.
inline float RoundHalfAway(float x) {
  const float t = static_cast<float>(static_cast<std::int32_t>(x));
  const float d = x - t;
  return d >= 0.5f ? t + 1 : d <= -0.5f ? t - 1 : t;
}

// Pixels of `render` the projector does not light: the surface point is hidden from the
// projector behind something closer to it. The projector is displaced along the camera's x axis
// alone, so the geometry is rectified: a point at column u and depth z lies on the projector's
// ray through column p(u) = u - fx b / z of the same row, and a point is hidden exactly when a
// point on its projector side of the row (right of it for b > 0) has a projector column at or
// beyond its own (the occluder's ray passes in front of it). One scan per row, keeping the
// extreme projector column seen so far, with `kShadowSlackPx` of slack (noise-free surfaces
// slanted towards the projector keep their light). Occluders outside the camera's image are not
// seen.
void ProjectorShadow(const KinectModelConfig& config, const DepthRender& render,
                     const PixelBox& hits, std::vector<bool>* shadow_out) {
  constexpr float kShadowSlackPx = 0.5f;
  const ImageSize size = render.size;
  std::vector<bool>& shadow = *shadow_out;
  shadow.assign(render.depth.size(), false);
  if (config.baseline_m == 0) return;
  const float disparity_scale = config.intrinsics.fx * config.baseline_m;
  // b > 0: scan from the right, p must not exceed the least p to the right; b < 0: mirrored.
  const float sign = config.baseline_m > 0 ? 1.f : -1.f;
  const int columns = hits.u_last - hits.u_first + 1;
  for (int v = hits.v_first; v <= hits.v_last; ++v) {
    const std::size_t row = std::size_t(v) * size.width;
    float extreme = std::numeric_limits<float>::infinity();
    for (int step = 0; step < columns; ++step) {
      const int u = config.baseline_m > 0 ? hits.u_last - step : hits.u_first + step;
      const float z = render.depth[row + u];
      if (!std::isfinite(z)) continue;
      const float p = sign * (u - disparity_scale / z);
      if (p > extreme + kShadowSlackPx) shadow[row + u] = true;
      extreme = std::min(extreme, p);
    }
  }
}

// A width x height field of unit-variance Gaussian noise, correlated over `correlation` pixels:
// white noise summed over a correlation x correlation box (running sums along rows, then
// columns), rescaled to unit variance. From a box of 9 or more pixels the white noise is uniform
// (unit variance, two values per 64-bit draw): the box sum of n independent uniforms is Gaussian
// to within an excess kurtosis of -1.2 / n (central limit theorem), at a fraction of the cost of
// drawing Gaussians. Below that, and for independent pixels, it is drawn Gaussian.
// `field` receives the result; `white`, `ring` and `sum` are scratch (all resized here).
void CorrelatedNoise(int width, int height, int correlation, std::normal_distribution<float>& gauss,
                     std::mt19937_64& rng, std::vector<float>* field_out,
                     std::vector<float>* white_out, std::vector<float>* ring_out,
                     std::vector<float>* sum_out) {
  const int margin = correlation / 2;
  const int w = width + 2 * margin, h = height + 2 * margin;
  // One row of white noise at a time.
  std::vector<float>& white = *white_out;
  white.resize(w);
  auto draw_row = [&] {
    if (correlation * correlation < 9) {
      for (float& x : white) x = gauss(rng);
      return;
    }
    constexpr float kHalfWidth = 1.7320508f;  // uniform on [-sqrt 3, sqrt 3]: unit variance
    constexpr float kScale = 2 * kHalfWidth / 4294967296.f;
    int i = 0;
    for (; i + 1 < w; i += 2) {
      const std::uint64_t bits = rng();
      white[i] = static_cast<float>(bits & 0xffffffffu) * kScale - kHalfWidth;
      white[i + 1] = static_cast<float>(bits >> 32) * kScale - kHalfWidth;
    }
    if (i < w) white[i] = static_cast<float>(rng() & 0xffffffffu) * kScale - kHalfWidth;
  };
  std::vector<float>& field = *field_out;
  field.resize(std::size_t(width) * height);
  if (correlation <= 1) {
    for (int y = 0; y < height; ++y) {
      draw_row();
      std::copy(white.begin(), white.end(), field.begin() + std::size_t(y) * width);
    }
    return;
  }
  // Horizontal box sums of the last `correlation` rows (a ring), and their vertical sum. Every
  // ring row is written before it is read.
  std::vector<float>& ring = *ring_out;
  std::vector<float>& sum = *sum_out;
  ring.resize(std::size_t(correlation) * width);
  sum.assign(width, 0.f);
  const float scale = 1.f / static_cast<float>(correlation);  // sqrt(1 / correlation^2)
  for (int y = 0; y < h; ++y) {
    draw_row();
    float* row = ring.data() + std::size_t(y % correlation) * width;
    if (y >= correlation)
      for (int x = 0; x < width; ++x) sum[x] -= row[x];  // the row leaving the box
    float run = 0;
    for (int d = 0; d < correlation; ++d) run += white[d];
    row[0] = run;
    for (int x = 1; x < width; ++x) row[x] = run += white[x + correlation - 1] - white[x - 1];
    for (int x = 0; x < width; ++x) sum[x] += row[x];
    if (y + 1 >= correlation && y + 1 - correlation < height) {
      float* out = field.data() + std::size_t(y + 1 - correlation) * width;
      for (int x = 0; x < width; ++x) out[x] = sum[x] * scale;
    }
  }
}

// lround(sigma * g) for a standard Gaussian g, drawn from 32 random bits: the integer offsets'
// probabilities (differences of the normal CDF at the half-integers) summed into a table once,
// then one look-up per draw. Offsets beyond +-kSpan (probability below 1e-9 for sigma <= 1.2)
// are folded into the outermost ones.
class RoundedGaussian {
 public:
  static constexpr int kSpan = 8;
  explicit RoundedGaussian(float sigma) {
    for (int k = -kSpan; k < kSpan; ++k) {
      const double upper = sigma > 0 ? 0.5 * std::erfc(-(k + 0.5) / (sigma * M_SQRT2)) : 1.0;
      cumulative_[k + kSpan] = static_cast<std::uint64_t>(upper * 4294967296.0);
    }
    cumulative_[2 * kSpan] = std::uint64_t{1} << 32;
  }
  int Draw(std::uint32_t bits) const {
    int k = 0;
    while (bits >= cumulative_[k]) ++k;
    return k - kSpan;
  }

 private:
  std::uint64_t cumulative_[2 * kSpan + 1];
};

// Whether a depth edge lies within `reach` pixels of (u, v): a neighbour that far (8 directions)
// has no reading or differs in depth by more than 2 cm. Only there does the blur move readings;
// inside a smooth surface the sensor's matching window sees one surface.
bool NearEdge(const std::vector<float>& depth, ImageSize size, int u, int v, int reach) {
  const float* centre = depth.data() + std::size_t(v) * size.width + u;
  const float z = *centre;
  if (std::isnan(z)) return true;
  // A neighbour without a reading (NaN) fails the comparison too.
  if (u >= reach && v >= reach && u + reach < size.width && v + reach < size.height) {
    const std::ptrdiff_t row = std::ptrdiff_t(reach) * size.width;
    for (const std::ptrdiff_t offset : {-row - reach, -row, -row + reach, std::ptrdiff_t(-reach),
                                        std::ptrdiff_t(reach), row - reach, row, row + reach})
      if (!(std::abs(centre[offset] - z) <= 0.02f)) return true;
    return false;
  }
  for (int dv = -reach; dv <= reach; dv += reach)
    for (int du = -reach; du <= reach; du += reach) {
      const int uu = std::clamp(u + du, 0, size.width - 1);
      const int vv = std::clamp(v + dv, 0, size.height - 1);
      if (!(std::abs(depth[std::size_t(vv) * size.width + uu] - z) <= 0.02f)) return true;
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

float MetresToKinectDisparity(float depth_m) { return ToDisparity(depth_m); }

Status VirtualKinect::Simulate(const std::vector<PlacedMesh>& scene,
                               const Eigen::Isometry3f& camera_from_world, std::uint64_t seed,
                               SimulatedFrame* out) {
  const KinectModelConfig& config = config_;
  AFF_RETURN_IF_ERROR(config.Validate());
  const ImageSize size = config.size;
  const CameraIntrinsics& k = config.intrinsics;
  DepthRender& render = render_;
  AFF_RETURN_IF_ERROR(
      RenderForSensor(scene, camera_from_world, k, size, "virtual Kinect", &render));
  const PixelBox hits = HitBox(render);
  ProjectorShadow(config, render, hits, &shadow_);
  const std::vector<bool>& shadow = shadow_;

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.f, 1.f);
  std::normal_distribution<float> gauss(0.f, 1.f);
  const GrazingDropout grazing(config.grazing_start_deg, config.grazing_end_deg);

  // Which pixels return a reading at all (before the lateral blur moves them about).
  const std::size_t pixels = render.depth.size();
  // Lateral blur: each reading comes from a neighbour a RoundedGaussian offset away; only pixels
  // within reach of a surface can receive one.
  const int reach = static_cast<int>(std::ceil(3 * config.lateral_sigma_px));
  // `depth` is read within the hits, the edge test's reach around the pixels within reach of
  // them, and the blur's offsets from those: only that region is reset.
  std::vector<float>& depth = depth_;
  depth.resize(pixels);
  const int margin = 2 * reach + RoundedGaussian::kSpan;
  if (hits.u_first <= hits.u_last)
    for (int v = std::max(0, hits.v_first - margin);
         v <= std::min(size.height - 1, hits.v_last + margin); ++v) {
      float* row = depth.data() + std::size_t(v) * size.width;
      std::fill(row + std::max(0, hits.u_first - margin),
                row + std::min(size.width - 1, hits.u_last + margin) + 1,
                std::numeric_limits<float>::quiet_NaN());
    }
  for (int v = hits.v_first; v <= hits.v_last; ++v) {
    for (int u = hits.u_first; u <= hits.u_last; ++u) {
      const std::size_t i = std::size_t(v) * size.width + u;
      const float z = render.depth[i];
      if (!std::isfinite(z) || shadow[i]) continue;
      if (!grazing.Returns(render, k, u, v, i, rng, uniform)) continue;
      depth[i] = z;
    }
  }

  out->frame.width = static_cast<std::uint32_t>(size.width);
  out->frame.height = static_cast<std::uint32_t>(size.height);
  out->frame.encoding = DepthEncoding::kKinectDisparity11Bit;
  out->frame.intrinsics = k;
  out->frame.depth.assign(pixels, kNoReading);
  out->frame.rgb.clear();
  out->frame.timestamp_us = 0;
  out->frame.device_timestamp = 0;
  out->id.assign(pixels, 0);
  const float disparity_sigma = config.axial_sigma_at_1m_m / static_cast<float>(-kSlope);
  int umin = size.width, umax = -1, vmin = size.height, vmax = -1;
  for (int v = hits.v_first; v <= hits.v_last; ++v)
    for (int u = hits.u_first; u <= hits.u_last; ++u)
      if (!std::isnan(depth[std::size_t(v) * size.width + u])) {
        umin = std::min(umin, u), umax = std::max(umax, u);
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
      }
  const RoundedGaussian offset(config.lateral_sigma_px);
  const float deepest = MetresToKinectDisparity(config.max_depth_m);
  const int u_first = std::max(0, umin - reach), u_last = std::min(size.width - 1, umax + reach);
  const int v_first = std::max(0, vmin - reach), v_last = std::min(size.height - 1, vmax + reach);
  if (u_first <= u_last)
    CorrelatedNoise(u_last - u_first + 1, v_last - v_first + 1, config.noise_correlation_px, gauss,
                    rng, &noise_, &white_, &ring_, &sum_);
  const std::vector<float>& noise = noise_;
  const bool any = u_first <= u_last && v_first <= v_last;
  out->first_column = any ? u_first : 0, out->end_column = any ? u_last + 1 : 0;
  out->first_row = any ? v_first : 0, out->end_row = any ? v_last + 1 : 0;
  for (int v = v_first; v <= v_last; ++v) {
    for (int u = u_first; u <= u_last; ++u) {
      int su = u, sv = v;
      if (config.lateral_sigma_px > 0 && NearEdge(depth, size, u, v, reach)) {
        const std::uint64_t bits = rng();
        su = std::clamp(u + offset.Draw(static_cast<std::uint32_t>(bits)), 0, size.width - 1);
        sv =
            std::clamp(v + offset.Draw(static_cast<std::uint32_t>(bits >> 32)), 0, size.height - 1);
      }
      const std::size_t source = std::size_t(sv) * size.width + su;
      const float z = depth[source];
      if (std::isnan(z) || z < config.min_depth_m || z > config.max_depth_m) continue;
      // Axial noise, then the integer disparity the sensor reports.
      const float n = noise[std::size_t(v - v_first) * (u_last - u_first + 1) + (u - u_first)];
      const float disparity = RoundHalfAway(ToDisparity(z) + disparity_sigma * n);
      if (!(disparity >= 0 && disparity <= deepest)) continue;
      const std::size_t i = std::size_t(v) * size.width + u;
      out->frame.depth[i] = static_cast<std::uint16_t>(disparity);  // an integer in range
      out->id[i] = render.face_id[render.face[source]];
    }
  }
  return Status::Ok();
}

StatusOr<SimulatedFrame> SimulateKinect(const std::vector<PlacedMesh>& scene,
                                        const Eigen::Isometry3f& camera_from_world,
                                        const KinectModelConfig& config, std::uint64_t seed) {
  VirtualKinect kinect(config);
  SimulatedFrame out;
  AFF_RETURN_IF_ERROR(kinect.Simulate(scene, camera_from_world, seed, &out));
  return out;
}

StatusOr<Cloud> SimulatedCloud(const SimulatedFrame& simulated, const KinectModelConfig& config) {
  AFF_ASSIGN_OR_RETURN(Cloud cloud, DepthToCloud(simulated.frame, config.intrinsics));
  cloud.label = simulated.id;
  return cloud;
}

Status SimulatedMeshPoints(const SimulatedFrame& simulated, const KinectModelConfig& config,
                           std::uint32_t id, Points* out) {
  const DepthFrame& frame = simulated.frame;
  const CameraIntrinsics& k = config.intrinsics;
  if (frame.encoding != DepthEncoding::kKinectDisparity11Bit ||
      simulated.id.size() != std::size_t{frame.width} * frame.height ||
      frame.depth.size() != simulated.id.size())
    return InvalidArgument("virtual Kinect: not a simulated frame");
  out->clear();
  const std::uint32_t end_row = std::min(frame.height, simulated.end_row);
  const std::uint32_t end_column = std::min(frame.width, simulated.end_column);
  for (std::uint32_t v = simulated.first_row; v < end_row; ++v) {
    const float y_per_z = (static_cast<float>(v) - k.cy) / k.fy;
    for (std::uint32_t u = simulated.first_column; u < end_column; ++u) {
      const std::size_t i = std::size_t{v} * frame.width + u;
      if (simulated.id[i] != id) continue;
      // DepthToCloud's depth and back-projection, so the same values.
      const float z = KinectDisparityToMetres(frame.depth[i]);
      if (std::isnan(z)) continue;
      const float x_per_z = (static_cast<float>(u) - k.cx) / k.fx;
      out->emplace_back(x_per_z * z, y_per_z * z, z);
    }
  }
  return Status::Ok();
}

}  // namespace affordance::core
