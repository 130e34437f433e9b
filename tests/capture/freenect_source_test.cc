// The libfreenect adapter against Debian's fakenect replay library (no Kinect needed) and against
// the real libfreenect with no device attached. fakenect is loaded through LD_LIBRARY_PATH in a
// child process (freenect_probe): it exits the process on unknown files, so never in-process.
// Reference: the same recording read by core::ReplaySource + DepthToCloud, and the recording's
// README facts (centre pixel 977, valid raw 839..1040, 22199 pixels with no reading).
#include "capture/freenect_source.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/capture/depth_to_cloud.h"
#include "core/capture/replay_source.h"

extern char** environ;

namespace affordance::capture {
namespace {

namespace fs = std::filesystem;
using core::StatusCode;

const std::string kRecording = std::string(TEST_DATA_DIR) + "/kinect/fakenect-nyu-replay";

struct ProbeFrame {
  StatusCode code = StatusCode::kOk;
  std::string message;
  std::uint32_t width = 0, height = 0, device_timestamp = 0;
  std::vector<std::uint16_t> depth;
  std::vector<std::uint8_t> rgb;
  std::vector<float> xyz;
};

struct ProbeRun {
  int exit_status = -1;  // -1 unless the child exited normally
  std::vector<ProbeFrame> records;
  bool clean_end = false;  // the child destroyed the source and wrote "END"
};

class Reader {
 public:
  explicit Reader(std::string bytes) : bytes_(std::move(bytes)) {}
  bool Get(void* out, std::size_t n) {
    if (n == 0) return true;  // `out` may be an empty vector's null data()
    if (bytes_.size() - pos_ < n) return false;
    std::memcpy(out, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool AtEnd() const { return bytes_.compare(pos_, std::string::npos, "END") == 0; }

 private:
  std::string bytes_;
  std::size_t pos_ = 0;
};

ProbeRun ParseProbeOutput(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  Reader r(std::string(std::istreambuf_iterator<char>(in), {}));
  ProbeRun run;
  while (!r.AtEnd()) {
    ProbeFrame f;
    std::int32_t code = 0;
    std::uint32_t length = 0;
    if (!r.Get(&code, 4) || !r.Get(&length, 4) || length > 4096) break;
    f.code = static_cast<StatusCode>(code);
    f.message.resize(length);
    if (!r.Get(f.message.data(), length)) break;
    if (f.code == StatusCode::kOk) {
      std::uint32_t rgb_bytes = 0;
      if (!r.Get(&f.width, 4) || !r.Get(&f.height, 4) || !r.Get(&f.device_timestamp, 4) ||
          !r.Get(&rgb_bytes, 4) || f.width > 4096 || f.height > 4096) {
        break;
      }
      f.depth.resize(std::size_t{f.width} * f.height);
      f.rgb.resize(rgb_bytes);
      f.xyz.resize(3 * f.depth.size());
      if (!r.Get(f.depth.data(), 2 * f.depth.size()) || !r.Get(f.rgb.data(), f.rgb.size()) ||
          !r.Get(f.xyz.data(), 4 * f.xyz.size())) {
        break;
      }
    }
    run.records.push_back(std::move(f));
  }
  run.clean_end = r.AtEnd();
  return run;
}

// Runs freenect_probe with `env_overrides` (NAME=value) replacing those names in our environment.
ProbeRun RunProbe(const std::vector<std::string>& env_overrides, int attempts, int timeout_ms,
                  bool with_rgb = true) {
  const std::string out = testing::TempDir() + "/freenect_probe_" + std::to_string(getpid()) + "_" +
                          std::to_string(attempts) + ".bin";
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    bool overridden = false;
    for (const std::string& o : env_overrides) {
      if (entry.compare(0, o.find('=') + 1, o, 0, o.find('=') + 1) == 0) overridden = true;
    }
    if (!overridden) env.push_back(entry);
  }
  env.insert(env.end(), env_overrides.begin(), env_overrides.end());
  std::vector<std::string> args = {FREENECT_PROBE, out, std::to_string(attempts),
                                   std::to_string(timeout_ms)};
  if (!with_rgb) args.push_back("no-rgb");
  std::vector<char*> argv, envp;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  // The probe's stdout is fakenect's chatter ("Warning: No more lines"): send it to a file.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = out + ".log";
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ProbeRun run;
  const int rc = posix_spawn(&pid, FREENECT_PROBE, &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << FREENECT_PROBE << ": " << std::strerror(rc);
    return run;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) run.exit_status = WEXITSTATUS(status);
  ProbeRun parsed = ParseProbeOutput(out);
  parsed.exit_status = run.exit_status;
  fs::remove(out);
  fs::remove(log);
  return parsed;
}

class FakenectReplay : public testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kRecording + "/INDEX.txt")) {
      GTEST_SKIP() << "recording " << kRecording << " absent";
    }
    if (!fs::exists(std::string(FAKENECT_LIB_DIR) + "/libfreenect.so.0.5")) {
      GTEST_SKIP() << "fakenect library not installed in " << FAKENECT_LIB_DIR;
    }
    dir_ = testing::TempDir() + "/fakenect_" + std::to_string(getpid());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::vector<std::string> Env() const {
    return {"LD_LIBRARY_PATH=" + std::string(FAKENECT_LIB_DIR), "FAKENECT_PATH=" + dir_,
            "FAKENECT_LOOP=0"};
  }
  // Copies the recording (only INDEX.txt and the files it names) into the private directory.
  void CopyRecording() {
    fs::copy_file(kRecording + "/INDEX.txt", dir_ + "/INDEX.txt");
    std::ifstream index(kRecording + "/INDEX.txt");
    for (std::string line; std::getline(index, line);) {
      if (!line.empty()) fs::copy_file(kRecording + "/" + line, dir_ + "/" + line);
    }
  }
  std::string dir_;
};

bool SameFloat(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST_F(FakenectReplay, FramesMatchIndependentReplayConversion) {
  CopyRecording();
  auto reference = core::ReplaySource::Open(dir_);
  ASSERT_TRUE(reference.ok()) << reference.status().ToString();
  const int frames = static_cast<int>((*reference)->frame_count());
  ASSERT_EQ(frames, 3);

  const ProbeRun run = RunProbe(Env(), frames + 1, 5000);
  ASSERT_EQ(run.exit_status, 0);
  ASSERT_TRUE(run.clean_end) << "probe did not shut the source down cleanly";
  // A live source hands over the latest frame: a consumer slowed down by a loaded machine may
  // miss one, so every delivered frame is matched by its device timestamp, in order.
  ASSERT_GE(run.records.size(), 2u);
  ASSERT_LE(run.records.size(), static_cast<std::size_t>(frames + 1));
  std::vector<core::DepthFrame> recorded;
  for (int i = 0; i < frames; ++i) {
    auto frame = (*reference)->Next(std::chrono::milliseconds(0));
    ASSERT_TRUE(frame.ok()) << frame.status().ToString();
    recorded.push_back(std::move(frame).value());
  }
  std::size_t next_recorded = 0;
  for (std::size_t i = 0; i + 1 < run.records.size(); ++i) {
    SCOPED_TRACE("delivered frame " + std::to_string(i));
    const ProbeFrame& got = run.records[i];
    ASSERT_EQ(got.code, StatusCode::kOk) << got.message;
    while (next_recorded < recorded.size() &&
           recorded[next_recorded].device_timestamp != got.device_timestamp)
      ++next_recorded;
    ASSERT_LT(next_recorded, recorded.size()) << "timestamp " << got.device_timestamp;
    const core::DepthFrame* want = &recorded[next_recorded++];
    ASSERT_EQ(got.width, 640u);
    ASSERT_EQ(got.height, 480u);
    EXPECT_EQ(got.device_timestamp, want->device_timestamp);
    EXPECT_TRUE(got.depth == want->depth);
    EXPECT_TRUE(got.rgb == want->rgb);

    // README facts about the recorded frame.
    EXPECT_EQ(got.depth[240 * 640 + 320], 977);
    std::size_t no_reading = 0;
    std::uint16_t lo = 2047, hi = 0;
    for (std::uint16_t raw : got.depth) {
      if (raw == 2047) {
        ++no_reading;
      } else {
        lo = std::min(lo, raw);
        hi = std::max(hi, raw);
      }
    }
    EXPECT_EQ(no_reading, 22199u);
    EXPECT_EQ(lo, 839);
    EXPECT_EQ(hi, 1040);

    auto cloud = core::DepthToCloud(*want, core::CameraIntrinsics::KinectV1());
    ASSERT_TRUE(cloud.ok());
    std::size_t mismatches = 0, nan_points = 0;
    for (std::size_t p = 0; p < cloud->points.size(); ++p) {
      for (int c = 0; c < 3; ++c) {
        if (!SameFloat(got.xyz[3 * p + c], cloud->points[p][c])) ++mismatches;
      }
      if (std::isnan(got.xyz[3 * p + 2])) ++nan_points;
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_EQ(nan_points, 22199u);
  }
  // The recording does not loop: the stream ends, reported as Unavailable, process intact.
  EXPECT_EQ(run.records.back().code, StatusCode::kUnavailable) << run.records.back().message;
}

TEST_F(FakenectReplay, DepthOnlyStreamDeliversEveryDepthFrame) {
  CopyRecording();
  const ProbeRun run = RunProbe(Env(), 4, 5000, /*with_rgb=*/false);
  ASSERT_EQ(run.exit_status, 0);
  ASSERT_TRUE(run.clean_end);
  // The source hands over the latest frame: a consumer slowed down by a loaded (or instrumented)
  // machine may miss one of the three, never more than it reads.
  ASSERT_GE(run.records.size(), 2u);
  ASSERT_LE(run.records.size(), 4u);
  for (std::size_t i = 0; i + 1 < run.records.size(); ++i) {
    ASSERT_EQ(run.records[i].code, StatusCode::kOk) << run.records[i].message;
    EXPECT_TRUE(run.records[i].rgb.empty());
    EXPECT_EQ(run.records[i].depth[240 * 640 + 320], 977);
  }
  EXPECT_EQ(run.records.back().code, StatusCode::kUnavailable) << "the stream ended";
}

TEST_F(FakenectReplay, NoFrameWithinTimeoutIsUnavailable) {
  // Colour frames only, one second apart: with RGB+depth wanted, no frame can be published, and
  // fakenect sleeps between entries, so the stream is still alive when Next times out.
  std::ofstream index(dir_ + "/INDEX.txt");
  for (int i = 1; i <= 3; ++i) {
    const std::string name = "r-" + std::to_string(i) + ".000000-" + std::to_string(i) + ".ppm";
    fs::copy_file(kRecording + "/r-1.000000-1000000.ppm", dir_ + "/" + name);
    index << name << "\n";
  }
  index.close();
  const ProbeRun run = RunProbe(Env(), 1, 200);
  ASSERT_EQ(run.exit_status, 0);
  ASSERT_TRUE(run.clean_end);
  ASSERT_EQ(run.records.size(), 1u);
  EXPECT_EQ(run.records[0].code, StatusCode::kUnavailable);
  EXPECT_NE(run.records[0].message.find("within 200 ms"), std::string::npos)
      << run.records[0].message;
}

TEST(FreenectSource, NoDeviceIsFailedPrecondition) {
  // The real libfreenect (this process is not started with fakenect) on a machine without a
  // Kinect: 0 devices.
  auto source = FreenectSource::Open();
  if (source.ok()) GTEST_SKIP() << "a Kinect is attached; the no-device path cannot be checked";
  EXPECT_EQ(source.status().code(), StatusCode::kFailedPrecondition) << source.status().ToString();
  EXPECT_NE(source.status().message().find("no Kinect found"), std::string::npos);
  // It says what to do.
  EXPECT_NE(source.status().message().find("plug one in"), std::string::npos)
      << source.status().message();
}

TEST(FreenectSource, NoDeviceInChildWithRealLibrary) {
  // Same through the probe, with fakenect explicitly out of the library path.
  const ProbeRun run = RunProbe({"LD_LIBRARY_PATH=", "FAKENECT_PATH="}, 1, 100);
  ASSERT_EQ(run.exit_status, 0);
  ASSERT_TRUE(run.clean_end);
  ASSERT_EQ(run.records.size(), 1u);
  if (run.records[0].code == StatusCode::kOk) GTEST_SKIP() << "a Kinect is attached";
  EXPECT_EQ(run.records[0].code, StatusCode::kFailedPrecondition) << run.records[0].message;
}

TEST(FreenectSource, RejectsBadOptions) {
  FreenectOptions options;
  options.device_index = -1;
  EXPECT_EQ(FreenectSource::Open(options).status().code(), StatusCode::kInvalidArgument);
  options.device_index = 0;
  options.event_poll = std::chrono::milliseconds(0);
  EXPECT_EQ(FreenectSource::Open(options).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace affordance::capture
