#include "client/eval_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "client/connection.h"
#include "client/eval_furniture.h"
#include "client/eval_generalisation.h"
#include "client/eval_output.h"
#include "client/eval_report.h"
#include "client/mesh_entries.h"
#include "client/option_checks.h"
#include "config/config_loader.h"
#include "core/eval/evaluation.h"
#include "core/eval/scene_evaluation.h"
#include "core/eval/self_views.h"
#include "core/eval/view_fusion_evaluation.h"
#include "core/learning/learner_config_check.h"
#include "core/similarity/similarity_memo.h"

namespace affordance::client {
namespace {

using core::EvalOptions;
using core::EvalReport;

struct EvalArgs {
  std::string train, test, report_dir, scenes, object_labels;
  int cv = 0;
  bool split = false;
  bool json = false;
  bool all_methods = false;
  bool skip_icp = false;
  bool no_memo = false;
  bool views = false;
  float view_max_rotation_deg = 5.f;
  float view_max_shift_m = 0.02f;
  std::string similarity = "cascade";
  std::string rerank = "primgeom-heuristic";
  std::string learner = "knn";
  int k = 3;
  int shortlist = 16;
  float voxel = 0.01f;
  int threads = 2;
  unsigned seed = 1;
  bool optimal_pairing = false;
  bool study_primgeom = false;
  int max_primitives = -1;
  int mesh_views = 12;
  core::SelfViewOptions self_views;
  float mesh_scale = 1.f;
  bool mesh_y_up = false;
  CropEvalArgs crops;
  bool sensors = false;
  bool furniture = false;
  FurnitureEvalArgs furniture_args;
  float view_angle_deg = 30.f;
  bool no_isolation = false;
  std::string isolation_pick = "largest";
  core::OpenSetConfig open_set;
  bool no_open_set = false;
  // --config FILE: the daemon's configuration, loaded and validated as the daemon does; then the
  // options below come from it and the flags that would change them are refused (`overriding`).
  std::string config_file;
  std::vector<std::string> overriding;
  core::SceneConfig scene;        // --scenes
  core::ViewFusionConfig fusion;  // --views
};

// The flags that shape what is measured (pipeline, learner, open set): with --config the file
// decides them, as it does for the daemon.
constexpr const char* kModelFlags[] = {"--similarity",
                                       "--rerank",
                                       "--learner",
                                       "--k",
                                       "--shortlist",
                                       "--voxel",
                                       "--max-primitives",
                                       "--optimal-pairing",
                                       "--study-primgeom",
                                       "--no-isolation",
                                       "--isolation-pick",
                                       "--no-open-set",
                                       "--per-label-scale",
                                       "--novelty-neighbours",
                                       "--novelty-quantile",
                                       "--novelty-factor",
                                       "--min-agreement",
                                       "--min-confidence",
                                       "--novel-weight",
                                       "--novelty-gate-slope",
                                       "--novelty-gate-centre",
                                       "--surface-test",
                                       "--surface-quantile"};

// What the daemon configured by `path` would run: its file, through the daemon's loader and its
// validation (config::ValidateDaemonConfig).
core::StatusOr<server::DaemonConfig> LoadCheckedDaemonConfig(const std::string& path) {
  AFF_ASSIGN_OR_RETURN(server::DaemonConfig config, config::LoadDaemonConfigFile(path));
  AFF_RETURN_IF_ERROR(config::ValidateDaemonConfig(config));
  return config;
}

nlohmann::json ToJson(const EvalReport& r) {
  nlohmann::json j;
  j["similarity"] = r.similarity;
  j["learner"] = r.learner;
  j["folds"] = r.folds;
  j["accuracy"] = r.accuracy;
  j["n_train"] = r.n_train;
  j["n_test"] = r.n_test;
  j["stored"] = r.stored;
  j["stored_fraction"] = r.n_train ? double(r.stored) / r.n_train : 0.0;
  j["describe_s"] = r.describe_s;
  j["train_s"] = r.train_s;
  j["test_s"] = r.test_s;
  j["ms_per_query"] = r.ms_per_query;
  j["per_label"] = nlohmann::json::object();
  for (const auto& [label, s] : r.per_label)
    j["per_label"][label] = {
        {"precision", s.precision}, {"recall", s.recall}, {"support", s.support}};
  j["confusion"] = nlohmann::json::object();
  for (const auto& [truth, row] : r.confusion)
    for (const auto& [pred, count] : row) j["confusion"][truth][pred] = count;
  j["skipped"] = r.skipped;
  const core::OpenSetMetrics m = core::ComputeOpenSetMetrics(r.outcomes);
  j["accuracy_known"] = m.accuracy_known;
  j["rejected_known"] = m.rejected_known;
  j["ece"] = m.ece;
  j["ece_known"] = m.ece_known;
  j["calibrate_s"] = r.calibrate_s;
  if (m.foreign > 0) {
    j["n_known"] = m.known;
    j["n_foreign"] = m.foreign;
    j["rejected_foreign"] = m.rejected_foreign;
    j["auroc"] = m.auroc;
  }
  j["misclassified"] = nlohmann::json::array();
  for (const core::Misclassified& m : r.misclassified)
    j["misclassified"].push_back({{"file", m.path},
                                  {"truth", m.truth},
                                  {"answered", m.answered},
                                  {"confidence", m.confidence}});
  j["outcomes"] = nlohmann::json::array();
  for (const core::OpenSetOutcome& o : r.outcomes)
    j["outcomes"].push_back({{"file", o.path},
                             {"foreign", o.foreign},
                             {"confidence", o.confidence},
                             {"rejected", o.rejected},
                             {"nearest_right", o.nearest_right},
                             {"novelty_ratio", o.novelty_ratio},
                             {"surface_ratio", o.surface_ratio},
                             {"agreement", o.agreement}});
  return j;
}

std::string HumanText(const EvalReport& r) {
  std::string text;
  AppendFormat(&text,
               "similarity %s, learner %s, %s\naccuracy %.2f%% (%d/%d)\n%s\ndescribe %.2f s  "
               "train %.2f s  test %.2f s  %.2f ms/query\n",
               r.similarity.c_str(), r.learner.c_str(),
               r.folds > 1 ? (std::to_string(r.folds) + "-fold CV").c_str() : "train/test",
               100 * r.accuracy, r.correct, r.n_test, core::KeptSummary(r).c_str(), r.describe_s,
               r.train_s, r.test_s, r.ms_per_query);
  text += "\nlabel            precision  recall  support\n";
  for (const auto& [label, s] : r.per_label) {
    AppendFormat(&text, "%-16s %9.3f  %6.3f  %7d\n", label.c_str(), s.precision, s.recall,
                 s.support);
  }
  const core::OpenSetMetrics m = core::ComputeOpenSetMetrics(r.outcomes);
  AppendFormat(&text,
               "open set: %d known, %d foreign; accuracy_known %.3f, rejected_known %.3f, "
               "rejected_foreign %.3f, auroc %.3f, ece %.3f (known only %.3f)\n",
               m.known, m.foreign, m.accuracy_known, m.rejected_known, m.rejected_foreign, m.auroc,
               m.ece, m.ece_known);
  text += "\n" + ConfusionMarkdown(r);
  if (!r.misclassified.empty()) text += "\nmisclassified:\n";
  for (const core::Misclassified& x : r.misclassified)
    AppendFormat(&text, "  %s: true %s, answered %s (confidence %.2f)\n", x.path.c_str(),
                 x.truth.c_str(), x.answered.empty() ? "-" : x.answered.c_str(), x.confidence);
  for (const auto& s : r.skipped) text += "skipped: " + s + "\n";
  return text;
}

nlohmann::json SceneJson(const core::SceneEvalReport& r) {
  nlohmann::json j = {{"frames", r.frames},
                      {"objects", r.objects},
                      {"predicted", r.predicted},
                      {"recovered", r.recovered},
                      {"recall_iou50", r.recall_iou50},
                      {"over_segmented", r.over_segmented},
                      {"under_segmented", r.under_segmented},
                      {"false_positives", r.false_positives},
                      {"segment_ms_p50", r.segment_ms_p50},
                      {"segment_ms_p99", r.segment_ms_p99},
                      {"skipped", r.skipped}};
  if (r.classified) {
    j["labelled_objects"] = r.labelled_objects;
    j["labelled_recovered"] = r.labelled_recovered;
    j["correct"] = r.correct;
    j["accuracy"] = r.accuracy;
    j["end_to_end_accuracy"] = r.end_to_end_accuracy;
    j["classify_ms_p50"] = r.classify_ms_p50;
    j["classify_ms_p99"] = r.classify_ms_p99;
    for (const auto& [truth, row] : r.confusion)
      for (const auto& [pred, count] : row) j["confusion"][truth][pred] = count;
  }
  return j;
}

// Reports a failure (one JSON document with --json) and returns the exit code: 5 when a file or
// manifest was not found, 3 for bad input.
int Fail(const EvalArgs& args, const core::Status& st) { return FailEval(args.json, st); }

// A usage error (exit 2), as every command reports one (JSON too with --json).
int FailUsage(const EvalArgs& args, const std::string& message) {
  SetJsonErrors(args.json);
  return ReportUsage("eval: " + message);
}

// `eval --scenes FRAMES.csv [--train OBJECTS.csv --object-labels INDEX.csv]`.
int RunScenes(const EvalArgs& args, const EvalOptions& options) {
  auto fail = [&](const core::Status& st) { return Fail(args, st); };
  auto frames = core::ReadSceneManifest(args.scenes);
  if (!frames.ok()) return fail(frames.status());
  core::SceneEvalOptions scene_options;
  scene_options.pipeline = options.pipeline;
  scene_options.scene = args.scene;
  scene_options.read_limits = options.read_limits;
  std::unique_ptr<core::Learner> learner;
  int n_train = 0;
  std::optional<core::ObjectLabels> labels;
  if (!args.train.empty()) {
    auto entries = core::ReadManifest(args.train);
    if (!entries.ok()) return fail(entries.status());
    learner = std::make_unique<core::Learner>(options.learner);
    for (const core::Sample& s : core::DescribeAll(*entries, options, nullptr)) {
      (void)learner->Teach(s.representation, s.labels);
      ++n_train;
    }
    if (!args.object_labels.empty()) {
      auto read = core::ReadObjectLabels(args.object_labels);
      if (!read.ok()) return fail(read.status());
      labels = std::move(read).value();
    }
  }
  auto report =
      core::EvaluateScenes(*frames, scene_options, learner.get(), labels ? &*labels : nullptr);
  if (!report.ok()) return fail(report.status());
  EvalOutput output{"Scene segmentation", SceneJson(*report), "", "", nullptr};
  std::string* text = &output.text;
  const core::SceneEvalReport& r = *report;
  AppendFormat(text,
               "%d frames, %d objects, %d segmented: %d recovered (recall at IoU 0.5 %.3f), %d "
               "over-segmented, %d under-segmented, %d false positives; segmentation p50 %.1f ms, "
               "p99 %.1f ms\n",
               r.frames, r.objects, r.predicted, r.recovered, r.recall_iou50, r.over_segmented,
               r.under_segmented, r.false_positives, r.segment_ms_p50, r.segment_ms_p99);
  if (r.classified) {
    EvalReport taught;  // for the plain sentence of what the learner kept
    taught.learner = core::LearnerKindName(learner->config().learner);
    taught.n_train = n_train;
    taught.stored = static_cast<int>(learner->size());
    output.json["n_train"] = taught.n_train;
    output.json["stored"] = taught.stored;
    AppendFormat(text, "%s\n", core::KeptSummary(taught).c_str());
    AppendFormat(text,
                 "classified: %d of %d recovered labelled objects right (%.3f), %.3f end to end "
                 "(of %d labelled); classify p50 %.1f ms, p99 %.1f ms\n",
                 r.correct, r.labelled_recovered, r.accuracy, r.end_to_end_accuracy,
                 r.labelled_objects, r.classify_ms_p50, r.classify_ms_p99);
  }
  for (const auto& s : r.skipped) AppendFormat(text, "skipped: %s\n", s.c_str());
  return EmitEval(output, args.json, args.report_dir);
}

nlohmann::json ViewFusionJson(const core::ViewFusionEvalReport& r) {
  nlohmann::json j;
  j["objects"] = r.objects;
  j["folds"] = r.folds;
  j["fused"] = r.fused;
  j["refused"] = r.refused;
  j["improved"] = r.improved;
  j["given_error_m"] = {{"p50", r.given_error_m_p50}, {"p90", r.given_error_m_p90}};
  j["registered_error_m"] = {{"p50", r.registered_error_m_p50},
                             {"p90", r.registered_error_m_p90},
                             {"max", r.registered_error_m_max}};
  j["fuse_ms_p50"] = r.fuse_ms_p50;
  j["cells"] = nlohmann::json::array();
  for (const auto& c : r.cells)
    j["cells"].push_back({{"taught", c.taught},
                          {"queried", c.queried},
                          {"correct", c.correct},
                          {"n", c.n},
                          {"accuracy", c.accuracy}});
  j["skipped"] = r.skipped;
  return j;
}

// `eval --views --train OBJECTS.csv [--cv K]`: partial views of every object, fused or not.
int RunViews(const EvalArgs& args, const EvalOptions& options) {
  auto entries = core::ReadManifest(args.train);
  if (!entries.ok()) return Fail(args, entries.status());
  core::ViewFusionEvalOptions view_options;
  view_options.eval = options;
  view_options.fusion = args.fusion;
  if (args.cv > 0) view_options.folds = args.cv;
  view_options.max_rotation_deg = args.view_max_rotation_deg;
  view_options.min_rotation_deg =
      std::min(view_options.min_rotation_deg, args.view_max_rotation_deg);
  view_options.max_translation_m = args.view_max_shift_m;
  auto report = core::EvaluateViewFusion(*entries, view_options);
  if (!report.ok()) return Fail(args, report.status());
  EvalOutput output{"Multi-view fusion", ViewFusionJson(*report), "", "", nullptr};
  std::string* text = &output.text;
  AppendFormat(text, "%d objects, %d-fold CV; second view registered for %d, refused for %d\n",
               report->objects, report->folds, report->fused, report->refused);
  AppendFormat(text,
               "second view off by p50 %.1f mm (p90 %.1f) as given, %.1f mm (p90 %.1f, max %.1f) "
               "registered; closer for %d; fusion p50 %.1f ms\n",
               1000 * report->given_error_m_p50, 1000 * report->given_error_m_p90,
               1000 * report->registered_error_m_p50, 1000 * report->registered_error_m_p90,
               1000 * report->registered_error_m_max, report->improved, report->fuse_ms_p50);
  AppendFormat(text, "%-14s %-14s %9s\n", "taught", "queried", "accuracy");
  for (const auto& c : report->cells)
    AppendFormat(text, "%-14s %-14s %8.1f%% (%d/%d)\n", c.taught.c_str(), c.queried.c_str(),
                 100 * c.accuracy, c.correct, c.n);
  for (const auto& s : report->skipped) AppendFormat(text, "skipped: %s\n", s.c_str());
  return EmitEval(output, args.json, args.report_dir);
}

int Run(EvalArgs args) {
  std::optional<server::DaemonConfig> daemon;
  if (!args.config_file.empty()) {
    if (!args.overriding.empty()) {
      return FailUsage(
          args, "--config sets the pipeline, learner and open set as the daemon runs them; " +
                    args.overriding.front() + " cannot be given with it");
    }
    auto loaded = LoadCheckedDaemonConfig(args.config_file);
    if (!loaded.ok()) return Fail(args, loaded.status());
    daemon = std::move(loaded).value();
  }
  EvalOptions options;
  options.pipeline.preprocess.voxel_leaf_m = args.voxel;
  if (args.study_primgeom) {
    options.pipeline.primgeom = core::StudyPrimGeomConfig();
    options.learner.similarity_config.size_weighted_pairing = false;
  }
  if (args.max_primitives > 0)
    options.pipeline.primgeom.max_primitives_per_cluster = args.max_primitives;
  const auto similarity = core::ParseSimilarityKind(args.similarity);
  const auto rerank = core::ParseSimilarityKind(args.rerank);
  const auto learner = core::ParseLearnerKind(args.learner);
  if (!similarity || !rerank || !learner) {
    return FailUsage(args, "unknown --similarity, --rerank or --learner");
  }
  options.learner.similarity = *similarity;
  options.learner.rerank = *rerank;
  options.learner.learner = *learner;
  options.learner.k = args.k;
  options.learner.shortlist = args.shortlist;
  options.learner.threads = args.threads;
  options.learner.similarity_config.optimal_pairing = args.optimal_pairing;
  options.seed = args.seed;
  options.threads = args.threads;
  options.open_set = args.open_set;
  options.open_set.enabled = !args.no_open_set;
  options.pipeline.isolation.enabled = !args.no_isolation;
  if (args.isolation_pick == "centred")
    options.pipeline.isolation.pick = core::IsolationPick::kCentred;
  // The checks the daemon's start-up runs on these parts (a file's were run on loading it).
  for (const core::Status& st :
       {options.pipeline.Validate(), core::ValidateLearnerConfig(options.learner),
        options.open_set.Validate()}) {
    if (!st.ok()) return FailUsage(args, st.ToString());
  }
  if (daemon) {
    options.pipeline = daemon->pipeline;
    options.learner = daemon->learner;
    options.open_set = daemon->open_set;
    options.read_limits.max_points = daemon->limits.max_points;
    options.read_limits.max_bytes = daemon->limits.max_cloud_bytes;
    args.scene = daemon->scene;
    args.fusion = daemon->fusion;
  }
  if (args.furniture) {
    FurnitureEvalArgs furniture = args.furniture_args;
    furniture.json = args.json;
    furniture.report_dir = args.report_dir;
    if (args.cv > 0) furniture.folds = args.cv;
    return RunFurnitureEval(furniture, options);
  }
  if (args.sensors) {
    if (args.train.empty()) return FailUsage(args, "--sensors needs --train");
    return RunSensorEval(
        {args.train, args.view_angle_deg, args.cv > 0 ? args.cv : 5, args.json, args.report_dir},
        options);
  }
  if (!args.crops.frames.empty()) {
    CropEvalArgs crops = args.crops;
    crops.json = args.json;
    crops.report_dir = args.report_dir;
    return RunCropIsolationEval(crops, options);
  }
  if (!args.crops.index.empty()) {
    CropEvalArgs crops = args.crops;
    crops.json = args.json;
    crops.report_dir = args.report_dir;
    if (args.cv > 0) crops.folds = args.cv;
    return RunCropEval(crops, options);
  }
  if (!args.scenes.empty()) return RunScenes(args, options);
  if (args.views && args.train.empty()) return FailUsage(args, "--views needs --train");
  if (args.views) return RunViews(args, options);
  if (args.train.empty()) {
    return FailUsage(args, "--train is required (or --scenes, --crops, --crop-frames)");
  }

  auto fail = [&](const core::Status& st) { return Fail(args, st); };
  auto train_entries = core::ReadManifest(args.train);
  if (!train_entries.ok()) return fail(train_entries.status());
  std::vector<std::string> skipped;
  const auto describe_start = std::chrono::steady_clock::now();
  MeshSampling meshes;
  meshes.render.views.views_per_mesh = args.mesh_views;
  meshes.load.scale = args.mesh_scale;
  meshes.load.y_up = args.mesh_y_up;
  if (const core::Status st = meshes.render.Validate(); !st.ok()) return fail(st);
  std::vector<core::Sample> train = DescribeEntries(*train_entries, options, meshes, &skipped);
  if (args.self_views.views > 0) {
    // Each object and its own views are one group (held-out probes leave them out together).
    for (core::Sample& s : train)
      if (s.group.empty()) s.group = s.path;
    for (core::Sample& s : core::DescribeSelfViews(*train_entries, args.self_views, options))
      train.push_back(std::move(s));
  }
  std::vector<core::Sample> test;
  if (!args.test.empty()) {
    auto test_entries = core::ReadManifest(args.test);
    if (!test_entries.ok()) return fail(test_entries.status());
    test = DescribeEntries(*test_entries, options, meshes, &skipped);
  }
  const double describe_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - describe_start).count();
  if (train.empty())
    return fail(core::InvalidArgument("no usable training cloud in " + args.train));
  if (args.cv > 0 || args.split) {
    // Foreign test rows (label `unknown`) join the pool: never taught, each tested once.
    for (core::Sample& s : test) {
      if (!core::IsForeign(s.labels))
        return fail(
            core::InvalidArgument("with --cv or --split, --test may only hold rows "
                                  "labelled unknown (foreign objects): " +
                                  s.path));
      train.push_back(std::move(s));
    }
    test.clear();
  }

  auto evaluate = [&](const EvalOptions& o) -> core::StatusOr<EvalReport> {
    if (args.cv > 0) return core::CrossValidate(train, args.cv, o);
    if (args.split) return core::StudySplit(train, o);
    std::vector<const core::Sample*> tr, te;
    for (const auto& s : train) tr.push_back(&s);
    for (const auto& s : test) te.push_back(&s);
    return core::EvaluateSplit(tr, te, o);
  };
  if (args.cv == 0 && !args.split && test.empty())
    return FailUsage(args, "give --test, --cv K or --split");

  // One memo for every run below: their folds, open-set probes and learners score the same
  // (query, instance) pairs again and again (core/similarity/similarity_memo.h: same answers).
  if (!args.no_memo)
    options.learner.similarity_config.memo = std::make_shared<core::SimilarityMemo>();
  std::vector<EvalReport> reports;
  std::vector<EvalOptions> runs;
  if (args.all_methods) {
    for (const auto& m : AllMethods()) {
      if (args.skip_icp &&
          (m.similarity == core::SimilarityKind::kIcp || m.rerank == core::SimilarityKind::kIcp))
        continue;
      EvalOptions o = options;
      o.learner.similarity = m.similarity;
      o.learner.rerank = m.rerank;
      o.learner.learner = m.learner;
      o.learner.k = m.learner == core::LearnerKind::kKnn ? args.k : 1;
      runs.push_back(o);
    }
  } else {
    runs.push_back(options);
  }
  for (const EvalOptions& o : runs) {
    auto report = evaluate(o);
    if (!report.ok()) return fail(report.status());
    report->describe_s = describe_s;
    report->skipped = skipped;
    if (!args.json && args.all_methods)
      std::cerr << "  " << report->similarity << " x " << report->learner << ": "
                << 100 * report->accuracy << "%\n";
    reports.push_back(std::move(report).value());
  }

  // Thumbnails of misclassified objects: their preprocessed clouds, by manifest path.
  std::map<std::string, const core::Points*> clouds;
  for (const std::vector<core::Sample>* samples : {&train, &test})
    for (const core::Sample& sample : *samples)
      clouds.emplace(sample.path, &sample.representation.cloud);
  const CloudLookup cloud_of = [&clouds](const std::string& path) -> const core::Points* {
    const auto found = clouds.find(path);
    return found == clouds.end() ? nullptr : found->second;
  };
  EvalOutput output;
  output.title = "Evaluation";
  if (reports.size() == 1) {
    output.json = ToJson(reports.front());
    output.text = HumanText(reports.front());
  } else {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& r : reports) all.push_back(ToJson(r));
    output.json = {{"runs", all}};
    output.text = ComparisonMarkdown(reports, args.voxel) + "\n" + KeptLines(reports);
  }
  output.markdown = ReportMarkdown(reports, args.voxel, cloud_of);
  output.pictures = [&](const std::string& directory) {
    return WriteReportPictures(directory, reports, args.voxel, cloud_of);
  };
  return EmitEval(output, args.json, args.report_dir);
}

}  // namespace

void RegisterEvalCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval", "Evaluate the learning pipeline locally (no server)");
  eval->add_option("--train", args->train, "Training manifest (CSV with file,label)");
  eval->add_option("--scenes", args->scenes,
                   "Raw frames manifest (CSV with `file`): segmentation against per-point labels; "
                   "with --train, end-to-end classification");
  eval->add_option("--object-labels", args->object_labels,
                   "With --scenes: CSV with frame,object,label (mOSD index.csv)");
  eval->add_option("--test", args->test, "Test manifest");
  eval->add_option("--cv", args->cv, "k-fold stratified cross-validation on --train")
      ->check(AtLeast(2));
  eval->add_flag("--split", args->split, "The study's protocol: per label half train, half test");
  eval->add_option("--similarity", args->similarity,
                   "icp | primgeom-count | primgeom-types | primgeom-heuristic | descriptor | "
                   "cascade")
      ->capture_default_str()
      ->check(CLI::IsMember(core::SimilarityKindNames()));
  eval->add_option("--rerank", args->rerank, "Cascade's exact similarity on the shortlist")
      ->capture_default_str()
      ->check(CLI::IsMember(core::SimilarityKindNames()));
  eval->add_option("--learner", args->learner, "ib1 | ib2 | ib3 | knn")
      ->capture_default_str()
      ->check(CLI::IsMember(core::LearnerKindNames()));
  eval->add_option("--k", args->k, "Voting neighbours")->capture_default_str()->check(AtLeast(1));
  eval->add_option("--shortlist", args->shortlist, "Cascade shortlist size")
      ->capture_default_str()
      ->check(AtLeast(1));
  eval->add_option("--voxel", args->voxel, "Voxel leaf in metres (0 = no downsampling)")
      ->capture_default_str()
      ->check(AtLeast(0, false));
  eval->add_option("--threads", args->threads, "Worker threads")
      ->capture_default_str()
      ->check(AtLeast(1));
  eval->add_option("--seed", args->seed, "Seed of folds, split and teaching order");
  eval->add_option("--max-primitives", args->max_primitives,
                   "PrimGeom primitives per cluster (1 = the study)")
      ->check(AtLeast(1));
  eval->add_flag("--optimal-pairing", args->optimal_pairing, "eq. 4.6 instead of greedy eq. 4.7");
  eval->add_flag("--study-primgeom", args->study_primgeom,
                 "The study's PrimGeom: one primitive per cluster, 300-point clusters, most "
                 "inliers wins, unweighted pairing");
  eval->add_flag("--all-methods", args->all_methods, "Every similarity x learner, one table");
  eval->add_flag("--skip-icp", args->skip_icp, "With --all-methods: leave out the ICP rows");
  eval->add_flag("--no-memo", args->no_memo,
                 "Score every pair afresh (the reference of the pair memo, which gives the same "
                 "answers)");
  eval->add_flag("--views", args->views,
                 "Multi-view fusion: two partial views per --train object, fused or not (--cv K)");
  eval->add_option("--view-max-rotation", args->view_max_rotation_deg,
                   "With --views: the second view's pose error, degrees")
      ->capture_default_str()
      ->check(Between(0, 180));
  eval->add_option("--view-max-shift", args->view_max_shift_m,
                   "With --views: the second view's pose error, metres")
      ->capture_default_str()
      ->check(AtLeast(0, false));
  eval->add_option("--mesh-views", args->mesh_views,
                   "Views rendered by the virtual Kinect per mesh file in a manifest")
      ->capture_default_str()
      ->check(Between(1, 1000, true));
  eval->add_option("--mesh-scale", args->mesh_scale, "Mesh file units to metres (0.001: mm)")
      ->capture_default_str()
      ->check(Positive());
  eval->add_option("--self-views", args->self_views.views,
                   "Also teach each --train object's own partial views (SYNTHETIC: hidden points "
                   "removed from viewpoints turned about it), never tested")
      ->capture_default_str()
      ->check(Between(0, 8, true));
  eval->add_option("--self-view-angle", args->self_views.angle_deg,
                   "With --self-views: the viewpoints' turn, degrees")
      ->capture_default_str()
      ->check(Between(1, 80));
  eval->add_flag("--mesh-y-up", args->mesh_y_up, "Mesh files have +y up (glTF); +z otherwise");
  eval->add_option("--crops", args->crops.index,
                   "Detector-style box crops of the labelled objects of mOSD frames (learn/"
                   "index.csv), taught on the clean objects of other frames (--cv K folds)");
  eval->add_option("--crop-frames", args->crops.frames,
                   "Isolation alone: crops of every object of these frames (CSV `file`, per-point "
                   "labels, e.g. mOSD validation/frames.csv) against their ground truth");
  eval->add_option("--crop-margin", args->crops.margin_m,
                   "With --crops: the ground-truth box is grown by this (m)")
      ->capture_default_str()
      ->check(AtLeast(0, false));
  eval->add_flag("--sensors", args->sensors,
                 "Taught whole, asked with one synthetic view of each --train object from aside, "
                 "undisturbed, with Kinect noise, at half and double density (--cv K)");
  eval->add_option("--view-angle", args->view_angle_deg,
                   "With --sensors: the view's turn from the sensor, degrees")
      ->capture_default_str()
      ->check(Between(0, 90));
  eval->add_flag("--furniture", args->furniture,
                 "SYNTHETIC furniture rooms: taught from fused Kinect views, asked with single "
                 "time-of-flight and Kinect view box crops; learn rooms (--cv K folds by room) and "
                 "validation rooms");
  eval->add_option("--furniture-rooms", args->furniture_args.rooms,
                   "With --furniture: rooms per set (learn, validation)")
      ->capture_default_str()
      ->check(Between(2, 1000, true));
  eval->add_option("--furniture-validation-rooms", args->furniture_args.validation_rooms,
                   "With --furniture: validation rooms, if not --furniture-rooms (choosing on "
                   "the learn rooms: 1 keeps the validation set small)")
      ->check(Between(1, 1000, true));
  eval->add_option("--furniture-teach-views", args->furniture_args.teach_views,
                   "With --furniture: views fused into each taught piece")
      ->capture_default_str()
      ->check(Between(1, 50, true));
  eval->add_option("--furniture-margin", args->furniture_args.margin_m,
                   "With --furniture: the ground-truth box of an asked piece is grown by this (m)")
      ->capture_default_str()
      ->check(Between(0, 1));
  eval->add_flag("--no-isolation", args->no_isolation,
                 "Describe the whole cloud (no object isolation before describing)");
  eval->add_option("--isolation-pick", args->isolation_pick,
                   "Isolation keeps the cluster nearest the crop centre or the largest")
      ->check(CLI::IsMember({"centred", "largest"}))
      ->capture_default_str();
  eval->add_flag("--no-open-set", args->no_open_set, "Never answer unknown");
  eval->add_flag("--per-label-scale", args->open_set.per_label_scale,
                 "Open set: novelty scale per answered label set (not the whole base's)");
  eval->add_option("--novelty-neighbours", args->open_set.novelty_neighbours,
                   "Open set: nearest instances averaged for the novelty similarity")
      ->capture_default_str();
  eval->add_option("--novelty-quantile", args->open_set.novelty_quantile,
                   "Open set: quantile of the base's leave-one-out nearest similarities")
      ->capture_default_str();
  eval->add_option("--novelty-factor", args->open_set.novelty_factor,
                   "Open set: unknown below this times that quantile")
      ->capture_default_str();
  eval->add_option("--min-agreement", args->open_set.min_agreement,
                   "Open set: unknown when the best label has less of the vote")
      ->capture_default_str();
  eval->add_option("--min-confidence", args->open_set.min_confidence,
                   "Open set: unknown below this calibrated confidence")
      ->capture_default_str();
  eval->add_option("--novel-weight", args->open_set.novel_weight,
                   "Open set: weight of the leave-label-out probes in the confidence fit")
      ->capture_default_str();
  eval->add_option("--novelty-gate-slope", args->open_set.novelty_gate_slope,
                   "Open set: steepness of the confidence's gate in the novelty ratio (0: none)")
      ->capture_default_str();
  eval->add_option(
          "--novelty-gate-centre", args->open_set.novelty_gate_centre,
          "Open set: where the gate halves the confidence (0: the novelty threshold, 1: the "
          "base's median)")
      ->capture_default_str();
  eval->add_flag("--surface-test", args->open_set.surface_test,
                 "Open set: a query too far but with familiar surfaces keeps its answer");
  eval->add_option("--surface-quantile", args->open_set.surface_quantile,
                   "Open set: quantile of the base's nearest-surface distances that is familiar")
      ->capture_default_str();
  eval->add_option("--report", args->report_dir, "Write report.md, confusion.svg, methods.svg");
  eval->add_flag("--json", args->json, "One JSON object on stdout");
  eval->add_option("--config", args->config_file,
                   "The daemon's configuration file (affordanced.yaml): pipeline, learner, open "
                   "set, scene and fusion as the daemon would run them, validated as at its "
                   "start-up");
  eval->callback([args, exit_code, eval]() {
    for (const char* flag : kModelFlags)
      if (eval->count(flag) > 0) args->overriding.push_back(flag);
    // `affordance --json eval ...` means the same as `affordance eval --json ...`.
    const CLI::Option* global_json = eval->get_parent()->get_option_no_throw("--json");
    if (global_json != nullptr && global_json->count() > 0) args->json = true;
    *exit_code = Run(*args);
  });
}

}  // namespace affordance::client
