// `affordance eval` through the real binary, in every mode (client/eval_command.cc: train/test,
// --cv, --split, --all-methods, --scenes, --views, --crops, --crop-frames, --sensors): --json
// prints one document (also as `affordance --json eval`), --report DIR writes that document as
// report.json and the text as report.md whichever mode ran; the classification report lists the
// misclassified objects with a thumbnail each and says how many instances IB2 kept; each mode's
// document has the shape documented in docs/CLI.md; usage errors are JSON with --json. Inputs
// are the small fixtures in tests/data (no ../shared needed).
#include <cairo.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"
#include "daemon_process.h"
#include "json_doc.h"

namespace affordance::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kRoot = fs::path(TEST_DATA_DIR).parent_path().parent_path().string();
const std::string kFrame = std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd";

class CliEvalTest : public ::testing::Test {
 protected:
  void SetUp() override { WriteFile(dir_.File("frames.csv"), "file\n" + kFrame + "\n"); }
  std::string Manifest() const { return SampleDir() + "/manifest.csv"; }
  // mOSD's layout for --crops: frames/<frame>.pcd and objects/<frame>_obj<k>.pcd (the points of
  // object k, per-point label div 10), two copies of the sample frame (two boxes) so that folds
  // split by frame.
  std::string CropIndex() const {
    fs::create_directories(dir_.File("crops/frames"));
    fs::create_directories(dir_.File("crops/objects"));
    auto frame = core::ReadCloudFile(kFrame);
    EXPECT_TRUE(frame.ok()) << frame.status().ToString();
    std::string index = "file,label\n";
    std::set<std::uint32_t> objects;  // every object of the frame (0 is the background)
    for (std::uint32_t label : frame->label)
      if (label / 10 != 0) objects.insert(label / 10);
    for (const std::string name : {"learnA", "learnB"}) {
      fs::copy_file(kFrame, dir_.File("crops/frames/" + name + ".pcd"));
      for (const std::uint32_t object : objects) {
        core::Cloud cut;
        for (std::size_t i = 0; i < frame->size(); ++i) {
          if (frame->label[i] / 10 == object && frame->points[i].allFinite())
            cut.points.push_back(frame->points[i]);
        }
        cut.width = static_cast<std::uint32_t>(cut.points.size());
        const std::string file = "objects/" + name + "_obj" + std::to_string(object) + ".pcd";
        EXPECT_TRUE(core::WritePcdFile(dir_.File("crops/" + file), cut).ok());
        index += file + ",box\n";
      }
    }
    WriteFile(dir_.File("crops/index.csv"), index);
    return dir_.File("crops/index.csv");
  }

  // Runs the mode with --json --report, then as text with --report; checks both ways agree, and
  // the document against docs/CLI.md's ```json <doc> block when `doc` is given.
  json RunMode(const std::string& name, const std::vector<std::string>& mode_args,
               const std::string& title, const std::string& doc = "") {
    std::vector<std::string> args = {"eval"};
    args.insert(args.end(), mode_args.begin(), mode_args.end());
    std::vector<std::string> as_json = args;
    as_json.insert(as_json.end(), {"--json", "--report", dir_.File(name + "_json")});
    const CommandResult r = RunCli(as_json);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const json document = json::parse(r.out, nullptr, false);
    EXPECT_FALSE(document.is_discarded()) << name << ": " << r.out;
    EXPECT_EQ(json::parse(ReadFile(dir_.File(name + "_json/report.json")), nullptr, false),
              document)
        << name;
    std::vector<std::string> global_json = {"--json"};
    global_json.insert(global_json.end(), args.begin(), args.end());
    const CommandResult global = RunCli(global_json);
    EXPECT_FALSE(json::parse(global.out, nullptr, false).is_discarded())
        << name << " with the global --json: " << global.out;

    std::vector<std::string> as_text = args;
    as_text.insert(as_text.end(), {"--report", dir_.File(name + "_text")});
    const CommandResult text = RunCli(as_text);
    EXPECT_EQ(text.exit_code, 0) << name << ": " << text.err;
    EXPECT_TRUE(json::parse(text.out, nullptr, false).is_discarded()) << name << ": " << text.out;
    const std::string md = ReadFile(dir_.File(name + "_text/report.md"));
    EXPECT_EQ(md.rfind("# " + title + "\n", 0), 0u) << name << ": " << md;
    EXPECT_TRUE(fs::exists(dir_.File(name + "_text/report.json"))) << name;
    if (!doc.empty()) {
      const auto examples = DocumentedExamples(kRoot + "/docs/CLI.md");
      EXPECT_TRUE(examples.count(doc)) << "docs/CLI.md has no ```json " << doc << " block";
      if (examples.count(doc)) {
        EXPECT_EQ(ShapeDiff(Shape(examples.at(doc)), Shape(document), doc), "") << r.out;
      }
    }
    return document;
  }
  TempDir dir_;
};

TEST_F(CliEvalTest, ScenesWriteTheirJsonAndTheirReport) {
  const json j = RunMode("scenes", {"--scenes", dir_.File("frames.csv")}, "Scene segmentation");
  EXPECT_EQ(j["frames"], 1);
  EXPECT_EQ(j["objects"], 2);  // the frame's two ground-truth boxes
  EXPECT_NE(ReadFile(dir_.File("scenes_text/report.md")).find("1 frames, 2 objects"),
            std::string::npos);
  const json classified =
      RunMode("scenes_classified", {"--scenes", dir_.File("frames.csv"), "--train", Manifest()},
              "Scene segmentation");
  EXPECT_EQ(classified["n_train"], 8);
  EXPECT_EQ(classified["stored"], 8);  // the default learner (kNN) keeps every instance
}

TEST_F(CliEvalTest, ViewsWriteTheirJsonAndTheirReport) {
  const json j = RunMode("views", {"--views", "--train", Manifest(), "--cv", "2"},
                         "Multi-view fusion", "eval-views");
  EXPECT_EQ(j["objects"], 8);
  EXPECT_FALSE(j["cells"].empty());
}

TEST_F(CliEvalTest, SensorsWriteTheirJsonAndTheirReport) {
  const json j = RunMode("sensors", {"--sensors", "--train", Manifest(), "--cv", "2"},
                         "Other views and sensors", "eval-sensors");
  EXPECT_EQ(j["objects"], 8);
  EXPECT_FALSE(j["rows"].empty());
}

TEST_F(CliEvalTest, CropFramesWriteTheirJsonAndTheirReport) {
  const json j = RunMode("crop_frames", {"--crop-frames", dir_.File("frames.csv")},
                         "Object isolation of crops", "eval-crop-frames");
  EXPECT_EQ(j["crops"], 2);
}

TEST_F(CliEvalTest, CropsWriteTheirJsonAndTheirReport) {
  const json j =
      RunMode("crops", {"--crops", CropIndex(), "--cv", "2"}, "Detector-style crops", "eval-crops");
  EXPECT_EQ(j["frames"], 2);
  EXPECT_EQ(j["objects"], 4) << j["skipped"].dump();
}

TEST_F(CliEvalTest, CrossValidationSplitAndAllMethodsWriteTheirJsonAndTheirReport) {
  EXPECT_EQ(RunMode("cv", {"--train", Manifest(), "--cv", "2"}, "Evaluation")["folds"], 2);
  EXPECT_EQ(RunMode("split", {"--train", Manifest(), "--split"}, "Evaluation")["n_train"], 4);
  const json all = RunMode("all",
                           {"--train", Manifest(), "--test", SampleDir() + "/heldout.csv",
                            "--all-methods", "--skip-icp"},
                           "Evaluation");
  EXPECT_GE(all["runs"].size(), 20u);
  EXPECT_TRUE(fs::exists(dir_.File("all_text/methods.svg")));
}

// Every answer that was not the truth is listed (JSON, text, report.md) with a thumbnail; the
// text says how many instances IB2 kept, in words.
TEST_F(CliEvalTest, TrainTestListsTheMisclassifiedWithThumbnailsAndWhatIb2Kept) {
  const json j = RunMode("ib2",
                         {"--train", Manifest(), "--test", SampleDir() + "/heldout.csv",
                          "--learner", "ib2", "--k", "1"},
                         "Evaluation", "eval");
  int off_diagonal = 0;
  for (const auto& [truth, row] : j["confusion"].items())
    for (const auto& [answered, count] : row.items())
      if (truth != answered) off_diagonal += count.get<int>();
  ASSERT_EQ(j["misclassified"].size(), static_cast<std::size_t>(off_diagonal));
  ASSERT_EQ(j["outcomes"].size(), 4u);
  for (const json& o : j["outcomes"]) {  // a file is "file", as in every other answer
    EXPECT_TRUE(o.contains("file")) << o;
    EXPECT_FALSE(o.contains("path")) << o;
  }
  EXPECT_EQ(j["n_test"].get<int>() - j["misclassified"].size(),
            static_cast<std::size_t>(std::lround(j["accuracy"].get<double>() * 4)));
  const std::string md = ReadFile(dir_.File("ib2_text/report.md"));
  int n = 0;
  for (const json& m : j["misclassified"]) {
    EXPECT_NE(m["truth"], m["answered"]);
    const std::string stem = fs::path(m["file"].get<std::string>()).stem().string();
    char name[64];
    std::snprintf(name, sizeof name, "misclassified/%03d_%s.png", ++n, stem.c_str());
    EXPECT_NE(md.find(std::string("](") + name + ")"), std::string::npos) << md;
    cairo_surface_t* png =
        cairo_image_surface_create_from_png(dir_.File("ib2_text/" + std::string(name)).c_str());
    EXPECT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS) << name;
    EXPECT_GE(cairo_image_surface_get_width(png), 200);
    cairo_surface_destroy(png);
  }
  const std::regex kept(R"(IB2 kept (\d+) of 8 training instances \(\d+%\))");
  std::smatch m;
  const std::string text = RunCli({"eval", "--train", Manifest(), "--test",
                                   SampleDir() + "/heldout.csv", "--learner", "ib2", "--k", "1"})
                               .out;
  ASSERT_TRUE(std::regex_search(text, m, kept)) << text;
  EXPECT_EQ(std::stoi(m[1]), j["stored"].get<int>());
  EXPECT_TRUE(std::regex_search(md, kept)) << md;
  const std::string cv =
      RunCli({"eval", "--train", Manifest(), "--cv", "2", "--learner", "ib2"}).out;
  EXPECT_TRUE(std::regex_search(
      cv,
      std::regex(
          R"(IB2 kept [\d.]+ of 4 training instances \(\d+%\) per fold, on average over 2 folds)")))
      << cv;
}

TEST_F(CliEvalTest, UsageErrorsAreJsonWithJsonAndExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"eval", "--json"},
        {"--json", "eval", "--train", SampleDir() + "/manifest.csv"},
        {"eval", "--json", "--views"},
        {"eval", "--json", "--train", "m.csv", "--cv", "1"}}) {  // a parse error
    const CommandResult r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    const json error = json::parse(r.out, nullptr, false);
    EXPECT_EQ(error["error"]["code"], "USAGE") << r.out;
  }
  const CommandResult missing =
      RunCli({"eval", "--json", "--train", dir_.File("absent.csv"), "--cv", "2"});
  EXPECT_EQ(missing.exit_code, 5);
  EXPECT_EQ(json::parse(missing.out, nullptr, false)["error"]["code"], "NOT_FOUND") << missing.out;
  const CommandResult unwritable = RunCli({"eval", "--json", "--scenes", dir_.File("frames.csv"),
                                           "--report", dir_.File("frames.csv") + "/sub"});
  EXPECT_NE(unwritable.exit_code, 0);
  EXPECT_TRUE(json::parse(unwritable.out, nullptr, false).contains("error")) << unwritable.out;
}

}  // namespace
}  // namespace affordance::testing
