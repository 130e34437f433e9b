#include "client/eval_furniture.h"

#include <nlohmann/json.hpp>

#include "client/eval_generalisation.h"
#include "client/eval_output.h"
#include "core/eval/furniture_evaluation.h"

namespace affordance::client {
namespace {

nlohmann::json SetJson(const core::FurnitureSetReport& s) {
  nlohmann::json j = {{"rooms", s.rooms},
                      {"pieces", s.pieces},
                      {"skipped_pieces", s.skipped_pieces},
                      {"labels", s.label_counts},
                      {"taught_points", s.taught_points},
                      {"asked_points", s.asked_points},
                      {"crop_share_a", s.crop_share_a},
                      {"crop_share_b", s.crop_share_b},
                      {"isolation_b", IsolationJson(s.isolation_b)},
                      {"isolation_b_split", IsolationJson(s.isolation_b_split)},
                      {"wrong", s.wrong}};
  j["rows"] = nlohmann::json::array();
  for (const auto& row : s.rows)
    j["rows"].push_back({{"method", row.method},
                         {"sensors", row.sensors},
                         {"queried", row.queried},
                         {"isolation", row.isolation},
                         {"correct", row.correct},
                         {"n", row.n},
                         {"accuracy", row.accuracy}});
  return j;
}

void AppendSet(const core::FurnitureSetReport& s, const char* how, std::string* text) {
  AppendFormat(text, "\n%s rooms (%s): %d rooms, %d pieces asked (%d seen too little)",
               s.name.c_str(), how, s.rooms, s.pieces, s.skipped_pieces);
  for (const auto& [label, count] : s.label_counts)
    AppendFormat(text, ", %s %d", label.c_str(), count);
  AppendFormat(text,
               "\ntaught %.0f points (fused), asked %.0f (one view of B); the piece is %.2f of "
               "its crop (A), %.2f (B)\n",
               s.taught_points, s.asked_points, s.crop_share_a, s.crop_share_b);
  AppendFormat(text, "%-24s %-7s %-6s %-10s %9s\n", "method", "sensors", "asked", "isolation",
               "accuracy");
  for (const auto& row : s.rows)
    AppendFormat(text, "%-24s %-7s %-6s %-10s %8.1f%% (%d/%d)\n", row.method.c_str(),
                 row.sensors.c_str(), row.queried.c_str(), row.isolation ? "on" : "off",
                 100 * row.accuracy, row.correct, row.n);
  AppendFormat(text, "B crops, ");
  AppendIsolation(s.isolation_b, text);
  AppendFormat(text, "B crops, surface split, ");
  AppendIsolation(s.isolation_b_split, text);
  for (const auto& w : s.wrong)
    AppendFormat(text, "wrong (product A->B crop, isolation): %s\n", w.c_str());
}

}  // namespace

int RunFurnitureEval(const FurnitureEvalArgs& args, const core::EvalOptions& options) {
  core::FurnitureEvalOptions o;
  o.eval = options;
  o.learn.count = args.rooms;
  o.validation.count = args.validation_rooms > 0 ? args.validation_rooms : args.rooms;
  o.teach_views = args.teach_views;
  o.margin_m = args.margin_m;
  o.folds = args.folds;
  o.sensor_b.kind = core::DepthSensorKind::kTimeOfFlight;
  auto report = core::EvaluateFurniture(o);
  if (!report.ok()) return FailEval(args.json, report.status());
  EvalOutput output{"Furniture across sensors (SYNTHETIC)", nullptr, "", "", nullptr};
  output.json = {{"synthetic", true},
                 {"sensor_a", core::DepthSensorKindName(o.sensor_a.kind)},
                 {"sensor_b", core::DepthSensorKindName(o.sensor_b.kind)},
                 {"teach_views", o.teach_views},
                 {"margin_m", o.margin_m},
                 {"folds", o.folds},
                 {"learn_seeds", {o.learn.first_seed, o.learn.first_seed + o.learn.count - 1}},
                 {"validation_seeds",
                  {o.validation.first_seed, o.validation.first_seed + o.validation.count - 1}},
                 {"learn", SetJson(report->learn)},
                 {"validation", SetJson(report->validation)},
                 {"seconds", report->seconds},
                 {"skipped", report->skipped}};
  std::string* text = &output.text;
  AppendFormat(text,
               "SYNTHETIC: generated rooms through virtual sensors. Taught: %d fused views of A "
               "(%s); asked: one view of A or B (%s), crop = ground-truth box + %.0f mm\n",
               o.teach_views, core::DepthSensorKindName(o.sensor_a.kind),
               core::DepthSensorKindName(o.sensor_b.kind), 1000 * o.margin_m);
  char how[128];
  std::snprintf(how, sizeof how, "seeds %llu-%llu, for tuning: %d folds split by room",
                static_cast<unsigned long long>(o.learn.first_seed),
                static_cast<unsigned long long>(o.learn.first_seed + o.learn.count - 1), o.folds);
  AppendSet(report->learn, how, text);
  std::snprintf(how, sizeof how,
                "seeds %llu-%llu, sizes x1.15, for reporting: taught on every learn room",
                static_cast<unsigned long long>(o.validation.first_seed),
                static_cast<unsigned long long>(o.validation.first_seed + o.validation.count - 1));
  AppendSet(report->validation, how, text);
  AppendFormat(text, "%.1f s\n", report->seconds);
  for (const auto& s : report->skipped) AppendFormat(text, "skipped: %s\n", s.c_str());
  return EmitEval(output, args.json, args.report_dir);
}

}  // namespace affordance::client
