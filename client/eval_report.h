#pragma once
// Markdown tables and pictures (drawing/eval_pictures.h) of evaluation reports, for a person.
#include <functional>
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/status.h"

namespace affordance::client {

struct Method {
  core::SimilarityKind similarity;
  core::SimilarityKind rerank;
  core::LearnerKind learner;
};
// Every similarity x learner (cascade reranked by ICP and by the PrimGeom heuristic).
std::vector<Method> AllMethods();

std::string ConfusionMarkdown(const core::EvalReport& report);
std::string ComparisonMarkdown(const std::vector<core::EvalReport>& reports, float voxel_m);
// Gives the points of the test object at a manifest path (its preprocessed cloud, as compared),
// or null when unknown.
using CloudLookup = std::function<const core::Points*(const std::string& path)>;

// The misclassified objects listed in a report (the first kMaxThumbnails of the best run get a
// thumbnail, misclassified/NNN_<name>.png).
inline constexpr std::size_t kMaxThumbnails = 60;

// One line per run: "- METHOD: IB2 kept 12 of 48 training instances (25%)".
std::string KeptLines(const std::vector<core::EvalReport>& reports);

// report.md's body: the comparison table, the confusion matrix of the best run (the only one
// without --all-methods), how many training instances its learner kept, and its misclassified
// objects with their thumbnails.
std::string ReportMarkdown(const std::vector<core::EvalReport>& reports, float voxel_m,
                           const CloudLookup& cloud_of);
// confusion.svg (of the best run), methods.svg (accuracy per method), risk_coverage.svg and
// reliability.svg (one run with open-set outcomes) and the thumbnails into `directory`.
core::Status WriteReportPictures(const std::string& directory,
                                 const std::vector<core::EvalReport>& reports, float voxel_m,
                                 const CloudLookup& cloud_of);
}  // namespace affordance::client
