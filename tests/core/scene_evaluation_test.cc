// EvaluateScenes and ClassifyScene. Manifest readers against small files written here; the
// end-to-end protocol on the real mOSD frames (skipped without ../shared/data): teach the
// labelled objects cut from the EVEN frames, then segment and classify the ODD frames and score
// every ground-truth object a segment recovers against its label from learn/index.csv.
#include "core/eval/scene_evaluation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "core/eval/evaluation.h"
#include "core/io/manifest.h"

namespace affordance::core {
namespace {

namespace fs = std::filesystem;
const std::string kLearn = std::string(SHARED_DATA_DIR) + "/osd/learn";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / ("scene_eval_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(SceneManifest, ResolvesFilesRelativeToTheManifest) {
  const std::string path = WriteTemp("frames.csv", "id,file\n1,frames/a.pcd\n2,/abs/b.pcd\n\n");
  StatusOr<std::vector<std::string>> files = ReadSceneManifest(path);
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  ASSERT_EQ(files->size(), 2u);
  EXPECT_EQ((*files)[0], fs::path(path).parent_path().string() + "/frames/a.pcd");
  EXPECT_EQ((*files)[1], "/abs/b.pcd");
}

TEST(SceneManifest, RejectsMissingColumnsAndFiles) {
  EXPECT_EQ(ReadSceneManifest(WriteTemp("nofile.csv", "path\nx.pcd\n")).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadSceneManifest(WriteTemp("empty.csv", "")).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadSceneManifest("/nonexistent/scene.csv").status().code(), StatusCode::kNotFound);
}

TEST(ObjectLabelsCsv, MapsFrameAndObjectToSortedLabels) {
  const std::string path =
      WriteTemp("index.csv",
                "file,label,frame,object\na,box,learn0,1\nb,\"cup;box\",learn0,2\nc,,learn1,1\n");
  StatusOr<ObjectLabels> labels = ReadObjectLabels(path);
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();
  EXPECT_EQ(labels->size(), 2u);  // the unlabelled row is skipped
  EXPECT_EQ(labels->at({"learn0", 1}), std::vector<std::string>{"box"});
  EXPECT_EQ(labels->at({"learn0", 2}), (std::vector<std::string>{"box", "cup"}));
  EXPECT_EQ(
      ReadObjectLabels(WriteTemp("bad.csv", "frame,object,label\nf,x1,box\n")).status().code(),
      StatusCode::kInvalidArgument);
}

TEST(EvaluateScenes, FailsWhenNoFrameCanBeRead) {
  StatusOr<SceneEvalReport> report = EvaluateScenes({"/nonexistent/a.pcd"}, {});
  EXPECT_EQ(report.status().code(), StatusCode::kInvalidArgument);
}

int FrameNumber(const std::string& path) {
  std::smatch m;
  const std::string name = fs::path(path).filename().string();
  return std::regex_search(name, m, std::regex("learn([0-9]+)")) ? std::stoi(m[1]) : -1;
}

std::vector<std::string> Frames(bool odd_only) {
  std::vector<std::string> frames;
  for (const auto& e : fs::directory_iterator(kLearn + "/frames")) {
    if (e.path().extension() != ".pcd") continue;
    if (!odd_only || FrameNumber(e.path().string()) % 2 == 1) frames.push_back(e.path().string());
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

void PrintReport(const char* title, const SceneEvalReport& r) {
  std::printf(
      "%s: frames %d objects %d predicted %d recovered %d recall@0.5 %.3f over %d under %d "
      "fp %d segment ms p50 %.1f p99 %.1f\n",
      title, r.frames, r.objects, r.predicted, r.recovered, r.recall_iou50, r.over_segmented,
      r.under_segmented, r.false_positives, r.segment_ms_p50, r.segment_ms_p99);
  if (r.classified) {
    std::printf(
        "  classification: labelled %d recovered %d correct %d accuracy %.3f (end-to-end %.3f) "
        "ClassifyScene ms p50 %.1f p99 %.1f\n",
        r.labelled_objects, r.labelled_recovered, r.correct, r.accuracy, r.end_to_end_accuracy,
        r.classify_ms_p50, r.classify_ms_p99);
    for (const auto& [truth, row] : r.confusion) {
      for (const auto& [predicted, n] : row) {
        std::printf("  %-10s -> %-10s %d\n", truth.c_str(), predicted.c_str(), n);
      }
    }
  }
  for (const std::string& s : r.skipped) std::printf("  skipped %s\n", s.c_str());
}

TEST(EvaluateScenes, TeachEvenFramesClassifyOddFramesEndToEnd) {
  if (!fs::exists(kLearn + "/labeled.csv")) GTEST_SKIP() << "mOSD data absent: " << kLearn;
  StatusOr<std::vector<ManifestEntry>> entries = ReadManifest(kLearn + "/labeled.csv");
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  std::vector<ManifestEntry> even, all = *entries;
  for (const ManifestEntry& e : all) {
    if (FrameNumber(e.file) % 2 == 0) even.push_back(e);
  }
  EvalOptions eval;
  eval.threads = 2;
  std::vector<std::string> skipped;
  const std::vector<Sample> samples = DescribeAll(even, eval, &skipped);
  ASSERT_TRUE(skipped.empty()) << skipped.front();
  Learner learner(eval.learner);
  for (const Sample& s : samples) ASSERT_TRUE(learner.Teach(s.representation, s.labels).ok());
  StatusOr<ObjectLabels> labels = ReadObjectLabels(kLearn + "/index.csv");
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();

  SceneEvalOptions options;
  options.pipeline = eval.pipeline;
  StatusOr<SceneEvalReport> report = EvaluateScenes(Frames(true), options, &learner, &*labels);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  std::printf("knowledge base: %zu objects from even frames\n", learner.size());
  PrintReport("odd frames", *report);
  EXPECT_TRUE(report->skipped.empty());
  EXPECT_GT(report->labelled_recovered, 20);
  // Two classes (box, cylinder): chance is ~0.5; the study's shapes separate them well.
  EXPECT_GE(report->accuracy, 0.75);
}

TEST(EvaluateScenes, ClassifySceneLatencyAgainstTheWholeKnowledgeBase) {
  if (!fs::exists(kLearn + "/labeled.csv")) GTEST_SKIP() << "mOSD data absent: " << kLearn;
  StatusOr<std::vector<ManifestEntry>> entries = ReadManifest(kLearn + "/labeled.csv");
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  EvalOptions eval;
  eval.threads = 2;
  const std::vector<Sample> samples = DescribeAll(*entries, eval, nullptr);
  Learner learner(eval.learner);
  for (const Sample& s : samples) ASSERT_TRUE(learner.Teach(s.representation, s.labels).ok());
  SceneEvalOptions options;
  options.pipeline = eval.pipeline;
  StatusOr<SceneEvalReport> report = EvaluateScenes(Frames(false), options, &learner);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  std::printf("knowledge base: %zu objects (all labelled)\n", learner.size());
  PrintReport("all frames", *report);
  EXPECT_EQ(report->frames, 45);
  EXPECT_GT(report->classify_ms_p50, 0);  // measured, not bounded: no absolute times in tests
}

}  // namespace
}  // namespace affordance::core
