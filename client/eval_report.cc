#include "client/eval_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "client/open_set_svg.h"

namespace affordance::client {
namespace {

using core::EvalReport;

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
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

std::string ConfusionSvg(const EvalReport& r) {
  const std::vector<std::string> classes = Classes(r);
  const int cell = 70, margin = 130, n = static_cast<int>(classes.size());
  const int size = margin + n * cell + 20;
  int max_count = 1;
  for (const auto& [t, row] : r.confusion)
    for (const auto& [p, c] : row) max_count = std::max(max_count, c);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << size << "' height='" << size + 30
      << "' font-family='sans-serif' font-size='13'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n<text x='10' y='20' font-size='15'>"
      << Escape(MethodName(r)) << ": accuracy " << Fixed(100 * r.accuracy, 1)
      << "%</text>\n<text x='" << margin << "' y='45'>predicted</text>\n";
  for (int j = 0; j < n; ++j)
    svg << "<text x='" << margin + j * cell + 5 << "' y='" << margin - 10 << "'>"
        << Escape(classes[j]) << "</text>\n";
  for (int i = 0; i < n; ++i) {
    svg << "<text x='10' y='" << margin + i * cell + cell / 2 + 5 << "'>" << Escape(classes[i])
        << "</text>\n";
    for (int j = 0; j < n; ++j) {
      int count = 0;
      if (r.confusion.count(classes[i])) {
        const auto& row = r.confusion.at(classes[i]);
        if (row.count(classes[j])) count = row.at(classes[j]);
      }
      const int shade = 255 - (200 * count) / max_count;
      const std::string fill =
          i == j ? "rgb(" + std::to_string(shade) + ",255," + std::to_string(shade) + ")"
                 : "rgb(255," + std::to_string(shade) + "," + std::to_string(shade) + ")";
      svg << "<rect x='" << margin + j * cell << "' y='" << margin + i * cell << "' width='" << cell
          << "' height='" << cell << "' fill='" << fill << "' stroke='#888'/>\n<text x='"
          << margin + j * cell + cell / 2 - 8 << "' y='" << margin + i * cell + cell / 2 + 5 << "'>"
          << count << "</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string AccuracySvg(const std::vector<EvalReport>& reports, float voxel_m) {
  const int bar = 18, gap = 6, left = 290, width = 400;
  const int height = 50 + static_cast<int>(reports.size()) * (bar + gap);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << left + width + 80 << "' height='"
      << height
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' "
         "height='100%' fill='white'/>\n<text x='10' y='20' font-size='15'>Accuracy "
         "per method (voxel "
      << (voxel_m > 0 ? Fixed(voxel_m * 100, 1) + " cm" : std::string("none")) << ")</text>\n";
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const int y = 35 + static_cast<int>(i) * (bar + gap);
    const double a = reports[i].accuracy;
    svg << "<text x='10' y='" << y + 13 << "'>" << Escape(MethodName(reports[i]))
        << "</text>\n<rect x='" << left << "' y='" << y << "' width='"
        << static_cast<int>(a * width) << "' height='" << bar << "' fill='"
        << (a >= 0.97  ? "#2a7"
            : a >= 0.9 ? "#7b4"
                       : "#d84")
        << "'/>\n<text x='" << left + static_cast<int>(a * width) + 5 << "' y='" << y + 13 << "'>"
        << Fixed(100 * a, 1) << "%</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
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
  AFF_RETURN_IF_ERROR(write("report.md", md));
  AFF_RETURN_IF_ERROR(write("confusion.svg", ConfusionSvg(*best)));
  if (reports.size() == 1 && !reports.front().outcomes.empty()) {
    const std::string title = Escape(MethodName(reports.front()));
    AFF_RETURN_IF_ERROR(write(
        "risk_coverage.svg", RiskCoverageSvg(reports.front().outcomes, "Risk-coverage: " + title)));
    AFF_RETURN_IF_ERROR(write("reliability.svg",
                              ReliabilitySvg(reports.front().outcomes, "Reliability: " + title)));
  }
  return write("methods.svg", AccuracySvg(reports, voxel_m));
}

}  // namespace affordance::client
