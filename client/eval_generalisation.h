#pragma once
// `affordance eval --crops INDEX.csv` (detector-style box crops, core/eval/crop_evaluation.h) and
// `eval --sensors` (other views and sensors): tables with their clean references, as text or one
// JSON document, and with --report as report.json and report.md.
#include <nlohmann/json.hpp>
#include <string>

#include "core/eval/crop_evaluation.h"
#include "core/eval/evaluation.h"

namespace affordance::client {

struct CropEvalArgs {
  std::string index;
  std::string frames;  // --crop-frames: isolation alone on a frames manifest (CSV `file`)
  float margin_m = 0.03f;
  int folds = 5;
  bool json = false;
  std::string report_dir;  // --report: report.json and report.md (client/eval_output.h)
};

// Reports a failure as every command does (client/connection.h ReportError: on stderr, and one
// JSON error document on stdout when `json`) and returns its exit code: 5 when a file or
// manifest was not found, 3 for bad input, 1 otherwise.
int FailEval(bool json, const core::Status& st);

// What isolation kept of a set of crops (core::IsolationSummary), as JSON and as one text line.
nlohmann::json IsolationJson(const core::IsolationSummary& s);
void AppendIsolation(const core::IsolationSummary& s, std::string* text);

// Exit code: 0 ok, 3 bad input, 5 not found.
int RunCropEval(const CropEvalArgs& args, const core::EvalOptions& options);
// `eval --crop-frames FRAMES.csv`: what isolation keeps of every object's crop, against the
// frames' per-point ground truth (core::EvaluateCropIsolation).
int RunCropIsolationEval(const CropEvalArgs& args, const core::EvalOptions& options);

// `affordance eval --sensors --train MANIFEST.csv` (core/eval/sensor_evaluation.h).
struct SensorEvalArgs {
  std::string train;
  float view_angle_deg = 30.f;
  int folds = 5;
  bool json = false;
  std::string report_dir;
};
int RunSensorEval(const SensorEvalArgs& args, const core::EvalOptions& options);

}  // namespace affordance::client
