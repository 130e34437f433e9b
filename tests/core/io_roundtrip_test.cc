// WritePcd -> ReadPcd round trips in every encoding (organized with NaN pixels and unorganized,
// with and without rgb and label), the repository's real fixtures re-encoded, and file I/O.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <tuple>

#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"

namespace affordance::core {
namespace {

const char* EncodingName(PcdEncoding e) {
  switch (e) {
    case PcdEncoding::kAscii:
      return "ascii";
    case PcdEncoding::kBinary:
      return "binary";
    case PcdEncoding::kBinaryCompressed:
      return "binary_compressed";
  }
  return "?";
}

// Same float bits, except that any NaN equals any NaN (ascii has no NaN payloads).
bool SameFloat(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void ExpectSameCloud(const Cloud& expected, const Cloud& actual) {
  ASSERT_EQ(actual.width, expected.width);
  ASSERT_EQ(actual.height, expected.height);
  ASSERT_EQ(actual.points.size(), expected.points.size());
  for (std::size_t i = 0; i < expected.points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_TRUE(SameFloat(expected.points[i][a], actual.points[i][a]))
          << "point " << i << " axis " << a << ": " << expected.points[i][a] << " vs "
          << actual.points[i][a];
    }
  }
  EXPECT_EQ(actual.rgb, expected.rgb);
  EXPECT_EQ(actual.label, expected.label);
}

Cloud MakeCloud(bool organized, bool rgb, bool label) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> coord(-5.f, 5.f);
  Cloud c;
  c.width = organized ? 6 : 23;
  c.height = organized ? 4 : 1;
  const std::size_t n = std::size_t{c.width} * c.height;
  for (std::size_t i = 0; i < n; ++i) c.points.emplace_back(coord(rng), coord(rng), coord(rng));
  // Values that stress text encoding: signed zero, subnormal, extremes, and invalid pixels.
  c.points[0] = Point(-0.f, std::numeric_limits<float>::denorm_min(), 1e-30f);
  c.points[1] = Point(std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), 0.1f);
  if (organized) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    c.points[2] = c.points[7] = Point(nan, nan, nan);
  }
  std::uniform_int_distribution<std::uint32_t> color(0, 0xffffff), id(0, 0xffffffffu);
  if (rgb) {
    for (std::size_t i = 0; i < n; ++i) c.rgb.push_back(color(rng));
    c.rgb[0] = 0xffffff;  // float-packed: a NaN bit pattern once alpha is set; must survive
  }
  if (label) {
    for (std::size_t i = 0; i < n; ++i) c.label.push_back(id(rng));
  }
  return c;
}

using RoundTripParam = std::tuple<PcdEncoding, bool, bool, bool>;
class PcdRoundTrip : public ::testing::TestWithParam<RoundTripParam> {};

TEST_P(PcdRoundTrip, ReadsBackWhatWasWritten) {
  const auto [encoding, organized, rgb, label] = GetParam();
  const Cloud cloud = MakeCloud(organized, rgb, label);
  const std::string bytes = WritePcd(cloud, encoding);
  StatusOr<Cloud> read = ReadPcd(bytes);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ExpectSameCloud(cloud, *read);
  StatusOr<Cloud> sniffed = ReadCloud(bytes);
  ASSERT_TRUE(sniffed.ok()) << sniffed.status().ToString();
  ExpectSameCloud(cloud, *sniffed);
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdRoundTrip,
                         ::testing::Combine(::testing::Values(PcdEncoding::kAscii,
                                                              PcdEncoding::kBinary,
                                                              PcdEncoding::kBinaryCompressed),
                                            ::testing::Bool(), ::testing::Bool(),
                                            ::testing::Bool()),
                         [](const ::testing::TestParamInfo<RoundTripParam>& info) {
                           const RoundTripParam& p = info.param;
                           return std::string(EncodingName(std::get<0>(p))) +
                                  (std::get<1>(p) ? "_organized" : "_unorganized") +
                                  (std::get<2>(p) ? "_rgb" : "") + (std::get<3>(p) ? "_label" : "");
                         });

TEST(PcdRoundTripEdge, EmptyCloudInEveryEncoding) {
  Cloud empty;
  for (PcdEncoding e :
       {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    StatusOr<Cloud> read = ReadPcd(WritePcd(empty, e));
    ASSERT_TRUE(read.ok()) << EncodingName(e) << ": " << read.status().ToString();
    EXPECT_EQ(read->size(), 0u);
    EXPECT_EQ(read->width, 0u);
  }
}

TEST(PcdRoundTripEdge, InconsistentCloudIsWrittenUnorganized) {
  Cloud c = MakeCloud(false, true, false);
  c.width = 5;  // 5 * 1 != 23
  c.height = 1;
  StatusOr<Cloud> read = ReadPcd(WritePcd(c, PcdEncoding::kBinary));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->width, c.points.size());
  EXPECT_EQ(read->height, 1u);
  EXPECT_EQ(read->rgb, c.rgb);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The repository's real PCL test clouds (tests/data/io, see SOURCES) re-encoded every way.
class RepositoryFixture : public ::testing::TestWithParam<const char*> {};

TEST_P(RepositoryFixture, ReadsAndSurvivesReencoding) {
  const std::string path = std::string(TEST_DATA_DIR) + "/io/" + GetParam();
  StatusOr<Cloud> cloud = ReadCloudFile(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  // As many points as the file's own header declares (its POINTS line).
  const std::string bytes = ReadAll(path);
  const auto points_line = bytes.find("\nPOINTS ");
  ASSERT_NE(points_line, std::string::npos);
  EXPECT_EQ(cloud->size(), std::stoul(bytes.substr(points_line + 8)));
  EXPECT_EQ(cloud->size(), std::size_t{cloud->width} * cloud->height);
  StatusOr<Cloud> from_bytes = ReadCloud(ReadAll(path));
  ASSERT_TRUE(from_bytes.ok());
  ExpectSameCloud(*cloud, *from_bytes);
  for (PcdEncoding e :
       {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    StatusOr<Cloud> again = ReadPcd(WritePcd(*cloud, e));
    ASSERT_TRUE(again.ok()) << EncodingName(e) << ": " << again.status().ToString();
    ExpectSameCloud(*cloud, *again);
  }
}

INSTANTIATE_TEST_SUITE_P(PclTestClouds, RepositoryFixture,
                         ::testing::Values("bunny.pcd", "object_template_0.pcd", "car6.pcd"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_(::testing::TempDir() + "/" + name + std::to_string(::getpid())) {}
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(CloudFile, WritesAndReadsAFile) {
  const Cloud cloud = MakeCloud(true, true, true);
  TempFile file("io_roundtrip_");
  ASSERT_TRUE(WritePcdFile(file.path(), cloud, PcdEncoding::kBinaryCompressed).ok());
  StatusOr<Cloud> read = ReadCloudFile(file.path());
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ExpectSameCloud(cloud, *read);
}

TEST(CloudFile, MissingFileIsNotFound) {
  StatusOr<Cloud> read = ReadCloudFile(::testing::TempDir() + "/no/such/cloud.pcd");
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), StatusCode::kNotFound);
  EXPECT_NE(read.status().message().find("cannot open"), std::string::npos);
}

TEST(CloudFile, FileAboveByteLimitIsResourceExhausted) {
  const Cloud cloud = MakeCloud(false, false, false);
  TempFile file("io_limit_");
  ASSERT_TRUE(WritePcdFile(file.path(), cloud, PcdEncoding::kBinary).ok());
  ReadLimits limits;
  limits.max_bytes = 100;  // the file is a few hundred bytes
  StatusOr<Cloud> read = ReadCloudFile(file.path(), limits);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(read.status().message().find("larger than the limit"), std::string::npos);
}

TEST(CloudFile, WriteRejectsInconsistentCloud) {
  Cloud cloud = MakeCloud(false, false, false);
  cloud.height = 2;
  const Status st = WritePcdFile(::testing::TempDir() + "/never_written.pcd", cloud);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("width*height"), std::string::npos);
  cloud = MakeCloud(false, true, false);
  cloud.rgb.pop_back();
  EXPECT_EQ(WritePcdFile(::testing::TempDir() + "/never_written.pcd", cloud).code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace affordance::core
