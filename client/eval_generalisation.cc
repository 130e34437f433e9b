#include "client/eval_generalisation.h"

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/connection.h"
#include "client/eval_output.h"
#include "core/eval/crop_evaluation.h"
#include "core/eval/scene_evaluation.h"
#include "core/eval/sensor_evaluation.h"
#include "core/io/manifest.h"

namespace affordance::client {

nlohmann::json IsolationJson(const core::IsolationSummary& s) {
  return {{"crops", s.crops},
          {"crop_points", s.crop_points},
          {"kept_points", s.kept_points},
          {"object_points", s.object_points},
          {"crop_precision", s.crop_precision},
          {"precision", s.precision},
          {"recall", s.recall},
          {"precision_min", s.precision_min},
          {"recall_min", s.recall_min},
          {"fell_back", s.fell_back},
          {"planes_removed", s.planes_removed},
          {"isolate_ms_p50", s.isolate_ms_p50}};
}

void AppendIsolation(const core::IsolationSummary& s, std::string* text) {
  AppendFormat(
      text,
      "isolation of %d crops: %.0f points (object %.0f, share %.3f) -> kept %.0f; precision %.3f "
      "(min %.3f), recall %.3f (min %.3f); %.2f planes removed; %d fell back; p50 %.2f ms\n",
      s.crops, s.crop_points, s.object_points, s.crop_precision, s.kept_points, s.precision,
      s.precision_min, s.recall, s.recall_min, s.planes_removed, s.fell_back, s.isolate_ms_p50);
}

namespace {

void AppendSkipped(const std::vector<std::string>& skipped, std::string* text) {
  for (const auto& s : skipped) AppendFormat(text, "skipped: %s\n", s.c_str());
}

nlohmann::json CropJson(const core::CropEvalReport& r, const CropEvalArgs& args) {
  nlohmann::json j = IsolationJson(r.isolation);
  j.update({{"frames", r.frames},
            {"objects", r.objects},
            {"folds", r.folds},
            {"margin_m", args.margin_m},
            {"clean_kept_all", r.clean_kept_all},
            {"clean_kept_fraction", r.clean_kept_fraction},
            {"wrong", r.wrong},
            {"skipped", r.skipped}});
  j["rows"] = nlohmann::json::array();
  for (const auto& row : r.rows)
    j["rows"].push_back({{"queried", row.queried},
                         {"isolation", row.isolation},
                         {"correct", row.correct},
                         {"n", row.n},
                         {"accuracy", row.accuracy}});
  j["crop_outcomes"] = nlohmann::json::array();
  for (const auto& c : r.crops)
    j["crop_outcomes"].push_back({{"file", c.path},
                                  {"kept", c.kept},
                                  {"planes_removed", c.planes_removed},
                                  {"support", c.support},
                                  {"precision", c.precision},
                                  {"recall", c.recall},
                                  {"novelty_ratio", c.novelty_ratio},
                                  {"rejected", c.rejected},
                                  {"right", c.right}});
  return j;
}

}  // namespace

int FailEval(bool json, const core::Status& st) {
  SetJsonErrors(json);
  return ReportError(st);
}

int RunCropEval(const CropEvalArgs& args, const core::EvalOptions& options) {
  core::CropEvalOptions crop_options;
  crop_options.eval = options;
  crop_options.margin_m = args.margin_m;
  crop_options.folds = args.folds;
  auto report = core::EvaluateCrops(args.index, crop_options);
  if (!report.ok()) return FailEval(args.json, report.status());
  EvalOutput output{"Detector-style crops", CropJson(*report, args), "", "", nullptr};
  std::string* text = &output.text;
  AppendFormat(
      text,
      "%d objects in %d frames, %d folds split by frame; crops = ground-truth box + %.0f mm\n",
      report->objects, report->frames, report->folds, 1000 * args.margin_m);
  AppendFormat(text, "%-8s %-10s %9s\n", "queried", "isolation", "accuracy");
  for (const auto& row : report->rows)
    AppendFormat(text, "%-8s %-10s %8.1f%% (%d/%d)\n", row.queried.c_str(),
                 row.isolation ? "on" : "off", 100 * row.accuracy, row.correct, row.n);
  AppendIsolation(report->isolation, text);
  AppendFormat(text, "clean cut-outs left whole by isolation: %d of %d (mean kept %.3f)\n",
               report->clean_kept_all, report->objects, report->clean_kept_fraction);
  for (const auto& w : report->wrong) AppendFormat(text, "wrong: %s\n", w.c_str());
  for (const auto& c : report->crops)
    if (!c.right)
      AppendFormat(
          text, "wrong crop %s: %s, novelty ratio %.2f, kept %zu (precision %.2f, recall %.2f)\n",
          c.path.c_str(), c.rejected ? "unknown" : "mislabelled", c.novelty_ratio, c.kept,
          c.precision, c.recall);
  AppendSkipped(report->skipped, text);
  return EmitEval(output, args.json, args.report_dir);
}

int RunCropIsolationEval(const CropEvalArgs& args, const core::EvalOptions& options) {
  auto frames = core::ReadSceneManifest(args.frames);
  if (!frames.ok()) return FailEval(args.json, frames.status());
  core::CropEvalOptions crop_options;
  crop_options.eval = options;
  crop_options.margin_m = args.margin_m;
  std::vector<std::string> skipped;
  auto summary = core::EvaluateCropIsolation(*frames, crop_options, &skipped);
  if (!summary.ok()) return FailEval(args.json, summary.status());
  EvalOutput output{"Object isolation of crops", IsolationJson(*summary), "", "", nullptr};
  output.json.update(
      {{"frames", frames->size()}, {"margin_m", args.margin_m}, {"skipped", skipped}});
  AppendFormat(&output.text, "%zu frames; crops = ground-truth box + %.0f mm\n", frames->size(),
               1000 * args.margin_m);
  AppendIsolation(*summary, &output.text);
  AppendSkipped(skipped, &output.text);
  return EmitEval(output, args.json, args.report_dir);
}

int RunSensorEval(const SensorEvalArgs& args, const core::EvalOptions& options) {
  auto entries = core::ReadManifest(args.train);
  if (!entries.ok()) return FailEval(args.json, entries.status());
  core::SensorEvalOptions sensor_options;
  sensor_options.eval = options;
  sensor_options.folds = args.folds;
  sensor_options.view_angle_deg = args.view_angle_deg;
  auto report = core::EvaluateSensors(*entries, sensor_options);
  if (!report.ok()) return FailEval(args.json, report.status());
  EvalOutput output{"Other views and sensors", nullptr, "", "", nullptr};
  output.json = {{"objects", report->objects},
                 {"folds", report->folds},
                 {"view_angle_deg", args.view_angle_deg},
                 {"view_share", report->view_share},
                 {"kinect_share", report->kinect_share},
                 {"skipped", report->skipped}};
  output.json["rows"] = nlohmann::json::array();
  for (const auto& row : report->rows)
    output.json["rows"].push_back({{"queried", row.queried},
                                   {"correct", row.correct},
                                   {"n", row.n},
                                   {"accuracy", row.accuracy}});
  std::string* text = &output.text;
  AppendFormat(
      text,
      "%d objects, %d-fold CV, taught whole; views from %.0f deg aside keep %.2f of the points, "
      "the Kinect model %.2f of those\n",
      report->objects, report->folds, args.view_angle_deg, report->view_share,
      report->kinect_share);
  AppendFormat(text, "%-12s %9s\n", "queried", "accuracy");
  for (const auto& row : report->rows)
    AppendFormat(text, "%-12s %8.1f%% (%d/%d)\n", row.queried.c_str(), 100 * row.accuracy,
                 row.correct, row.n);
  AppendSkipped(report->skipped, text);
  return EmitEval(output, args.json, args.report_dir);
}

}  // namespace affordance::client
