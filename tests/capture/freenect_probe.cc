// Test helper (child process of freenect_source_test): opens the real FreenectSource, calls
// Next() up to N times and writes every result to a binary file, then writes "END" once the
// source has been destroyed cleanly. Usage: freenect_probe OUT ATTEMPTS TIMEOUT_MS [no-rgb]
//
// Record: int32 status code, uint32 message length, message bytes; when OK also uint32 width,
// height, device timestamp, rgb byte count, then the uint16 depth values, the rgb bytes and the
// DepthToCloud points (3 floats each).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "capture/freenect_source.h"
#include "core/capture/depth_to_cloud.h"

namespace {

void Put(std::FILE* out, const void* data, std::size_t bytes) {
  if (bytes > 0 && std::fwrite(data, 1, bytes, out) != bytes) std::_Exit(3);
}
void PutU32(std::FILE* out, std::uint32_t v) { Put(out, &v, sizeof v); }

void WriteStatus(std::FILE* out, const affordance::core::Status& status) {
  const std::int32_t code = static_cast<std::int32_t>(status.code());
  Put(out, &code, sizeof code);
  PutU32(out, static_cast<std::uint32_t>(status.message().size()));
  Put(out, status.message().data(), status.message().size());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace affordance;
  if (argc < 4) return 2;
  alarm(120);  // never hang a test run
  std::FILE* out = std::fopen(argv[1], "wb");
  if (out == nullptr) return 2;
  const int attempts = std::atoi(argv[2]);
  const std::chrono::milliseconds timeout(std::atoi(argv[3]));
  capture::FreenectOptions options;
  options.with_rgb = !(argc > 4 && std::strcmp(argv[4], "no-rgb") == 0);
  {
    auto source = capture::FreenectSource::Open(options);
    if (!source.ok()) {
      WriteStatus(out, source.status());
    } else {
      for (int i = 0; i < attempts; ++i) {
        auto frame = (*source)->Next(timeout);
        WriteStatus(out, frame.ok() ? core::Status::Ok() : frame.status());
        if (!frame.ok()) break;
        auto cloud = core::DepthToCloud(*frame, frame->intrinsics);
        if (!cloud.ok()) return 4;
        PutU32(out, frame->width);
        PutU32(out, frame->height);
        PutU32(out, frame->device_timestamp);
        PutU32(out, static_cast<std::uint32_t>(frame->rgb.size()));
        Put(out, frame->depth.data(), frame->depth.size() * sizeof(std::uint16_t));
        Put(out, frame->rgb.data(), frame->rgb.size());
        for (const auto& p : cloud->points) Put(out, p.data(), 3 * sizeof(float));
        std::fflush(out);
      }
    }
  }
  Put(out, "END", 3);
  std::fclose(out);
  return 0;
}
