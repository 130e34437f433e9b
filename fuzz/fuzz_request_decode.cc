// libFuzzer target: a hostile Classify or Teach request, as the daemon receives it. The bytes are
// parsed as affordance.v1.ClassifyRequest, else as affordance.v1.TeachRequest (Protobuf, as gRPC
// does); the cloud goes through the daemon's own decoding (server::DecodeCloud with the daemon's
// default limits) and then the core pipeline's input limits (core::Preprocess, the first stage
// of every Classify and Teach, with the default configuration and, on small clouds, with outlier
// removal and a crop box). Either stage may refuse the input, but only with InvalidArgument or
// ResourceExhausted and a message; what it accepts must be self-consistent and within the
// limits. Any other outcome aborts (a finding), as does any ASan/UBSan report.
#include <google/protobuf/stubs/logging.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "affordance/v1/affordance.pb.h"
#include "config/daemon_config.h"
#include "core/preprocess/preprocess.h"
#include "server/cloud_decode.h"

namespace {

using affordance::core::StatusCode;

void Check(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz_request_decode: invariant violated: %s\n", what);
    std::abort();
  }
}

void CheckRefusal(const affordance::core::Status& status) {
  Check(status.code() == StatusCode::kInvalidArgument ||
            status.code() == StatusCode::kResourceExhausted,
        "refusal is InvalidArgument or ResourceExhausted");
  Check(!status.message().empty(), "refusal has a message");
}

void CheckPreprocess(const affordance::core::Cloud& cloud,
                     const affordance::core::PreprocessConfig& config) {
  auto points = affordance::core::Preprocess(cloud, config);
  if (!points.ok()) return CheckRefusal(points.status());
  Check(points->size() >= config.min_points, "preprocessed cloud has min_points");
  Check(points->size() <= cloud.points.size(), "preprocessing never adds points");
  for (const auto& p : *points) {
    Check(p.allFinite(), "preprocessed points are finite");
    // Voxel centroids of in-range points stay in range (up to rounding).
    Check(p.cwiseAbs().maxCoeff() <= config.max_abs_coordinate_m * 1.0001f,
          "preprocessed points within max_abs_coordinate_m");
  }
}

void DecodeAndPreprocess(const affordance::v1::Cloud& upload) {
  const affordance::server::Limits limits;  // the daemon's defaults (config/daemon_config.h)
  auto cloud = affordance::server::DecodeCloud(upload, limits);
  if (!cloud.ok()) return CheckRefusal(cloud.status());
  Check(cloud->points.size() == std::size_t{cloud->width} * cloud->height,
        "decoded points == width * height");
  Check(cloud->height >= 1 && cloud->width >= 1, "decoded cloud is at least 1 x 1");
  Check(cloud->points.size() <= limits.max_points, "decoded cloud within limits.max_points");
  Check(cloud->rgb.empty() || cloud->rgb.size() == cloud->points.size(), "rgb per point");
  Check(cloud->label.empty() || cloud->label.size() == cloud->points.size(), "label per point");

  // The default configuration, then (on small clouds, to keep executions fast) the options a
  // deployment may switch on: statistical outlier removal and a crop box.
  CheckPreprocess(*cloud, affordance::core::PreprocessConfig());
  if (cloud->points.size() <= 20000) {
    affordance::core::PreprocessConfig configured;
    configured.remove_outliers = true;
    configured.crop = affordance::core::CropBox();
    CheckPreprocess(*cloud, configured);
  }
}

}  // namespace

// Protobuf logs every string field with invalid UTF-8 to stderr: noise, and slow. Parsing still
// fails for such input, as in gRPC's own deserialisation, so nothing is lost.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int length = static_cast<int>(size);
  // Both requests carry the cloud as field 1; the other fields differ in type, so a byte string
  // may parse as one and not the other. The daemon decodes request->cloud() even when unset.
  affordance::v1::ClassifyRequest classify;
  if (classify.ParseFromArray(data, length)) {
    DecodeAndPreprocess(classify.cloud());
    return 0;
  }
  affordance::v1::TeachRequest teach;
  if (teach.ParseFromArray(data, length)) DecodeAndPreprocess(teach.cloud());
  return 0;
}
