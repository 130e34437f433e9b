// `affordance export` through the real binaries: an instance given back as taught (--as-taught)
// is the file it was taught from, point for point, read back by PCL; without it, the stored
// (preprocessed) cloud; usage and not-found errors; an instance whose taught cloud is missing
// from the store is skipped by a directory export and NOT_FOUND for a single one.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "daemon_process.h"
#include "suite_daemon.h"
#include "tests/storage/test_util.h"

namespace affordance::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

pcl::PointCloud<pcl::PointXYZRGB> LoadWithPcl(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  EXPECT_EQ(pcl::io::loadPCDFile(path, cloud), 0) << path;
  return cloud;
}

// Same organisation and every point the same (NaN where the other is NaN), colours included.
void ExpectSameCloud(const std::string& expected_path, const std::string& actual_path) {
  const auto expected = LoadWithPcl(expected_path);
  const auto actual = LoadWithPcl(actual_path);
  ASSERT_GT(expected.size(), 0u);
  ASSERT_EQ(actual.size(), expected.size());
  EXPECT_EQ(actual.width, expected.width);
  EXPECT_EQ(actual.height, expected.height);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& e = expected[i];
    const auto& a = actual[i];
    for (int axis = 0; axis < 3; ++axis) {
      const float ev = e.data[axis], av = a.data[axis];
      if (std::isnan(ev)) {
        EXPECT_TRUE(std::isnan(av)) << "point " << i;
      } else {
        EXPECT_EQ(av, ev) << "point " << i << " axis " << axis;
      }
    }
    EXPECT_EQ(a.rgba, e.rgba) << "point " << i;
    if (::testing::Test::HasFailure()) return;
  }
}

class CliExportTest : public SuiteDaemonTest<CliExportTest> {
 protected:
  static void SetUpTestSuite() {
    StartSuiteDaemon("metrics:\n  listen: ''\ncapture:\n  enabled: false\n");
  }
  static std::int64_t Teach(const std::string& file, const std::string& label) {
    const CommandResult taught = Cli({"--json", "teach", file, "--label", label, "--force-store"});
    EXPECT_EQ(taught.exit_code, 0) << taught.err;
    return JsonOf(taught)["id"].get<std::int64_t>();
  }
};

TEST_F(CliExportTest, AsTaughtGivesBackTheTaughtFilePointForPoint) {
  const std::string taught_file = SampleDir() + "/learn9_obj1.pcd";  // 5696 points with colour
  const std::int64_t id = Teach(taught_file, "export_taught");
  const std::string id_text = std::to_string(id);

  const CommandResult full =
      Cli({"--json", "export", id_text, dir_->File("full.pcd"), "--as-taught"});
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const json answer = JsonOf(full);
  EXPECT_EQ(answer["id"], id);
  EXPECT_EQ(answer["file"], dir_->File("full.pcd"));
  EXPECT_TRUE(answer["as_taught"].get<bool>());
  EXPECT_EQ(answer["point_count"], LoadWithPcl(taught_file).size());
  ExpectSameCloud(taught_file, dir_->File("full.pcd"));

  // Without --as-taught: the stored cloud, as `show` counts it, downsampled from the taught one.
  const json stored = JsonOf(Cli({"--json", "export", id_text, dir_->File("stored.pcd")}));
  EXPECT_FALSE(stored["as_taught"].get<bool>());
  const json shown = JsonOf(Cli({"--json", "show", id_text}));
  EXPECT_EQ(stored["point_count"], shown["point_count"]);
  EXPECT_EQ(LoadWithPcl(dir_->File("stored.pcd")).size(), shown["point_count"].get<std::size_t>());
  EXPECT_LT(shown["point_count"].get<std::size_t>(), LoadWithPcl(taught_file).size());
  Cli({"forget", "--id", id_text});
}

TEST_F(CliExportTest, ADirectoryExportAsTaughtHoldsEveryTaughtFileAndAManifest) {
  const std::string a = SampleDir() + "/learn8_obj2.pcd", b = SampleDir() + "/learn44_obj3.pcd";
  const std::int64_t id_a = Teach(a, "export_dir_a"), id_b = Teach(b, "export_dir_b");
  const CommandResult r = Cli({"--json", "export", "--as-taught", dir_->File("all")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(JsonOf(r)["skipped"], json::array());
  EXPECT_TRUE(JsonOf(r)["as_taught"].get<bool>());
  ExpectSameCloud(a, dir_->File("all/instance_" + std::to_string(id_a) + ".pcd"));
  ExpectSameCloud(b, dir_->File("all/instance_" + std::to_string(id_b) + ".pcd"));
  const std::string manifest = ReadFile(dir_->File("all/manifest.csv"));
  EXPECT_NE(manifest.find("instance_" + std::to_string(id_a) + ".pcd,export_dir_a\n"),
            std::string::npos)
      << manifest;
  Cli({"forget", "--id", std::to_string(id_a)});
  Cli({"forget", "--id", std::to_string(id_b)});
}

TEST_F(CliExportTest, ABadIdIsAUsageErrorAndAnUnknownOneIsNotFound) {
  const CommandResult word = Cli({"export", "mug", dir_->File("x.pcd")});
  EXPECT_EQ(word.exit_code, 2);
  EXPECT_NE(word.err.find("not an instance id"), std::string::npos) << word.err;
  EXPECT_EQ(Cli({"export", "0", dir_->File("x.pcd")}).exit_code, 2);
  EXPECT_EQ(Cli({"export", "987654", dir_->File("x.pcd"), "--as-taught"}).exit_code, 5);
  EXPECT_EQ(Cli({"export", "987654", dir_->File("x.pcd")}).exit_code, 5);
  EXPECT_FALSE(fs::exists(dir_->File("x.pcd")));
  EXPECT_EQ(Cli({"export"}).exit_code, 2);
  // --help names both forms.
  EXPECT_NE(RunCli({"export", "--help"}).out.find(" export [OPTIONS] DIR|ID [FILE]\n"),
            std::string::npos);
  EXPECT_EQ(Cli({"export", "1", "a.pcd", "b.pcd"}).exit_code, 2);
  // A file that cannot be written: exit 1, as the table says.
  const std::int64_t id = Teach(SampleDir() + "/learn9_obj1.pcd", "export_unwritable");
  EXPECT_EQ(Cli({"export", std::to_string(id), dir_->File("no/such/dir/x.pcd")}).exit_code, 1);
  Cli({"forget", "--id", std::to_string(id)});
}

// An instance the store holds no taught cloud for (one taught before the store kept them).
TEST_F(CliExportTest, AnInstanceWithoutATaughtCloudIsNotFoundAndSkippedInADirectory) {
  const std::int64_t id = Teach(SampleDir() + "/learn9_obj1.pcd", "export_missing");
  storage::testing::RawDatabase(daemon_->store_path())
      .Exec("DELETE FROM taught_clouds WHERE instance_id = " + std::to_string(id));
  const CommandResult one =
      Cli({"--json", "export", std::to_string(id), dir_->File("gone.pcd"), "--as-taught"});
  EXPECT_EQ(one.exit_code, 5);
  EXPECT_NE(one.err.find("without --as-taught"), std::string::npos) << one.err;
  EXPECT_EQ(JsonOf(one)["error"]["code"], "NOT_FOUND");
  const json dir = JsonOf(Cli({"--json", "export", "--as-taught", dir_->File("partial")}));
  EXPECT_EQ(dir["skipped"], json::array({id})) << dir.dump();
  EXPECT_FALSE(fs::exists(dir_->File("partial/instance_" + std::to_string(id) + ".pcd")));
  // Its stored cloud is still there.
  EXPECT_EQ(Cli({"export", std::to_string(id), dir_->File("kept.pcd")}).exit_code, 0);
  Cli({"forget", "--id", std::to_string(id)});
}

}  // namespace
}  // namespace affordance::testing
