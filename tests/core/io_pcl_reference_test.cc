// The readers against PCL 1.13 as the reference, on real clouds: pcl::io::loadPCDFile into a
// PCLPointCloud2 (fields extracted by name, so no point-type conversion is involved) and our
// ReadCloudFile must agree point by point; PCL must also read what WritePcd writes, and our
// ReadPly must read what pcl::io::savePLYFile writes. Only this file includes PCL's io headers.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"

namespace affordance::core {
namespace {

namespace fs = std::filesystem;

// What PCL decoded, in the core's terms.
struct Reference {
  Cloud cloud;
  bool has_color = false, has_label = false;
};

int FieldIndex(const pcl::PCLPointCloud2& c, const std::string& name) {
  for (std::size_t i = 0; i < c.fields.size(); ++i) {
    if (c.fields[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Reference FromPcl(const pcl::PCLPointCloud2& c) {
  Reference r;
  r.cloud.width = c.width;
  r.cloud.height = c.height;
  const std::size_t n = std::size_t{c.width} * c.height;
  const int xyz[3] = {FieldIndex(c, "x"), FieldIndex(c, "y"), FieldIndex(c, "z")};
  int color = FieldIndex(c, "rgb");
  if (color < 0) color = FieldIndex(c, "rgba");
  const int label = FieldIndex(c, "label");
  r.has_color = color >= 0;
  r.has_label = label >= 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* row = c.data.data() + i * c.point_step;
    Point p;
    for (int a = 0; a < 3; ++a) {
      const pcl::PCLPointField& f = c.fields[xyz[a]];
      if (f.datatype == pcl::PCLPointField::FLOAT64) {
        double v;
        std::memcpy(&v, row + f.offset, 8);
        p[a] = static_cast<float>(v);
      } else {
        std::memcpy(&p[a], row + f.offset, 4);
      }
    }
    r.cloud.points.push_back(p);
    std::uint32_t bits;
    if (r.has_color) {
      std::memcpy(&bits, row + c.fields[color].offset, 4);
      r.cloud.rgb.push_back(bits & 0xffffffu);
    }
    if (r.has_label) {
      std::memcpy(&bits, row + c.fields[label].offset, 4);
      r.cloud.label.push_back(bits);
    }
  }
  return r;
}

bool SameFloat(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return a == b;
}

void ExpectMatchesReference(const Reference& ref, const Cloud& ours) {
  ASSERT_EQ(ours.width, ref.cloud.width);
  ASSERT_EQ(ours.height, ref.cloud.height);
  ASSERT_EQ(ours.points.size(), ref.cloud.points.size());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < ours.points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (!SameFloat(ours.points[i][a], ref.cloud.points[i][a]) && mismatches++ < 5) {
        ADD_FAILURE() << "point " << i << " axis " << a << ": ours " << ours.points[i][a] << " pcl "
                      << ref.cloud.points[i][a];
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
  if (ref.has_color) {
    EXPECT_EQ(ours.rgb, ref.cloud.rgb);
  }
  if (ref.has_label) {
    EXPECT_EQ(ours.label, ref.cloud.label);
  }
}

Reference LoadWithPcl(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  EXPECT_EQ(pcl::io::loadPCDFile(path, blob), 0) << path;
  return FromPcl(blob);
}

class QuietPcl : public ::testing::Environment {
  void SetUp() override { pcl::console::setVerbosityLevel(pcl::console::L_ERROR); }
};
const auto* const kQuiet = ::testing::AddGlobalTestEnvironment(new QuietPcl);

std::vector<std::string> RepositoryFixtures() {
  return {std::string(TEST_DATA_DIR) + "/io/bunny.pcd",
          std::string(TEST_DATA_DIR) + "/io/object_template_0.pcd",
          std::string(TEST_DATA_DIR) + "/io/car6.pcd"};
}

// Every PCD under ../shared/data/fixtures, plus one mOSD object and one mOSD frame.
std::vector<std::string> SharedClouds() {
  std::vector<std::string> paths;
  const fs::path root(SHARED_DATA_DIR);
  if (!fs::is_directory(root / "fixtures")) return paths;
  for (const auto& entry : fs::recursive_directory_iterator(root / "fixtures")) {
    if (entry.path().extension() == ".pcd") paths.push_back(entry.path().string());
  }
  for (const char* rel : {"osd/learn/objects/learn0_obj1.pcd", "osd/learn/frames/learn0.pcd"}) {
    if (fs::exists(root / rel)) paths.push_back((root / rel).string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(PclReference, RepositoryFixturesMatchPcl) {
  for (const std::string& path : RepositoryFixtures()) {
    SCOPED_TRACE(path);
    StatusOr<Cloud> ours = ReadCloudFile(path);
    ASSERT_TRUE(ours.ok()) << ours.status().ToString();
    ExpectMatchesReference(LoadWithPcl(path), *ours);
  }
}

TEST(PclReference, SharedCloudsMatchPcl) {
  const std::vector<std::string> paths = SharedClouds();
  if (paths.empty()) GTEST_SKIP() << "no shared data at " << SHARED_DATA_DIR;
  bool saw_label = false, saw_rgb = false, saw_organized = false;
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    StatusOr<Cloud> ours = ReadCloudFile(path);
    ASSERT_TRUE(ours.ok()) << ours.status().ToString();
    const Reference ref = LoadWithPcl(path);
    ExpectMatchesReference(ref, *ours);
    saw_label |= ref.has_label;
    saw_rgb |= ref.has_color;
    saw_organized |= ours->organized();
  }
  EXPECT_TRUE(saw_label && saw_rgb && saw_organized) << "the shared set lost its variety";
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "_" + std::to_string(::getpid());
}

// PCL writes the same real clouds as binary and binary_compressed; we read PCL's output.
TEST(PclReference, ReadsWhatPclWrites) {
  std::vector<std::string> paths = RepositoryFixtures();
  const fs::path frame = fs::path(SHARED_DATA_DIR) / "osd/learn/frames/learn0.pcd";
  if (fs::exists(frame)) paths.push_back(frame.string());
  for (const std::string& path : paths) {
    pcl::PCLPointCloud2 blob;
    ASSERT_EQ(pcl::io::loadPCDFile(path, blob), 0);
    const Reference ref = FromPcl(blob);
    for (bool compressed : {false, true}) {
      SCOPED_TRACE(path + (compressed ? " as binary_compressed" : " as binary"));
      const std::string out = TempPath("pcl_written.pcd");
      pcl::PCDWriter writer;
      ASSERT_EQ(
          compressed ? writer.writeBinaryCompressed(out, blob) : writer.writeBinary(out, blob), 0);
      StatusOr<Cloud> ours = ReadCloudFile(out);
      std::remove(out.c_str());
      ASSERT_TRUE(ours.ok()) << ours.status().ToString();
      ExpectMatchesReference(ref, *ours);
    }
  }
}

// PCL reads what WritePcd writes (our LZF compressor against PCL's decompressor).
TEST(PclReference, PclReadsWhatWeWrite) {
  std::vector<std::string> paths = RepositoryFixtures();
  const fs::path frame = fs::path(SHARED_DATA_DIR) / "osd/learn/frames/learn0.pcd";
  if (fs::exists(frame)) paths.push_back(frame.string());
  for (const std::string& path : paths) {
    StatusOr<Cloud> cloud = ReadCloudFile(path);
    ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
    for (PcdEncoding e :
         {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
      SCOPED_TRACE(path + " encoding " + std::to_string(static_cast<int>(e)));
      const std::string out = TempPath("ours.pcd");
      ASSERT_TRUE(WritePcdFile(out, *cloud, e).ok());
      Reference ref = LoadWithPcl(out);
      std::remove(out.c_str());
      // PCL parses an ascii rgb of TYPE F as a float number, not as the uint32 of its bits that
      // PCL itself writes; the colour comparison is only meaningful for the binary encodings.
      if (e == PcdEncoding::kAscii) ref.has_color = false;
      ExpectMatchesReference(ref, *cloud);
    }
  }
}

// pcl::io::savePLYFile (ascii and binary; it adds a "camera" element) read by ReadPly.
TEST(PclReference, ReadsPlyWrittenByPcl) {
  const fs::path path = fs::path(SHARED_DATA_DIR) / "osd/learn/objects/learn0_obj1.pcd";
  if (!fs::exists(path)) GTEST_SKIP() << "no shared data at " << SHARED_DATA_DIR;
  pcl::PointCloud<pcl::PointXYZRGB> pcl_cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path.string(), pcl_cloud), 0);
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string out = TempPath("pcl.ply");
    ASSERT_EQ(pcl::io::savePLYFile(out, pcl_cloud, binary), 0);
    StatusOr<Cloud> ours = ReadCloudFile(out);
    std::remove(out.c_str());
    ASSERT_TRUE(ours.ok()) << ours.status().ToString();
    ASSERT_EQ(ours->size(), pcl_cloud.size());
    ASSERT_EQ(ours->rgb.size(), pcl_cloud.size());
    for (std::size_t i = 0; i < pcl_cloud.size(); ++i) {
      const pcl::PointXYZRGB& p = pcl_cloud[i];
      if (binary) {  // ascii PLY prints fewer digits than a float holds
        ASSERT_EQ(ours->points[i], Point(p.x, p.y, p.z)) << i;
      } else {
        ASSERT_TRUE(ours->points[i].isApprox(Point(p.x, p.y, p.z), 1e-5f)) << i;
      }
      ASSERT_EQ(ours->rgb[i], p.rgba & 0xffffffu) << i;
    }
  }
}

// Not a pass/fail criterion: prints our and PCL's time for one 640x480 binary_compressed frame.
TEST(PclReference, ReportsFrameReadTime) {
  const fs::path frame = fs::path(SHARED_DATA_DIR) / "osd/learn/frames/learn0.pcd";
  if (!fs::exists(frame)) GTEST_SKIP() << "no shared data at " << SHARED_DATA_DIR;
  using Clock = std::chrono::steady_clock;
  constexpr int kRuns = 10;
  auto t0 = Clock::now();
  for (int i = 0; i < kRuns; ++i) ASSERT_TRUE(ReadCloudFile(frame.string()).ok());
  auto t1 = Clock::now();
  for (int i = 0; i < kRuns; ++i) {
    pcl::PCLPointCloud2 blob;
    ASSERT_EQ(pcl::io::loadPCDFile(frame.string(), blob), 0);
  }
  auto t2 = Clock::now();
  const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
  std::printf("640x480 binary_compressed frame: ours %.2f ms, pcl (PCLPointCloud2) %.2f ms\n",
              ms(t1 - t0) / kRuns, ms(t2 - t1) / kRuns);
  RecordProperty("ours_ms", std::to_string(ms(t1 - t0) / kRuns));
}

}  // namespace
}  // namespace affordance::core
