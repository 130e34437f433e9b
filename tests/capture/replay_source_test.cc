// ReplaySource / PGM parsing against the recording's documented facts (README.txt: centre pixel
// 977, valid raw values 839..1040, 22199 pixels = 2047), the little-endian layout decoded by
// hand, and malformed files.
#include "core/capture/replay_source.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/capture/depth_to_cloud.h"
#include "core/capture/pnm.h"

namespace affordance::core {
namespace {

namespace fs = std::filesystem;
const std::string kRecording = std::string(TEST_DATA_DIR) + "/kinect/fakenect-nyu-replay";
const auto kNoWait = std::chrono::milliseconds(0);

#define REQUIRE_RECORDING()                                  \
  if (!fs::exists(kRecording + "/INDEX.txt")) {              \
    GTEST_SKIP() << "recording " << kRecording << " absent"; \
  }

TEST(ReplaySource, ReplaysTheRecordingWithDocumentedValues) {
  REQUIRE_RECORDING();
  auto source = ReplaySource::Open(kRecording);
  ASSERT_TRUE(source.ok()) << source.status().ToString();
  EXPECT_EQ((*source)->frame_count(), 3u);
  const std::uint32_t expected_device_ts[] = {1000000, 1900900, 2801800};
  const std::int64_t expected_us[] = {1000000, 1033333, 1066667};
  for (int i = 0; i < 3; ++i) {
    auto frame = (*source)->Next(kNoWait);
    ASSERT_TRUE(frame.ok()) << frame.status().ToString();
    EXPECT_EQ(frame->width, 640u);
    EXPECT_EQ(frame->height, 480u);
    EXPECT_EQ(frame->encoding, DepthEncoding::kKinectDisparity11Bit);
    EXPECT_EQ(frame->rgb.size(), 640u * 480u * 3u);
    EXPECT_EQ(frame->device_timestamp, expected_device_ts[i]);
    EXPECT_EQ(frame->timestamp_us, expected_us[i]);
    EXPECT_EQ(frame->depth[240 * 640 + 320], 977);
    std::size_t none = 0;
    std::uint16_t lo = 0xffff, hi = 0;
    for (std::uint16_t raw : frame->depth) {
      if (raw == 2047) {
        ++none;
        continue;
      }
      lo = std::min(lo, raw);
      hi = std::max(hi, raw);
    }
    EXPECT_EQ(none, 22199u);
    EXPECT_EQ(lo, 839);
    EXPECT_EQ(hi, 1040);

    auto cloud = DepthToCloud(*frame, frame->intrinsics);
    ASSERT_TRUE(cloud.ok());
    std::size_t nan = 0;
    for (const Point& p : cloud->points) nan += std::isnan(p.z()) ? 1 : 0;
    EXPECT_EQ(nan, 22199u);
    EXPECT_FLOAT_EQ(cloud->points[240 * 640 + 320].z(), KinectDisparityToMetres(977));
  }
  EXPECT_EQ((*source)->Next(kNoWait).status().code(), StatusCode::kUnavailable);
}

TEST(ReplaySource, LoopsWhenAsked) {
  REQUIRE_RECORDING();
  ReplayOptions options;
  options.loop = true;
  options.with_rgb = false;
  auto source = ReplaySource::Open(kRecording, options);
  ASSERT_TRUE(source.ok());
  for (int i = 0; i < 7; ++i) {
    auto frame = (*source)->Next(kNoWait);
    ASSERT_TRUE(frame.ok()) << i;
    EXPECT_TRUE(frame->rgb.empty());
  }
}

TEST(ReadDepthPgm, DecodesLittleEndianSamplesByHand) {
  REQUIRE_RECORDING();
  const std::string path = kRecording + "/d-1.000000-1000000.pgm";
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string header = "P5 640 480 65535\n";
  ASSERT_EQ(bytes.compare(0, header.size(), header), 0);
  auto frame = ReadDepthPgmFile(path);
  ASSERT_TRUE(frame.ok());
  for (std::size_t i : {std::size_t{0}, std::size_t{240 * 640 + 320}, std::size_t{307199}}) {
    const auto lo = static_cast<unsigned char>(bytes[header.size() + 2 * i]);
    const auto hi = static_cast<unsigned char>(bytes[header.size() + 2 * i + 1]);
    EXPECT_EQ(frame->depth[i], lo | (hi << 8)) << i;
  }
  // The recording repeats one NYU frame (README.txt): the last entry decodes to the same depth.
  auto repeated = ReadDepthPgmFile(kRecording + "/d-1.066667-2801800.pgm");
  ASSERT_TRUE(repeated.ok());
  EXPECT_TRUE(repeated->depth == frame->depth);
}

TEST(ParsePnm, AcceptsCommentsAndEightBitSamples) {
  const std::string pgm = std::string("P5\n# comment\n2 1\n255\n") + '\x07' + '\xff';
  auto image = ParsePgm16(pgm);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->pixels, (std::vector<std::uint16_t>{7, 255}));
  const std::string pgm16 = std::string("P5 1 1 2047\n") + '\x01' + '\x02';
  image = ParsePgm16(pgm16);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->pixels[0], 0x0201);
  const std::string ppm = std::string("P6 1 1 255\n") + "abc";
  auto rgb = ParsePpm8(ppm);
  ASSERT_TRUE(rgb.ok());
  EXPECT_EQ(rgb->pixels, (std::vector<std::uint8_t>{'a', 'b', 'c'}));
}

TEST(ParsePnm, RejectsMalformedInput) {
  const std::string cases[] = {
      "",                            // empty
      "P6 1 1 255\nabc",             // wrong magic for PGM
      "P5 640 480 65535\n\x01\x02",  // truncated payload
      "P5 0 1 255\n",                // zero width
      "P5 99999 1 255\n",            // too wide
      "P5 1 1 70000\n\x01\x02",      // maxval out of range
      "P5 1 1\n",                    // missing maxval
      "P5 1 1 255",                  // no whitespace before data
      "P5 -1 1 255\n\x01",           // negative size
  };
  for (const std::string& bytes : cases) {
    EXPECT_EQ(ParsePgm16(bytes).status().code(), StatusCode::kInvalidArgument) << bytes;
  }
  EXPECT_EQ(ParsePpm8("P6 1 1 65535\nabcdef").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ParsePpm8("P6 2 1 255\nabc").status().code(), StatusCode::kInvalidArgument);
}

class ReplayDir : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempDir() + "/replay_" + std::to_string(getpid());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ + "/" + name, std::ios::binary) << bytes;
  }
  std::string dir_;
};

TEST_F(ReplayDir, MissingIndexIsNotFound) {
  EXPECT_EQ(ReplaySource::Open(dir_).status().code(), StatusCode::kNotFound);
}

TEST_F(ReplayDir, MalformedIndexIsInvalidArgument) {
  Write("INDEX.txt", "d-notanumber-1.pgm\n");
  EXPECT_EQ(ReplaySource::Open(dir_).status().code(), StatusCode::kInvalidArgument);
  Write("INDEX.txt", "r-1.0-5.ppm\n");  // no depth frame at all
  EXPECT_EQ(ReplaySource::Open(dir_).status().code(), StatusCode::kInvalidArgument);
  Write("INDEX.txt", "d-1.0-5-../../etc/passwd\n");
  EXPECT_EQ(ReplaySource::Open(dir_).status().code(), StatusCode::kInvalidArgument);
}

TEST_F(ReplayDir, MissingOrCorruptFrameFilesAreReported) {
  Write("INDEX.txt", "d-1.0-5.pgm\nd-2.0-6.pgm\nd-3.0-7.pgm\n");
  Write("d-1.0-5.pgm", std::string("P5 1 1 65535\n") + '\x10' + '\x03');
  Write("d-2.0-6.pgm", "P5 2 2 65535\n\x01");
  auto source = ReplaySource::Open(dir_);
  ASSERT_TRUE(source.ok());
  auto first = (*source)->Next(kNoWait);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_EQ(first->depth[0], 0x0310);
  EXPECT_TRUE(first->rgb.empty());  // no colour listed
  EXPECT_EQ((*source)->Next(kNoWait).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*source)->Next(kNoWait).status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace affordance::core
