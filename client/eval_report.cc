#include "client/eval_report.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "client/eval_output.h"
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

namespace {

const EvalReport& Best(const std::vector<EvalReport>& reports) {
  return *std::max_element(
      reports.begin(), reports.end(),
      [](const EvalReport& a, const EvalReport& b) { return a.accuracy < b.accuracy; });
}

// misclassified/NNN_<file name without extension>.png, NNN from 1.
std::string ThumbnailName(std::size_t index, const std::string& path) {
  char number[16];
  std::snprintf(number, sizeof number, "%03zu_", index + 1);
  std::string stem = std::filesystem::path(path).stem().string();
  for (char& c : stem) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return "misclassified/" + std::string(number) + stem + ".png";
}

}  // namespace

std::string KeptLines(const std::vector<EvalReport>& reports) {
  std::string lines;
  for (const EvalReport& r : reports)
    lines += "- " + MethodName(r) + ": " + core::KeptSummary(r) + "\n";
  return lines;
}

std::string ReportMarkdown(const std::vector<EvalReport>& reports, float voxel_m,
                           const CloudLookup& cloud_of) {
  if (reports.empty()) return "No run.\n";
  const EvalReport& best = Best(reports);
  std::string md = ComparisonMarkdown(reports, voxel_m) + "\n## Confusion (" + MethodName(best) +
                   ")\n\n" + ConfusionMarkdown(best) + "\n" + core::KeptSummary(best) + ".\n";
  if (reports.size() > 1) md += "\n" + KeptLines(reports);
  md += "\n## Misclassified (" + MethodName(best) + ")\n\n";
  if (best.misclassified.empty()) return md + "None: every test object was answered right.\n";
  md += std::to_string(best.misclassified.size()) + " of " + std::to_string(best.n_test) +
        " test objects were answered wrong.\n\n| picture | file | true | answered | confidence "
        "|\n|---|---|---|---|---:|\n";
  for (std::size_t i = 0; i < best.misclassified.size(); ++i) {
    const core::Misclassified& m = best.misclassified[i];
    const bool pictured = i < kMaxThumbnails && cloud_of && cloud_of(m.path) != nullptr;
    md += "| " +
          (pictured ? "![" + std::to_string(i + 1) + "](" + ThumbnailName(i, m.path) + ")"
                    : std::string("-")) +
          " | " + m.path + " | " + m.truth + " | " + (m.answered.empty() ? "-" : m.answered) +
          " | " + Fixed(m.confidence, 2) + " |\n";
  }
  if (best.misclassified.size() > kMaxThumbnails) {
    md += "\nThumbnails of the first " + std::to_string(kMaxThumbnails) + " only.\n";
  }
  return md;
}

core::Status WriteReportPictures(const std::string& directory,
                                 const std::vector<EvalReport>& reports, float voxel_m,
                                 const CloudLookup& cloud_of) {
  if (reports.empty()) return core::InvalidArgument("no report to write");
  const EvalReport& best = Best(reports);
  AFF_RETURN_IF_ERROR(drawing::DrawConfusion(best, directory + "/confusion.svg"));
  if (reports.size() == 1 && !reports.front().outcomes.empty()) {
    const std::string title = MethodName(reports.front());  // our own ASCII method name
    AFF_RETURN_IF_ERROR(
        WriteTextFile(directory + "/risk_coverage.svg",
                      RiskCoverageSvg(reports.front().outcomes, "Risk-coverage: " + title)));
    AFF_RETURN_IF_ERROR(
        WriteTextFile(directory + "/reliability.svg",
                      ReliabilitySvg(reports.front().outcomes, "Reliability: " + title)));
  }
  AFF_RETURN_IF_ERROR(drawing::DrawMethodComparison(reports, voxel_m, directory + "/methods.svg"));
  if (best.misclassified.empty() || !cloud_of) return core::Status::Ok();
  std::error_code error;
  std::filesystem::create_directories(directory + "/misclassified", error);
  if (error) return core::Internal("cannot create " + directory + "/misclassified");
  for (std::size_t i = 0; i < best.misclassified.size() && i < kMaxThumbnails; ++i) {
    const core::Misclassified& m = best.misclassified[i];
    const core::Points* points = cloud_of(m.path);
    if (points == nullptr || points->empty()) continue;
    AFF_RETURN_IF_ERROR(
        drawing::DrawMisclassified(*points, m, directory + "/" + ThumbnailName(i, m.path)));
  }
  return core::Status::Ok();
}

}  // namespace affordance::client
