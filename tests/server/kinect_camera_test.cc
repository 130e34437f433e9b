// server::KinectCamera against scripted frame sources: lazy opening and retry after "no Kinect",
// reopening after a lost stream, one capture at a time, frame validation, and the cloud equal to
// core's DepthToCloud / DepthToCloudAveraged of the same frames.
#include "server/kinect_camera.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <thread>

#include "core/capture/depth_to_cloud.h"

namespace affordance::server {
namespace {

using core::StatusCode;
using std::chrono::milliseconds;

core::DepthFrame SyntheticFrame(std::uint16_t base) {
  core::DepthFrame f;
  f.width = 8;
  f.height = 6;
  f.depth.resize(48);
  for (std::size_t i = 0; i < f.depth.size(); ++i) {
    f.depth[i] = static_cast<std::uint16_t>(base + i);
  }
  f.depth[5] = 2047;  // no reading
  f.timestamp_us = base;
  f.device_timestamp = base;
  return f;
}

// Hands out scripted results; counts how often it was opened.
struct Script {
  std::atomic<int> opens{0};
  bool fail_open = false;
  std::deque<core::StatusOr<core::DepthFrame>> frames;
  std::mutex mu;
  // When set, Next blocks until released (to hold the camera busy).
  bool block = false;
  std::condition_variable cv;
  std::atomic<bool> blocked{false};
};

class ScriptedSource : public core::FrameSource {
 public:
  explicit ScriptedSource(Script* s) : s_(s) {}
  core::StatusOr<core::DepthFrame> Next(milliseconds) override {
    std::unique_lock lock(s_->mu);
    if (s_->block) {
      s_->blocked = true;
      s_->cv.wait(lock, [this] { return !s_->block; });
    }
    if (s_->frames.empty()) return core::Unavailable("stream ended");
    auto next = std::move(s_->frames.front());
    s_->frames.pop_front();
    return next;
  }

 private:
  Script* s_;
};

FrameSourceFactory FactoryFor(Script* s) {
  return [s]() -> core::StatusOr<std::unique_ptr<core::FrameSource>> {
    ++s->opens;
    if (s->fail_open) return core::FailedPrecondition("no Kinect found (0 device(s))");
    return std::unique_ptr<core::FrameSource>(new ScriptedSource(s));
  };
}

auto Far() { return std::chrono::system_clock::now() + std::chrono::hours(1); }

bool SameCloud(const core::Cloud& a, const core::Cloud& b) {
  if (a.width != b.width || a.height != b.height || a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const float x = a.points[i][c], y = b.points[i][c];
      if (!((std::isnan(x) && std::isnan(y)) || x == y)) return false;
    }
  }
  return true;
}

TEST(KinectCamera, NoKinectIsFailedPreconditionAndEveryCallRetriesOpening) {
  Script script;
  script.fail_open = true;
  KinectCamera camera(CaptureConfig{}, FactoryFor(&script));
  for (int i = 0; i < 2; ++i) {
    auto got = camera.Capture(0, 0, Far(), {});
    ASSERT_EQ(got.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(got.status().message().find("no Kinect"), std::string::npos);
  }
  EXPECT_EQ(script.opens, 2);
  // Plugged in later: picked up by the next call.
  script.fail_open = false;
  script.frames.push_back(SyntheticFrame(800));
  EXPECT_TRUE(camera.Capture(0, 0, Far(), {}).ok());
  EXPECT_EQ(script.opens, 3);
}

TEST(KinectCamera, DisabledCaptureNeverOpensTheDevice) {
  Script script;
  CaptureConfig config;
  config.enabled = false;
  KinectCamera camera(config, FactoryFor(&script));
  auto got = camera.Capture(0, 0, Far(), {});
  EXPECT_EQ(got.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(got.status().message().find("no Kinect"), std::string::npos);
  EXPECT_EQ(script.opens, 0);
}

TEST(KinectCamera, KeepsTheSourceOpenAndReopensAfterALostStream) {
  Script script;
  script.frames.push_back(SyntheticFrame(800));
  script.frames.push_back(SyntheticFrame(810));
  KinectCamera camera(CaptureConfig{}, FactoryFor(&script));
  ASSERT_TRUE(camera.Capture(0, 0, Far(), {}).ok());
  ASSERT_TRUE(camera.Capture(0, 0, Far(), {}).ok());
  EXPECT_EQ(script.opens, 1);  // opened once, kept open
  EXPECT_EQ(camera.Capture(0, 0, Far(), {}).status().code(), StatusCode::kUnavailable);
  script.frames.push_back(SyntheticFrame(820));
  auto again = camera.Capture(0, 0, Far(), {});
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(script.opens, 2);  // the lost stream was dropped and reopened
  EXPECT_EQ(again->device_timestamp, 820u);
}

TEST(KinectCamera, CloudEqualsCoresConversionOfTheSameFrames) {
  Script script;
  const core::DepthFrame a = SyntheticFrame(800), b = SyntheticFrame(840);
  script.frames = {a, a, b};
  CaptureConfig config;
  config.intrinsics.fx = config.intrinsics.fy = 10.0f;
  config.intrinsics.cx = 3.5f;
  config.intrinsics.cy = 2.5f;
  KinectCamera camera(config, FactoryFor(&script));

  auto one = camera.Capture(1, 0, Far(), {});
  ASSERT_TRUE(one.ok());
  auto want_one = core::DepthToCloud(a, config.intrinsics);
  ASSERT_TRUE(want_one.ok());
  EXPECT_TRUE(SameCloud(one->cloud, *want_one));
  EXPECT_EQ(one->valid_points, 47u);
  EXPECT_EQ(one->frames, 1);

  auto two = camera.Capture(2, 0, Far(), {});
  ASSERT_TRUE(two.ok());
  core::AveragingOptions averaging;
  averaging.min_valid_fraction = config.min_valid_fraction;
  auto want_two = core::DepthToCloudAveraged({a, b}, config.intrinsics, averaging);
  ASSERT_TRUE(want_two.ok());
  EXPECT_TRUE(SameCloud(two->cloud, *want_two));
  EXPECT_FALSE(SameCloud(two->cloud, *want_one));  // really averaged
  EXPECT_EQ(two->frames, 2);
  EXPECT_EQ(two->device_timestamp, 840u);
}

TEST(KinectCamera, FrameCountsAndTimeoutsAreValidated) {
  Script script;
  CaptureConfig config;
  config.max_frames = 4;
  KinectCamera camera(config, FactoryFor(&script));
  EXPECT_EQ(camera.Capture(5, 0, Far(), {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(camera.Capture(-1, 0, Far(), {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(camera.Capture(1, -5, Far(), {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(camera.Capture(1, 600000, Far(), {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(script.opens, 0);
}

TEST(KinectCamera, OneCaptureAtATimeOthersWaitThenGetResourceExhausted) {
  Script script;
  script.block = true;
  script.frames = {SyntheticFrame(800), SyntheticFrame(810)};
  CaptureConfig config;
  config.max_wait_ms = 1000;
  KinectCamera camera(config, FactoryFor(&script));
  std::thread first([&] { EXPECT_TRUE(camera.Capture(1, 0, Far(), {}).ok()); });
  while (!script.blocked) std::this_thread::sleep_for(milliseconds(1));

  auto busy = camera.Capture(1, 0, Far(), {});
  EXPECT_EQ(busy.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(busy.status().message().find("busy"), std::string::npos);
  // A caller that gives up while waiting is told so.
  auto cancelled = camera.Capture(1, 0, Far(), [] { return true; });
  EXPECT_EQ(cancelled.status().code(), StatusCode::kCancelled);
  // A past deadline does not wait at all.
  auto late = camera.Capture(1, 0, std::chrono::system_clock::now(), {});
  EXPECT_EQ(late.status().code(), StatusCode::kResourceExhausted);

  // A waiter gets the camera once the first capture is done (within its max_wait_ms).
  std::thread waiter([&] {
    auto got = camera.Capture(1, 0, Far(), {});
    EXPECT_TRUE(got.ok()) << got.status().ToString();
  });
  std::this_thread::sleep_for(milliseconds(20));
  {
    std::lock_guard lock(script.mu);
    script.block = false;
  }
  script.cv.notify_all();
  first.join();
  waiter.join();
  EXPECT_EQ(script.opens, 1);
}

}  // namespace
}  // namespace affordance::server
