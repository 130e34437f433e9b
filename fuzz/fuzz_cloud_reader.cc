// libFuzzer target: ReadCloud on arbitrary bytes must either fail with InvalidArgument or
// ResourceExhausted and a message, or return a self-consistent cloud that survives
// WritePcd -> ReadPcd unchanged in all three encodings. Any other outcome aborts (a finding).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"

namespace {

using affordance::core::Cloud;
using affordance::core::PcdEncoding;
using affordance::core::StatusCode;

void Check(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz_cloud_reader: invariant violated: %s\n", what);
    std::abort();
  }
}

bool SameFloat(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool SameCloud(const Cloud& a, const Cloud& b) {
  if (a.width != b.width || a.height != b.height || a.points.size() != b.points.size() ||
      a.rgb != b.rgb || a.label != b.label) {
    return false;
  }
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!SameFloat(a.points[i][k], b.points[i][k])) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  affordance::core::ReadLimits limits;
  limits.max_points = 1 << 16;  // small limits keep each execution fast
  limits.max_bytes = 1 << 22;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto cloud = affordance::core::ReadCloud(bytes, limits);
  if (!cloud.ok()) {
    const StatusCode code = cloud.status().code();
    Check(code == StatusCode::kInvalidArgument || code == StatusCode::kResourceExhausted,
          "rejection code is InvalidArgument or ResourceExhausted");
    Check(!cloud.status().message().empty(), "rejection has a message");
    return 0;
  }
  Check(cloud->points.size() == std::size_t{cloud->width} * cloud->height,
        "points == width * height");
  Check(cloud->height >= 1, "height >= 1");
  Check(cloud->rgb.empty() || cloud->rgb.size() == cloud->points.size(), "rgb per point");
  Check(cloud->label.empty() || cloud->label.size() == cloud->points.size(), "label per point");
  for (std::uint32_t rgb : cloud->rgb) Check(rgb <= 0xffffffu, "rgb is 0x00RRGGBB");

  affordance::core::ReadLimits roomy;
  roomy.max_points = limits.max_points;
  roomy.max_bytes = 64u << 20;
  for (PcdEncoding e :
       {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    auto again = affordance::core::ReadPcd(affordance::core::WritePcd(*cloud, e), roomy);
    Check(again.ok(), "WritePcd output reads back");
    Check(SameCloud(*cloud, *again), "round trip preserves the cloud");
  }
  return 0;
}
