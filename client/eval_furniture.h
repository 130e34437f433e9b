#pragma once
// `affordance eval --furniture` (core/eval/furniture_evaluation.h, SYNTHETIC): furniture of
// generated rooms taught from fused views of one virtual sensor, asked with single-view box crops
// of another; the learn rooms' cross-validated table and the validation rooms' table, as text or
// one JSON document, and with --report as report.json and report.md.
#include <string>

#include "core/eval/evaluation.h"

namespace affordance::client {

struct FurnitureEvalArgs {
  int rooms = 10;            // per set (learn, validation)
  int validation_rooms = 0;  // > 0: this many validation rooms instead (a learn-only ablation)
  int teach_views = 3;
  float margin_m = 0.10f;
  int folds = 5;
  bool json = false;
  std::string report_dir;
};

// Exit code: 0 ok, 3 bad input.
int RunFurnitureEval(const FurnitureEvalArgs& args, const core::EvalOptions& options);

}  // namespace affordance::client
