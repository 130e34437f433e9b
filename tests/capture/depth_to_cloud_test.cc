// DepthToCloud against the pinhole model evaluated by hand on chosen pixels, the disparity model
// against its formula, averaging against known means, and the failure paths.
#include "core/capture/depth_to_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>

namespace affordance::core {
namespace {

DepthFrame Frame(std::uint32_t w, std::uint32_t h, std::uint16_t fill,
                 DepthEncoding encoding = DepthEncoding::kKinectDisparity11Bit) {
  DepthFrame f;
  f.width = w;
  f.height = h;
  f.encoding = encoding;
  f.depth.assign(std::size_t{w} * h, fill);
  return f;
}

TEST(KinectDisparity, MatchesTheLinearInverseModel) {
  for (std::uint16_t raw : {0, 500, 839, 977, 1040, 1080}) {
    const double expected = 1.0 / (raw * -0.0030711016 + 3.3309495161);
    EXPECT_NEAR(KinectDisparityToMetres(raw), expected, 1e-6 * expected) << raw;
  }
}

TEST(KinectDisparity, NoReadingAndOutOfModelAreNaN) {
  EXPECT_TRUE(std::isnan(KinectDisparityToMetres(2047)));
  EXPECT_TRUE(std::isnan(KinectDisparityToMetres(1085)));  // model depth would be negative
  EXPECT_TRUE(std::isnan(KinectDisparityToMetres(2000)));
  EXPECT_TRUE(std::isnan(DepthToMetres(0, DepthEncoding::kMillimetres)));
  EXPECT_FLOAT_EQ(DepthToMetres(1234, DepthEncoding::kMillimetres), 1.234f);
}

TEST(DepthToCloud, BackProjectsThroughThePinholeModel) {
  DepthFrame frame = Frame(640, 480, 2047, DepthEncoding::kMillimetres);
  frame.depth.assign(frame.depth.size(), 0);
  const CameraIntrinsics k = CameraIntrinsics::KinectV1();
  struct Pixel {
    std::uint32_t u, v;
    std::uint16_t mm;
  };
  const Pixel pixels[] = {{0, 0, 1000}, {639, 479, 2500}, {320, 240, 800}, {100, 400, 1500}};
  for (const Pixel& p : pixels) frame.depth[p.v * 640 + p.u] = p.mm;
  auto cloud = DepthToCloud(frame, k);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->width, 640u);
  EXPECT_EQ(cloud->height, 480u);
  ASSERT_EQ(cloud->points.size(), 640u * 480u);
  EXPECT_TRUE(cloud->rgb.empty());
  std::size_t valid = 0;
  for (const Point& p : cloud->points) valid += std::isfinite(p.z()) ? 1 : 0;
  EXPECT_EQ(valid, 4u);
  for (const Pixel& p : pixels) {
    const Point& q = cloud->points[p.v * 640 + p.u];
    const float z = p.mm / 1000.0f;
    EXPECT_FLOAT_EQ(q.z(), z);
    EXPECT_NEAR(q.x(), (p.u - 319.5f) * z / 575.8f, 1e-6);
    EXPECT_NEAR(q.y(), (p.v - 239.5f) * z / 575.8f, 1e-6);
    // Re-projection lands on the pixel again.
    EXPECT_NEAR(k.fx * q.x() / q.z() + k.cx, p.u, 1e-3);
    EXPECT_NEAR(k.fy * q.y() / q.z() + k.cy, p.v, 1e-3);
  }
}

TEST(DepthToCloud, NoReadingPixelsAreNaNAndColourIsPacked) {
  DepthFrame frame = Frame(4, 3, 900);
  frame.depth[5] = 2047;
  frame.rgb.assign(4 * 3 * 3, 0);
  frame.rgb[3 * 7 + 0] = 0x12;
  frame.rgb[3 * 7 + 1] = 0x34;
  frame.rgb[3 * 7 + 2] = 0x56;
  auto cloud = DepthToCloud(frame, CameraIntrinsics::KinectV1());
  ASSERT_TRUE(cloud.ok());
  EXPECT_TRUE(cloud->points[5].array().isNaN().all());
  EXPECT_FLOAT_EQ(cloud->points[4].z(), KinectDisparityToMetres(900));
  ASSERT_EQ(cloud->rgb.size(), 12u);
  EXPECT_EQ(cloud->rgb[7], 0x123456u);
}

TEST(DepthToCloud, RejectsInconsistentInput) {
  DepthFrame frame = Frame(4, 3, 900);
  frame.depth.pop_back();
  EXPECT_EQ(DepthToCloud(frame, {}).status().code(), StatusCode::kInvalidArgument);
  frame = Frame(4, 3, 900);
  frame.rgb.assign(5, 0);
  EXPECT_EQ(DepthToCloud(frame, {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DepthToCloud(Frame(0, 0, 0), {}).status().code(), StatusCode::kInvalidArgument);
  CameraIntrinsics bad;
  bad.fx = 0;
  EXPECT_EQ(DepthToCloud(Frame(4, 3, 900), bad).status().code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.cy = NAN;
  EXPECT_EQ(DepthToCloud(Frame(4, 3, 900), bad).status().code(), StatusCode::kInvalidArgument);
}

TEST(DepthToCloudAveraged, AveragesMetricDepthOverValidReadings) {
  std::vector<DepthFrame> frames;
  for (std::uint16_t mm : {1000, 1010, 1020, 0}) {
    frames.push_back(Frame(2, 2, mm, DepthEncoding::kMillimetres));
  }
  frames[0].depth[1] = 0;  // pixel 1 valid in 2 of 4 frames
  frames[1].depth[1] = 0;
  frames[0].depth[2] = 0;  // pixel 2 valid in 1 of 4 frames
  frames[1].depth[2] = 0;
  frames[2].depth[2] = 3000;
  frames[3].depth[2] = 0;
  frames[2].depth[1] = 1020;
  frames[3].depth[1] = 1040;
  auto cloud = DepthToCloudAveraged(frames, CameraIntrinsics::KinectV1());
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_NEAR(cloud->points[0].z(), 1.010f, 1e-6);  // (1000+1010+1020)/3, frame 3 invalid
  EXPECT_NEAR(cloud->points[1].z(), 1.030f, 1e-6);  // (1020+1040)/2 = 2 of 4 >= 0.5
  EXPECT_TRUE(std::isnan(cloud->points[2].z()));    // 1 of 4 < 0.5
  AveragingOptions strict;
  strict.min_valid_fraction = 1.0f;
  cloud = DepthToCloudAveraged(frames, CameraIntrinsics::KinectV1(), strict);
  ASSERT_TRUE(cloud.ok());
  EXPECT_TRUE(std::isnan(cloud->points[0].z()));
}

TEST(DepthToCloudAveraged, RejectsEmptyOrMismatchedFrames) {
  EXPECT_EQ(DepthToCloudAveraged({}, {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DepthToCloudAveraged({Frame(2, 2, 900), Frame(3, 2, 900)}, {}).status().code(),
            StatusCode::kInvalidArgument);
  AveragingOptions bad;
  bad.min_valid_fraction = 0;
  EXPECT_EQ(DepthToCloudAveraged({Frame(2, 2, 900)}, {}, bad).status().code(),
            StatusCode::kInvalidArgument);
}

class QueueSource : public FrameSource {
 public:
  std::deque<DepthFrame> frames;
  StatusOr<DepthFrame> Next(std::chrono::milliseconds) override {
    if (frames.empty()) return Unavailable("drained");
    DepthFrame f = std::move(frames.front());
    frames.pop_front();
    return f;
  }
};

TEST(GrabFrames, ReturnsFramesInOrderOrTheSourceError) {
  QueueSource source;
  for (std::uint16_t v : {800, 900, 1000}) source.frames.push_back(Frame(2, 1, v));
  auto two = GrabFrames(source, 2, std::chrono::milliseconds(10));
  ASSERT_TRUE(two.ok());
  ASSERT_EQ(two->size(), 2u);
  EXPECT_EQ((*two)[1].depth[0], 900);
  auto more = GrabFrames(source, 2, std::chrono::milliseconds(10));
  EXPECT_EQ(more.status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(GrabFrames(source, 0, std::chrono::milliseconds(10)).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace affordance::core
