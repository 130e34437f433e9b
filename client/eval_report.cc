#include "client/eval_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "client/open_set_svg.h"
#include "drawing/eval_pictures.h"

namespace affordance::client {
namespace {

using core::EvalReport;

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::vector<std::string> Classes(const EvalReport& r) {
  std::set<std::string> keys;
  for (const auto& [truth, row] : r.confusion) {
    keys.insert(truth);
    for (const auto& [pred, n] : row) keys.insert(pred);
  }
  return {keys.begin(), keys.end()};
}

std::string MethodName(const EvalReport& r) { return r.similarity + " / " + r.learner; }

}  // namespace

std::vector<Method> AllMethods() {
  using S = core::SimilarityKind;
  using L = core::LearnerKind;
  std::vector<Method> methods;
  const std::pair<S, S> similarities[] = {
      {S::kIcp, S::kIcp},
      {S::kPrimGeomCount, S::kPrimGeomCount},
      {S::kPrimGeomTypes, S::kPrimGeomTypes},
      {S::kPrimGeomHeuristic, S::kPrimGeomHeuristic},
      {S::kDescriptor, S::kDescriptor},
      {S::kCascade, S::kIcp},
      {S::kCascade, S::kPrimGeomHeuristic},
  };
  for (const auto& [s, r] : similarities)
    for (L l : {L::kIb1, L::kIb2, L::kIb3, L::kKnn}) methods.push_back({s, r, l});
  return methods;
}

std::string ConfusionMarkdown(const EvalReport& r) {
  const std::vector<std::string> classes = Classes(r);
  std::ostringstream out;
  out << "| true \\ predicted |";
  for (const auto& c : classes) out << " " << c << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < classes.size(); ++i) out << "---:|";
  out << "\n";
  for (const auto& truth : classes) {
    if (!r.confusion.count(truth)) continue;
    out << "| " << truth << " |";
    for (const auto& pred : classes) {
      const auto& row = r.confusion.at(truth);
      const auto it = row.find(pred);
      out << " " << (it == row.end() ? 0 : it->second) << " |";
    }
    out << "\n";
  }
  return out.str();
}

std::string ComparisonMarkdown(const std::vector<EvalReport>& reports, float voxel_m) {
  std::ostringstream out;
  out << "| similarity | learner | voxel | accuracy | stored | stored fraction | train s | test s "
         "| ms/query |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const EvalReport& r : reports) {
    out << "| " << r.similarity << " | " << r.learner << " | "
        << (voxel_m > 0 ? Fixed(voxel_m * 100, 1) + " cm" : std::string("none")) << " | "
        << Fixed(100 * r.accuracy, 1) << "% | " << r.stored << "/" << r.n_train << " | "
        << Fixed(r.n_train ? double(r.stored) / r.n_train : 0, 2) << " | " << Fixed(r.train_s, 2)
        << " | " << Fixed(r.test_s, 2) << " | " << Fixed(r.ms_per_query, 1) << " |\n";
  }
  return out.str();
}

core::Status WriteReport(const std::string& directory, const std::vector<EvalReport>& reports,
                         float voxel_m) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) return core::InvalidArgument("cannot create " + directory + ": " + ec.message());
  auto write = [&](const std::string& name, const std::string& text) -> core::Status {
    std::ofstream out(directory + "/" + name);
    out << text;
    if (!out) return core::Internal("cannot write " + directory + "/" + name);
    return core::Status::Ok();
  };
  if (reports.empty()) return core::InvalidArgument("no report to write");
  const auto best = std::max_element(
      reports.begin(), reports.end(),
      [](const EvalReport& a, const EvalReport& b) { return a.accuracy < b.accuracy; });
  std::string md = "# Evaluation\n\n" + ComparisonMarkdown(reports, voxel_m) + "\n## Confusion (" +
                   MethodName(*best) + ")\n\n" + ConfusionMarkdown(*best);
  md += "\nThe learner kept " + std::to_string(best->stored) + " of " +
        std::to_string(best->n_train) + " training instances (" + MethodName(*best) + ").\n";
  AFF_RETURN_IF_ERROR(write("report.md", md));
  AFF_RETURN_IF_ERROR(drawing::DrawConfusion(*best, directory + "/confusion.svg"));
  if (reports.size() == 1 && !reports.front().outcomes.empty()) {
    const std::string title = MethodName(reports.front());  // our own ASCII method name
    AFF_RETURN_IF_ERROR(write(
        "risk_coverage.svg", RiskCoverageSvg(reports.front().outcomes, "Risk-coverage: " + title)));
    AFF_RETURN_IF_ERROR(write("reliability.svg",
                              ReliabilitySvg(reports.front().outcomes, "Reliability: " + title)));
  }
  return drawing::DrawMethodComparison(reports, voxel_m, directory + "/methods.svg");
}

}  // namespace affordance::client
