#include "server/cloud_decode.h"

#include <algorithm>
#include <string>

#include "core/io/cloud_reader.h"

namespace affordance::server {
namespace {

core::Status TooLarge(std::size_t bytes, std::size_t limit) {
  return core::ResourceExhausted("cloud upload of " + std::to_string(bytes) +
                                 " bytes exceeds the limit of " + std::to_string(limit) + " bytes");
}

core::StatusOr<core::Cloud> DecodeRaw(const v1::RawCloud& raw, const Limits& limits) {
  const std::size_t floats = static_cast<std::size_t>(raw.xyz_size());
  if (floats * sizeof(float) > limits.max_cloud_bytes) {
    return TooLarge(floats * sizeof(float), limits.max_cloud_bytes);
  }
  if (floats == 0) return core::InvalidArgument("raw cloud has no points");
  const std::uint64_t width = raw.width();
  const std::uint64_t height = raw.height() == 0 ? 1 : raw.height();
  if (width == 0) return core::InvalidArgument("raw cloud width is 0");
  if (width * height > limits.max_points) {
    return core::ResourceExhausted("raw cloud has " + std::to_string(width * height) +
                                   " points, limit is " + std::to_string(limits.max_points));
  }
  if (width * height * 3 != floats) {
    return core::InvalidArgument(
        "raw cloud: width*height*3 = " + std::to_string(width * height * 3) + " but " +
        std::to_string(floats) + " floats were sent");
  }
  core::Cloud cloud;
  cloud.width = static_cast<std::uint32_t>(width);
  cloud.height = static_cast<std::uint32_t>(height);
  cloud.points.resize(width * height);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    cloud.points[i] = core::Point(raw.xyz(3 * i), raw.xyz(3 * i + 1), raw.xyz(3 * i + 2));
  }
  return cloud;
}

}  // namespace

core::StatusOr<core::Cloud> DecodeCloud(const v1::Cloud& upload, const Limits& limits) {
  switch (upload.data_case()) {
    case v1::Cloud::kFile: {
      const std::string& bytes = upload.file();
      if (bytes.empty()) return core::InvalidArgument("cloud file is empty");
      if (bytes.size() > limits.max_cloud_bytes) {
        return TooLarge(bytes.size(), limits.max_cloud_bytes);
      }
      core::ReadLimits read_limits;
      read_limits.max_points = limits.max_points;
      // Decompressed payloads may legitimately exceed the upload size.
      read_limits.max_bytes = std::max(read_limits.max_bytes, limits.max_cloud_bytes);
      auto cloud = core::ReadCloud(bytes, read_limits);
      // A well-formed file may declare no points (PLY "element vertex 0", PCD "POINTS 0"); the
      // contract is InvalidArgument for an empty cloud, whatever the encoding (fuzz finding).
      if (cloud.ok() && cloud->points.empty()) {
        return core::InvalidArgument("cloud file has no points");
      }
      return cloud;
    }
    case v1::Cloud::kRaw:
      return DecodeRaw(upload.raw(), limits);
    case v1::Cloud::DATA_NOT_SET:
      break;
  }
  return core::InvalidArgument("no cloud given (set cloud.file or cloud.raw)");
}

}  // namespace affordance::server
