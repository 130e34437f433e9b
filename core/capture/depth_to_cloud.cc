#include "core/capture/depth_to_cloud.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace affordance::core {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::uint16_t kNoDisparity = 2047;

Status CheckIntrinsics(const CameraIntrinsics& k) {
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0 && k.fy > 0) ||
      !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    return InvalidArgument("camera intrinsics need finite positive focal lengths");
  }
  return Status::Ok();
}

Status CheckFrame(const DepthFrame& frame) {
  const std::size_t pixels = std::size_t{frame.width} * frame.height;
  if (frame.width == 0 || frame.height == 0) return InvalidArgument("depth frame is empty");
  if (frame.depth.size() != pixels) {
    return InvalidArgument("depth frame holds " + std::to_string(frame.depth.size()) +
                           " values for " + std::to_string(frame.width) + "x" +
                           std::to_string(frame.height) + " pixels");
  }
  if (!frame.rgb.empty() && frame.rgb.size() != 3 * pixels) {
    return InvalidArgument("colour image size does not match the depth frame");
  }
  return Status::Ok();
}

std::vector<std::uint32_t> PackRgb(const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint32_t> packed(rgb.size() / 3);
  for (std::size_t i = 0; i < packed.size(); ++i) {
    packed[i] = (std::uint32_t{rgb[3 * i]} << 16) | (std::uint32_t{rgb[3 * i + 1]} << 8) |
                std::uint32_t{rgb[3 * i + 2]};
  }
  return packed;
}

// Organized back-projection of a metric depth image (NaN = invalid).
Cloud BackProject(const std::vector<float>& depth_m, std::uint32_t width, std::uint32_t height,
                  const CameraIntrinsics& k) {
  Cloud cloud;
  cloud.width = width;
  cloud.height = height;
  cloud.points.resize(depth_m.size());
  // (u - cx) / fx per column and (v - cy) / fy per row, once: no division per pixel.
  std::vector<float> x_per_z(width);
  for (std::uint32_t u = 0; u < width; ++u) x_per_z[u] = (static_cast<float>(u) - k.cx) / k.fx;
  for (std::uint32_t v = 0; v < height; ++v) {
    const float y_per_z = (static_cast<float>(v) - k.cy) / k.fy;
    for (std::uint32_t u = 0; u < width; ++u) {
      const std::size_t i = std::size_t{v} * width + u;
      const float z = depth_m[i];
      cloud.points[i] =
          std::isnan(z) ? Point::Constant(kNaN) : Point(x_per_z[u] * z, y_per_z * z, z);
    }
  }
  return cloud;
}

}  // namespace

float KinectDisparityToMetres(std::uint16_t raw) {
  if (raw >= kNoDisparity) return kNaN;
  const double inverse = raw * -0.0030711016 + 3.3309495161;
  if (inverse <= 0) return kNaN;
  return static_cast<float>(1.0 / inverse);
}

float DepthToMetres(std::uint16_t value, DepthEncoding encoding) {
  switch (encoding) {
    case DepthEncoding::kKinectDisparity11Bit:
      return KinectDisparityToMetres(value);
    case DepthEncoding::kMillimetres:
      return value == 0 ? kNaN : static_cast<float>(value) / 1000.0f;
  }
  return kNaN;
}

StatusOr<Cloud> DepthToCloud(const DepthFrame& frame, const CameraIntrinsics& intrinsics) {
  AFF_RETURN_IF_ERROR(CheckIntrinsics(intrinsics));
  AFF_RETURN_IF_ERROR(CheckFrame(frame));
  std::vector<float> depth_m(frame.depth.size());
  if (frame.encoding == DepthEncoding::kKinectDisparity11Bit) {
    // Every raw value's depth, computed once (KinectDisparityToMetres itself, so identical).
    static const std::vector<float> kMetres = [] {
      std::vector<float> table(kNoDisparity + 1);
      for (std::uint16_t raw = 0; raw <= kNoDisparity; ++raw)
        table[raw] = KinectDisparityToMetres(raw);
      return table;
    }();
    for (std::size_t i = 0; i < depth_m.size(); ++i)
      depth_m[i] = kMetres[std::min<std::uint16_t>(frame.depth[i], kNoDisparity)];
  } else {
    for (std::size_t i = 0; i < depth_m.size(); ++i)
      depth_m[i] = DepthToMetres(frame.depth[i], frame.encoding);
  }
  Cloud cloud = BackProject(depth_m, frame.width, frame.height, intrinsics);
  if (!frame.rgb.empty()) cloud.rgb = PackRgb(frame.rgb);
  return cloud;
}

StatusOr<Cloud> DepthToCloudAveraged(const std::vector<DepthFrame>& frames,
                                     const CameraIntrinsics& intrinsics,
                                     const AveragingOptions& options) {
  AFF_RETURN_IF_ERROR(CheckIntrinsics(intrinsics));
  if (frames.empty()) return InvalidArgument("no frames to average");
  if (!(options.min_valid_fraction > 0 && options.min_valid_fraction <= 1)) {
    return InvalidArgument("min_valid_fraction must be in (0, 1]");
  }
  const DepthFrame& first = frames.front();
  for (const DepthFrame& frame : frames) {
    AFF_RETURN_IF_ERROR(CheckFrame(frame));
    if (frame.width != first.width || frame.height != first.height) {
      return InvalidArgument("frames to average differ in size");
    }
  }
  const std::size_t pixels = first.depth.size();
  std::vector<double> sum(pixels, 0.0);
  std::vector<int> count(pixels, 0);
  for (const DepthFrame& frame : frames) {
    for (std::size_t i = 0; i < pixels; ++i) {
      const float z = DepthToMetres(frame.depth[i], frame.encoding);
      if (std::isnan(z)) continue;
      sum[i] += z;
      ++count[i];
    }
  }
  const double needed = options.min_valid_fraction * static_cast<double>(frames.size());
  std::vector<float> depth_m(pixels, kNaN);
  for (std::size_t i = 0; i < pixels; ++i) {
    if (count[i] > 0 && count[i] >= needed - 1e-9) {
      depth_m[i] = static_cast<float>(sum[i] / count[i]);
    }
  }
  Cloud cloud = BackProject(depth_m, first.width, first.height, intrinsics);
  for (auto it = frames.rbegin(); it != frames.rend(); ++it) {
    if (!it->rgb.empty()) {
      cloud.rgb = PackRgb(it->rgb);
      break;
    }
  }
  return cloud;
}

StatusOr<std::vector<DepthFrame>> GrabFrames(FrameSource& source, int count,
                                             std::chrono::milliseconds timeout) {
  if (count <= 0) return InvalidArgument("frame count must be positive");
  std::vector<DepthFrame> frames;
  frames.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    AFF_ASSIGN_OR_RETURN(DepthFrame frame, source.Next(timeout));
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace affordance::core
